// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/io/snapshots.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <variant>

namespace tomodem::dem::io {

namespace {

// sum_c f_c (x) r_ic per sphere (N m), with the engine's forces and walls at their current state.
std::vector<Eigen::Matrix3d> sphere_moments(const engine::Engine& engine) {
    const auto& p = engine.particles();
    std::vector<Eigen::Matrix3d> m(p.size(), Eigen::Matrix3d::Zero());
    const auto& l = engine.model().list();
    for (std::size_t k = 0; k < l.size(); ++k) {
        const auto a = static_cast<std::size_t>(l.first[k]);
        const auto b = static_cast<std::size_t>(l.second[k]);
        const engine::Vec3 branch = p.position[b] - p.position[a];
        const double share = p.radius[a] / (p.radius[a] + p.radius[b]);
        // `a` receives -F at share x branch from its centre, `b` +F at -(1 - share) x branch.
        m[a] -= l.force[k] * (share * branch).transpose();
        m[b] -= l.force[k] * ((1 - share) * branch).transpose();
    }
    for (int w = 0; w < 6; ++w) {
        const auto& wall = engine.walls()[static_cast<std::size_t>(w)];
        if (!wall.active)
            continue;
        const auto& contacts = engine.wall_contacts(w);
        for (std::size_t j = 0; j < contacts.sphere.size(); ++j) {
            const auto i = static_cast<std::size_t>(contacts.sphere[j]);
            const double overlap =
                p.radius[i] - wall.side * (wall.position - p.position[i][wall.axis]);
            // Pushed back along -side at R - overlap from the centre along side.
            m[i](wall.axis, wall.axis) -= engine.wall_contact_force(w, i) * (p.radius[i] - overlap);
        }
    }
    return m;
}

template <class T> std::vector<T> take(vtk::PolyData& d, const std::string& name) {
    for (auto& a : d.point_data)
        if (a.name == name)
            return std::move(std::get<std::vector<T>>(a.values));
    throw std::logic_error("a snapshot without point data '" + name + "'");
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::error_code error;
    std::vector<std::uint8_t> bytes(std::filesystem::file_size(path, error));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (error || !in)
        throw std::runtime_error("cannot read the snapshot '" + path.string() + "'");
    return bytes;
}

void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    finish_output(out, path);
}

/// The file name a snapshot's entry may have (part 0 spheres, 1 walls): nothing that leaves
/// the snapshot directory.
bool snapshot_file_name(const std::string& name, int part) {
    static const std::regex spheres("step_[0-9]{9}\\.vtp"), walls("walls_[0-9]{9}\\.vtp");
    return std::regex_match(name, part == 0 ? spheres : walls);
}

} // namespace

vtk::PolyData snapshot_polydata(const engine::Engine& engine, const model::ConcreteModel& model,
                                double specimen_volume) {
    const auto& p = engine.particles();
    const std::size_t n = p.size();
    vtk::PolyData d;
    d.points.reserve(3 * n);
    std::vector<double> displacement, velocity;
    displacement.reserve(3 * n);
    velocity.reserve(3 * n);
    for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) {
            d.points.push_back(p.position[i][a]);
            displacement.push_back(p.position[i][a] - p.initial_position[i][a]);
            velocity.push_back(p.velocity[i][a]);
        }
    d.point_data.push_back({"radius", 1, p.radius});
    d.point_data.push_back({"id", 1, p.id});
    d.point_data.push_back({"phase", 1, p.phase});
    d.point_data.push_back({"aggregate_id", 1, p.aggregate_id});
    d.point_data.push_back({"displacement", 3, displacement});
    d.point_data.push_back({"velocity", 3, velocity});

    double solid = 0;
    for (double r : p.radius)
        solid += sphere_volume(r);
    const auto moments = sphere_moments(engine);
    std::vector<double> volume(n), stress;
    stress.reserve(6 * n);
    for (std::size_t i = 0; i < n; ++i) {
        volume[i] = sphere_volume(p.radius[i]) / solid * specimen_volume;
        const Eigen::Matrix3d s = 0.5 * (moments[i] + moments[i].transpose()) / volume[i];
        for (const auto& [a, b] : {std::pair{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}})
            stress.push_back(s(a, b));
    }
    d.point_data.push_back({"volume", 1, volume});
    d.point_data.push_back({"stress", 6, stress});

    // Links (intact or broken) and the contacts that carry a force.
    const auto& l = model.list();
    std::vector<std::uint8_t> state, type;
    std::vector<double> normal, shear, damage, rolling;
    const bool couples = !l.couple.empty();
    for (std::size_t k = 0; k < l.size(); ++k) {
        const double fn = model.normal_force(p, k);
        if (model.state(k) == model::contact && fn <= 0)
            continue;
        d.lines.push_back(l.first[k]);
        d.lines.push_back(l.second[k]);
        state.push_back(model.state(k));
        type.push_back(model.type(k));
        normal.push_back(fn);
        shear.push_back(model.shear_force(k).norm());
        damage.push_back(model.tensile_damage(k));
        if (couples)
            rolling.push_back(l.couple[k].norm());
    }
    d.cell_data.push_back({"state", 1, state});
    d.cell_data.push_back({"pair_type", 1, type});
    d.cell_data.push_back({"normal_force", 1, normal});
    d.cell_data.push_back({"shear_force", 1, shear});
    d.cell_data.push_back({"tensile_damage", 1, damage});
    if (couples)
        d.cell_data.push_back({"rolling_couple", 1, rolling});
    return d;
}

