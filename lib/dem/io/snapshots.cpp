#include "dem/io/snapshots.hpp"

#include <fmt/format.h>

namespace tomodem::dem::io {

vtk::PolyData snapshot_polydata(const engine::Engine& engine, const model::ConcreteModel& model) {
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
    d.point_data.push_back({"displacement", 3, displacement});
    d.point_data.push_back({"velocity", 3, velocity});

    // Links (intact or broken) and the contacts that carry a force.
    const auto& l = model.list();
    std::vector<std::uint8_t> state, type;
    std::vector<double> normal, shear, damage;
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
    }
    d.cell_data.push_back({"state", 1, state});
    d.cell_data.push_back({"pair_type", 1, type});
    d.cell_data.push_back({"normal_force", 1, normal});
    d.cell_data.push_back({"shear_force", 1, shear});
    d.cell_data.push_back({"tensile_damage", 1, damage});
    return d;
}

SnapshotWriter::SnapshotWriter(std::filesystem::path directory, std::string reference_name,
                               std::string provenance_json)
    : directory_(std::move(directory)), reference_name_(std::move(reference_name)),
      provenance_(std::move(provenance_json)) {}

void SnapshotWriter::write(const engine::Engine& engine, const model::ConcreteModel& model,
                           const loading::HistoryRecord& at) {
    const std::string name = fmt::format("step_{:09d}.vtp", at.step);
    vtk::write_vtp(directory_ / name, snapshot_polydata(engine, model), provenance_);
    entries_.push_back({at.time, reference_name_ + "/" + name});
}

void SnapshotWriter::write_collection(const std::filesystem::path& pvd) const {
    vtk::write_pvd(pvd, entries_, provenance_);
}

} // namespace tomodem::dem::io
