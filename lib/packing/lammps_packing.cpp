// SPDX-License-Identifier: GPL-3.0-or-later
// LAMMPS and LIGGGHTS files: the data file of atom_style sphere (read_data, write_data) and the
// dump custom file (dump, read_dump). Both number atoms, types and molecules from 1.
#include "core/error.hpp"
#include "core/phase.hpp"
#include "core/text.hpp"
#include "packing/text_formats.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>

namespace tomodem::packing::detail {

namespace {

/// Reads one file line by line, with the line number for messages.
class Lines {
public:
    explicit Lines(const std::filesystem::path& path) : file_(path.string()), in_(path) {
        if (!in_)
            throw InputError("cannot read '" + file_ + "'");
    }
    bool next(std::string& line) {
        if (!std::getline(in_, line))
            return false;
        ++number_;
        return true;
    }
    [[noreturn]] void bad(const std::string& what) const {
        throw InputError(fmt::format("'{}' line {}: {}", file_, number_, what));
    }
    const std::string& file() const { return file_; }
    std::ifstream& stream() { return in_; }
    void restart_at(std::streampos at, int line_number) {
        in_.clear();
        in_.seekg(at);
        number_ = line_number;
    }

private:
    std::string file_;
    std::ifstream in_;
    int number_ = 0;
};

double number(const Lines& in, std::string_view field, const char* what) {
    double v = 0;
    if (has_decimal_comma(field))
        in.bad(
            fmt::format("{} '{}' has a decimal comma; write decimals with a point", what, field));
    if (!parse_double(field, v) || !std::isfinite(v))
        in.bad(fmt::format("{} '{}' is not a finite number", what, field));
    return v;
}

std::int64_t integer(const Lines& in, std::string_view field, const char* what) {
    std::int64_t v = 0;
    if (!parse_int64(field, v))
        in.bad(fmt::format("{} '{}' is not an integer", what, field));
    return v;
}

/// LAMMPS counts from 1: atom ID, type (phase + 1) and molecule (aggregate id + 1, 0 none).
void add_atom(Packing& p, const Lines& in, std::int64_t atom_id, std::int64_t type,
              const std::array<double, 3>& x, double radius) {
    if (atom_id < 1)
        in.bad(fmt::format("atom ID {} is not positive", atom_id));
    if (type < 1 || type - 1 > Phase::aggregate)
        in.bad(fmt::format("atom type {} is not 1 (untagged), 2 (mortar) or 3 (aggregate)", type));
    if (!(radius > 0))
        in.bad(fmt::format("diameter {} is not positive", 2 * radius));
    p.add(x, radius);
    p.id.back() = atom_id - 1;
    p.phase.back() = static_cast<std::uint8_t>(type - 1);
}

void set_aggregate(Packing& p, const Lines& in, std::int64_t aggregate) {
    if (aggregate < -1 || aggregate > std::numeric_limits<std::int32_t>::max())
        in.bad(fmt::format("aggregate {} is not -1 (none) or a non-negative number", aggregate));
    p.aggregate_id.resize(p.size());
    p.aggregate_id.back() = static_cast<std::int32_t>(aggregate);
}

std::string_view before_comment(std::string_view line) {
    return trim(line.substr(0, line.find('#')));
}

} // namespace

Packing read_lammps_data(const std::filesystem::path& path, const TextImportOptions& options) {
    Lines in(path);
    const double s = options.length_scale;
    std::string line;
    in.next(line); // the title
    std::int64_t atoms = -1;
    std::array<double, 3> lo{}, hi{};
    int bounds = 0;
    // The header: counts and box, up to the first section ("Atoms", "Velocities", ...).
    std::string section;
    while (in.next(line)) {
        const auto t = before_comment(line);
        if (t.empty())
            continue;
        const auto f = split_fields(t, " \t");
        double probe = 0;
        if (!parse_double(f[0], probe)) {
            section = std::string(t);
            break;
        }
        if (f.size() == 2 && f[1] == "atoms") {
            atoms = integer(in, f[0], "atom count");
        } else if (f.size() == 4 && (f[2] == "xlo" || f[2] == "ylo" || f[2] == "zlo")) {
            const int a = f[2][0] - 'x';
            lo[a] = number(in, f[0], "box bound") * s;
            hi[a] = number(in, f[1], "box bound") * s;
            bounds |= 1 << a;
        } else if (f.size() == 6 && f[3] == "xy") {
            in.bad("a triclinic box (xy xz yz) is not a packing box");
        }
    }
    if (atoms < 1)
        in.bad("no \"N atoms\" line with N > 0 in the header");
    if (bounds != 7)
        in.bad("the header lacks one of the xlo xhi, ylo yhi, zlo zhi lines");

    Packing p;
    while (!section.empty() && section != "Atoms") {
        // Another section (Velocities, Masses, ...): skip to the next one.
        section.clear();
        while (in.next(line)) {
            const auto t = before_comment(line);
            double probe = 0;
            if (!t.empty() && !parse_double(split_fields(t, " \t")[0], probe)) {
                section = std::string(t);
                break;
            }
        }
    }
    if (section != "Atoms")
        in.bad("no Atoms section");
    // The style hint write_data leaves after the section name.
    const auto hint = trim(std::string_view(line).substr(std::min(line.find('#'), line.size())));
    if (!hint.empty()) {
        const auto style = trim(hint.substr(1));
        if (style != "sphere" && style != "granular")
            in.bad(fmt::format("Atoms of style '{}': only atom_style sphere (id type diameter "
                               "density x y z) is read",
                               style));
    }
    std::int64_t read = 0, with_aggregate = 0;
    while (read < atoms && in.next(line)) {
        const auto t = before_comment(line);
        if (t.empty())
            continue;
        const auto f = split_fields(t, " \t");
        if (f.size() != 7 && f.size() != 10)
            in.bad(fmt::format("{} values; atom_style sphere has 7 (id type diameter density x y "
                               "z) or 10 (with image flags)",
                               f.size()));
        if (f.size() == 10)
            for (int k = 7; k < 10; ++k)
                if (integer(in, f[static_cast<std::size_t>(k)], "image flag") != 0)
                    in.bad("non-zero image flags: a periodic image is not a packing");
        const std::array<double, 3> x{number(in, f[4], "x") * s, number(in, f[5], "y") * s,
                                      number(in, f[6], "z") * s};
        add_atom(p, in, integer(in, f[0], "atom ID"), integer(in, f[1], "atom type"), x,
                 number(in, f[2], "diameter") * s / 2);
        // Our export's "# aggregate k" after the atom (atom_style sphere has no molecule).
        const auto comment = line.find('#');
        if (comment != std::string::npos) {
            const auto c = split_fields(std::string_view(line).substr(comment + 1), " \t");
            if (c.size() == 2 && c[0] == "aggregate") {
                set_aggregate(p, in, integer(in, c[1], "aggregate"));
                ++with_aggregate;
            }
        }
        ++read;
    }
    if (read < atoms)
        in.bad(fmt::format("the Atoms section ends after {} of {} atoms", read, atoms));
    if (with_aggregate != 0 && with_aggregate != atoms)
        in.bad(fmt::format("{} of {} atoms carry an '# aggregate' comment; all or none must",
                           with_aggregate, atoms));
    finish(p, Box{lo, hi}, options, in.file());
    return p;
}

Packing read_lammps_dump(const std::filesystem::path& path, const TextImportOptions& options) {
    Lines in(path);
    const double s = options.length_scale;
    // A dump holds one frame per output step; the packing is the last one.
    std::string line;
    std::streampos last_frame = -1;
    int last_frame_line = 0, line_no = 0;
    while (true) {
        const auto at = in.stream().tellg();
        if (!std::getline(in.stream(), line))
            break;
        ++line_no;
        if (trim(line) == "ITEM: TIMESTEP") {
            last_frame = at;
            last_frame_line = line_no - 1;
        }
    }
    if (last_frame == std::streampos(-1))
        throw InputError("'" + in.file() + "': no 'ITEM: TIMESTEP' line: not a LAMMPS dump");
    in.restart_at(last_frame, last_frame_line);
    in.next(line);
    std::int64_t atoms = -1;
    std::array<double, 3> lo{}, hi{};
    bool have_box = false;
    std::vector<std::string> columns;
    while (columns.empty() && in.next(line)) {
        const auto t = trim(line);
        if (t == "ITEM: NUMBER OF ATOMS") {
            if (!in.next(line))
                break;
            atoms = integer(in, trim(line), "atom count");
        } else if (t.substr(0, 16) == "ITEM: BOX BOUNDS") {
            for (int a = 0; a < 3; ++a) {
                if (!in.next(line))
                    in.bad("the box bounds end early");
                const auto f = split_fields(line, " \t");
                if (f.size() != 2)
                    in.bad("a box bound line must hold 'lo hi' (triclinic boxes are not "
                           "packing boxes)");
                lo[a] = number(in, f[0], "box bound") * s;
                hi[a] = number(in, f[1], "box bound") * s;
            }
            have_box = true;
        } else if (t.substr(0, 11) == "ITEM: ATOMS") {
            for (const auto c : split_fields(t.substr(11), " \t"))
                columns.emplace_back(c);
        }
    }
    if (atoms < 1)
        in.bad("no 'ITEM: NUMBER OF ATOMS' with a positive count before 'ITEM: ATOMS'");
    if (!have_box)
        in.bad("no 'ITEM: BOX BOUNDS' before 'ITEM: ATOMS'");
    std::map<std::string, int> at;
    for (std::size_t k = 0; k < columns.size(); ++k)
        if (!at.emplace(columns[k], static_cast<int>(k)).second)
            in.bad("column '" + columns[k] + "' appears twice");
    const auto column = [&](std::initializer_list<const char*> names) {
        for (const char* n : names)
            if (at.count(n))
                return std::pair<int, std::string>{at[n], n};
        return std::pair<int, std::string>{-1, ""};
    };
    const std::pair<int, std::string> xyz[3] = {column({"x", "xu", "xs", "xsu"}),
                                                column({"y", "yu", "ys", "ysu"}),
                                                column({"z", "zu", "zs", "zsu"})};
    const auto radius = column({"radius", "diameter"});
    const int id = column({"id"}).first, type = column({"type"}).first, mol = column({"mol"}).first;
    if (xyz[0].first < 0 || xyz[1].first < 0 || xyz[2].first < 0 || radius.first < 0)
        in.bad("'ITEM: ATOMS' must name x y z (or xu, xs, ...) and radius (or diameter) "
               "columns");
    Packing p;
    for (std::int64_t n = 0; n < atoms; ++n) {
        if (!in.next(line))
            in.bad(fmt::format("the last frame ends after {} of {} atoms", n, atoms));
        const auto f = split_fields(line, " \t");
        if (f.size() != columns.size())
            in.bad(fmt::format("{} values for {} columns", f.size(), columns.size()));
        std::array<double, 3> x{};
        for (int a = 0; a < 3; ++a) {
            const double v = number(in, f[static_cast<std::size_t>(xyz[a].first)], "coordinate");
            // Scaled coordinates (xs) are fractions of the box.
            x[a] = xyz[a].second.size() > 1 && xyz[a].second[1] == 's' ? lo[a] + v * (hi[a] - lo[a])
                                                                       : v * s;
        }
        const double r = number(in, f[static_cast<std::size_t>(radius.first)], "radius") * s *
                         (radius.second == "diameter" ? 0.5 : 1.0);
        add_atom(p, in, id >= 0 ? integer(in, f[static_cast<std::size_t>(id)], "atom ID") : n + 1,
                 type >= 0 ? integer(in, f[static_cast<std::size_t>(type)], "atom type") : 1, x, r);
        if (mol >= 0)
            set_aggregate(p, in, integer(in, f[static_cast<std::size_t>(mol)], "molecule") - 1);
    }
    finish(p, Box{lo, hi}, options, in.file());
    return p;
}

void write_lammps_data(std::ostream& out, const Packing& p, const std::string& provenance_json,
                       double density_kg_m3) {
    if (!(density_kg_m3 > 0) || !std::isfinite(density_kg_m3))
        throw InputError(fmt::format("density {} kg/m^3 is not positive", density_kg_m3));
    const bool aggregates = !p.aggregate_id.empty();
    out << "LAMMPS data file from tomodem (atom_style sphere, units si: m, kg/m^3)\n"
        << "# atom ID = tomodem id + 1; type = phase + 1 (1 untagged, 2 mortar, 3 aggregate)"
        << (aggregates ? "; '# aggregate k' = tomodem aggregate id (-1 none)" : "") << '\n';
    // LIGGGHTS (and LAMMPS before 2020) read lines of at most 256 characters: the provenance
    // goes on as many "# provenance:" lines as it needs, to be joined in order.
    constexpr std::size_t chunk = 200;
    for (std::size_t at = 0; at < provenance_json.size(); at += chunk)
        out << "# provenance: " << provenance_json.substr(at, chunk) << '\n';
    out << '\n' << p.size() << " atoms\n3 atom types\n\n";
    const char* names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
        out << fmt::format("{:.17g} {:.17g} {}lo {}hi\n", p.box.min[a], p.box.max[a], names[a],
                           names[a]);
    out << "\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
        out << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", p.id[i] + 1,
                           p.phase[i] + 1, 2 * p.radius[i], density_kg_m3, p.position[i][0],
                           p.position[i][1], p.position[i][2]);
        if (aggregates)
            out << " # aggregate " << p.aggregate_id[i];
        out << '\n';
    }
}

void write_lammps_dump(std::ostream& out, const Packing& p) {
    const bool aggregates = !p.aggregate_id.empty();
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n"
        << p.size() << "\nITEM: BOX BOUNDS ff ff ff\n";
    for (int a = 0; a < 3; ++a)
        out << fmt::format("{:.17g} {:.17g}\n", p.box.min[a], p.box.max[a]);
    out << "ITEM: ATOMS id type x y z radius" << (aggregates ? " mol" : "") << '\n';
    for (std::size_t i = 0; i < p.size(); ++i) {
        out << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g}", p.id[i] + 1, p.phase[i] + 1,
                           p.position[i][0], p.position[i][1], p.position[i][2], p.radius[i]);
        if (aggregates)
            out << ' ' << p.aggregate_id[i] + 1;
        out << '\n';
    }
}

} // namespace tomodem::packing::detail