vtk::PolyData walls_polydata(const engine::WallSet& walls,
                             const std::array<double, 6>& wall_position) {
    vtk::PolyData d;
    std::vector<std::uint8_t> index;
    for (std::size_t w = 0; w < 6; ++w) {
        if (!walls[w].active)
            continue;
        const int a = walls[w].axis, b = (a + 1) % 3, c = (a + 2) % 3;
        const auto bound = [&](int axis, int side) {
            return wall_position[static_cast<std::size_t>(engine::wall_index(axis, side))];
        };
        const auto first = static_cast<std::int64_t>(d.points.size() / 3);
        for (const auto& [sb, sc] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
            double x[3];
            x[a] = wall_position[w];
            x[b] = bound(b, sb);
            x[c] = bound(c, sc);
            d.points.insert(d.points.end(), x, x + 3);
        }
        for (std::int64_t k = 0; k < 4; ++k)
            d.quads.push_back(first + k);
        index.push_back(static_cast<std::uint8_t>(w));
    }
    d.cell_data.push_back({"wall", 1, index});
    return d;
}

SnapshotWriter::SnapshotWriter(std::filesystem::path directory, std::string reference_name,
                               std::string provenance_json)
    : directory_(std::move(directory)), reference_name_(std::move(reference_name)),
      provenance_(std::move(provenance_json)) {}

void SnapshotWriter::write(const engine::Engine& engine, const model::ConcreteModel& model,
                           const loading::HistoryRecord& at, double specimen_volume) {
    const std::string name = fmt::format("step_{:09d}.vtp", at.step);
    const std::string walls = fmt::format("walls_{:09d}.vtp", at.step);
    auto spheres = snapshot_polydata(engine, model, specimen_volume);
    vtk::write_vtp(directory_ / name, spheres, provenance_);
    entries_.push_back({at.time, reference_name_ + "/" + name, 0});
    if (spheres_.at.empty()) {
        spheres_.radius = take<double>(spheres, "radius");
        spheres_.id = take<std::int64_t>(spheres, "id");
        spheres_.phase = take<std::uint8_t>(spheres, "phase");
        spheres_.aggregate_id = take<std::int32_t>(spheres, "aggregate_id");
    }
    spheres_.at.push_back({at.step, at.time, std::move(spheres.points),
                           take<double>(spheres, "displacement"), take<double>(spheres, "velocity"),
                           take<double>(spheres, "volume"), take<double>(spheres, "stress")});
    // A run held by clamped platens alone has no wall to draw.
    const auto& w = engine.walls();
    if (std::any_of(w.begin(), w.end(), [](const engine::Wall& x) { return x.active; })) {
        vtk::write_vtp(directory_ / walls, walls_polydata(w, at.wall_position), provenance_);
        entries_.push_back({at.time, reference_name_ + "/" + walls, 1});
    }
}

void SnapshotWriter::write_collection(const std::filesystem::path& pvd) const {
    vtk::write_pvd(pvd, entries_, provenance_);
}

void SnapshotWriter::save(const engine::StateWriter& out) const {
    std::string names;
    std::vector<double> times;
    std::vector<std::int64_t> parts;
    for (std::size_t k = 0; k < entries_.size(); ++k) {
        const auto& e = entries_[k];
        const std::string name = std::filesystem::path(e.file).filename().string();
        names += name + '\n';
        times.push_back(e.time);
        parts.push_back(e.part);
        out.file().write(out.path(fmt::format("files/{}", k)), file_bytes(directory_ / name), "",
                         true);
    }
    out.put("file_names", names);
    out.put("file_times", times);
    out.put("file_parts", parts);

    const auto& s = spheres_;
    out.put("radius", s.radius);
    out.put("id", s.id);
    out.put("phase", s.phase);
    out.put("aggregate_id", s.aggregate_id);
    std::vector<std::int64_t> steps;
    std::vector<double> snapshot_times, position, displacement, velocity, volume, stress;
    for (const auto& a : s.at) {
        steps.push_back(a.step);
        snapshot_times.push_back(a.time);
        position.insert(position.end(), a.position.begin(), a.position.end());
        displacement.insert(displacement.end(), a.displacement.begin(), a.displacement.end());
        velocity.insert(velocity.end(), a.velocity.begin(), a.velocity.end());
        volume.insert(volume.end(), a.volume.begin(), a.volume.end());
        stress.insert(stress.end(), a.stress.begin(), a.stress.end());
    }
    out.put("step", steps);
    out.put("time", snapshot_times);
    out.put("position", position);
    out.put("displacement", displacement);
    out.put("velocity", velocity);
    out.put("volume", volume);
    out.put("stress", stress);
}

void SnapshotWriter::restore(const engine::StateReader& in, std::size_t sphere_count) {
    const auto damaged = [&](const std::string& what) {
        return InputError(
            fmt::format("{}: the snapshots in '{}' {}", in.file().path(), in.path(""), what));
    };
    std::string names;
    in.get("file_names", names);
    std::vector<std::string> files;
    for (std::size_t start = 0, end; start < names.size(); start = end + 1) {
        end = names.find('\n', start);
        if (end == std::string::npos)
            throw damaged("have a file name list that does not end a line");
        files.push_back(names.substr(start, end - start));
    }
    std::vector<double> times;
    std::vector<std::int64_t> parts;
    in.get("file_times", times, files.size());
    in.get("file_parts", parts, files.size());

    std::vector<std::int64_t> steps;
    in.get("step", steps);
    const std::size_t count = steps.size();
    // The spheres are kept from the first snapshot on.
    const std::size_t n = count > 0 ? sphere_count : 0;
    SphereSnapshots s;
    in.get("radius", s.radius, n);
    in.get("id", s.id, n);
    in.get("phase", s.phase, n);
    in.get("aggregate_id", s.aggregate_id, n);
    std::vector<double> snapshot_times, position, displacement, velocity, volume, stress;
    in.get("time", snapshot_times, count);
    in.get("position", position, 3 * n * count);
    in.get("displacement", displacement, 3 * n * count);
    in.get("velocity", velocity, 3 * n * count);
    in.get("volume", volume, n * count);
    in.get("stress", stress, 6 * n * count);
    if (std::count(parts.begin(), parts.end(), 0) != static_cast<std::ptrdiff_t>(count))
        throw damaged("list another number of sphere files than of snapshots");
    const auto slice = [](const std::vector<double>& v, std::size_t k, std::size_t size) {
        const auto begin = v.begin() + static_cast<std::ptrdiff_t>(k * size);
        return std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(size));
    };
    for (std::size_t k = 0; k < count; ++k)
        s.at.push_back({steps[k], snapshot_times[k], slice(position, k, 3 * n),
                        slice(displacement, k, 3 * n), slice(velocity, k, 3 * n),
                        slice(volume, k, n), slice(stress, k, 6 * n)});

    std::vector<vtk::PvdEntry> entries;
    for (std::size_t k = 0; k < files.size(); ++k) {
        const int part = parts[k] == 1 ? 1 : 0;
        if (parts[k] != part || !snapshot_file_name(files[k], part))
            throw damaged(
                fmt::format("name a file '{}' (part {}) that no snapshot has", files[k], parts[k]));
        std::vector<std::uint8_t> bytes;
        in.get(fmt::format("files/{}", k), bytes);
        write_bytes(directory_ / files[k], bytes);
        entries.push_back({times[k], reference_name_ + "/" + files[k], part});
    }
    entries_ = std::move(entries);
    spheres_ = std::move(s);
}

} // namespace tomodem::dem::io
