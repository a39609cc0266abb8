#include "packing/text_packing.hpp"

#include "core/error.hpp"
#include "core/text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>

namespace tomodem::packing {

namespace {

struct Columns {
    int x = 0, y = 1, z = 2, r = 3;
    int needed() const { return std::max({x, y, z, r}) + 1; }
};

/// Maps a header row to column positions; false if the names are not recognised.
bool header_columns(const std::vector<std::string_view>& fields, Columns& c) {
    Columns found{-1, -1, -1, -1};
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name = to_lower(fields[i]);
        const int k = static_cast<int>(i);
        if (name == "x" || name == "x_m")
            found.x = k;
        else if (name == "y" || name == "y_m")
            found.y = k;
        else if (name == "z" || name == "z_m")
            found.z = k;
        else if (name == "r" || name == "radius" || name == "rad" || name == "r_m" ||
                 name == "radius_m")
            found.r = k;
    }
    if (found.x < 0 || found.y < 0 || found.z < 0 || found.r < 0)
        return false;
    c = found;
    return true;
}

} // namespace

Packing read_text_packing(const std::filesystem::path& path, const TextImportOptions& options) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read '" + path.string() + "'");
    const std::string file = path.string();
    if (!(options.length_scale > 0) || !std::isfinite(options.length_scale))
        throw InputError("the length scale must be positive");
    Packing p;
    Columns columns;
    std::optional<std::array<double, 3>> comment_box_min, comment_box_max;
    bool first_data_line = true;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        auto t = trim(line);
        if (t.empty())
            continue;
        if (t[0] == '#') {
            // YADE's export.text header: "#format x_y_z_r".
            const auto fields = split_fields(t.substr(1), " \t");
            // Our own export records the box in comments, so a round trip keeps it.
            if (fields.size() == 4 && (fields[0] == "box_min_m:" || fields[0] == "box_max_m:")) {
                std::array<double, 3> b{};
                for (int a = 0; a < 3; ++a)
                    if (!parse_double(fields[static_cast<std::size_t>(a + 1)], b[a]))
                        throw InputError(
                            fmt::format("'{}' line {}: bad box comment", file, line_no));
                (fields[0] == "box_min_m:" ? comment_box_min : comment_box_max) = b;
            }
            if (fields.size() == 2 && fields[0] == "format" && fields[1] != "x_y_z_r")
                throw InputError(fmt::format("'{}' line {}: unsupported YADE format '{}', expected "
                                             "x_y_z_r",
                                             file, line_no, fields[1]));
            continue;
        }
        const auto fields = split_fields(t, ", \t;");
        double probe = 0;
        if (first_data_line && !fields.empty() && !parse_double(fields[0], probe)) {
            first_data_line = false;
            if (!header_columns(fields, columns))
                throw InputError(fmt::format("'{}' line {}: header does not name x, y, z and r "
                                             "columns",
                                             file, line_no));
            continue;
        }
        first_data_line = false;
        if (static_cast<int>(fields.size()) < columns.needed())
            throw InputError(fmt::format("'{}' line {}: expected at least {} columns (x y z r), "
                                         "found {}",
                                         file, line_no, columns.needed(), fields.size()));
        double v[4];
        const int idx[4] = {columns.x, columns.y, columns.z, columns.r};
        for (int k = 0; k < 4; ++k)
            if (!parse_double(fields[static_cast<std::size_t>(idx[k])], v[k]) ||
                !std::isfinite(v[k]))
                throw InputError(fmt::format("'{}' line {}: '{}' is not a finite number", file,
                                             line_no, fields[static_cast<std::size_t>(idx[k])]));
        if (v[3] <= 0)
            throw InputError(
                fmt::format("'{}' line {}: radius {} is not positive", file, line_no, v[3]));
        const double s = options.length_scale;
        p.add({v[0] * s, v[1] * s, v[2] * s}, v[3] * s);
    }
    if (p.size() == 0)
        throw InputError("'" + file + "' holds no spheres");
    if (options.box) {
        p.box = *options.box;
    } else if (comment_box_min && comment_box_max) {
        p.box = {*comment_box_min, *comment_box_max};
    } else {
        const double inf = std::numeric_limits<double>::infinity();
        p.box = {{inf, inf, inf}, {-inf, -inf, -inf}};
        for (std::size_t i = 0; i < p.size(); ++i)
            for (int a = 0; a < 3; ++a) {
                p.box.min[a] = std::min(p.box.min[a], p.position[i][a] - p.radius[i]);
                p.box.max[a] = std::max(p.box.max[a], p.position[i][a] + p.radius[i]);
            }
    }
    validate(p, file);
    return p;
}

void write_text_packing(const std::filesystem::path& path, const Packing& p,
                        const std::string& provenance_json) {
    std::ofstream out(path);
    if (!out)
        throw std::runtime_error("cannot write '" + path.string() + "'");
    out << "# tomodem packing, lengths in metres\n";
    if (!provenance_json.empty())
        out << "# provenance: " << provenance_json << '\n';
    out << fmt::format("# box_min_m: {:.17g} {:.17g} {:.17g}\n", p.box.min[0], p.box.min[1],
                       p.box.min[2]);
    out << fmt::format("# box_max_m: {:.17g} {:.17g} {:.17g}\n", p.box.max[0], p.box.max[1],
                       p.box.max[2]);
    out << "x_m,y_m,z_m,radius_m,id,phase\n";
    for (std::size_t i = 0; i < p.size(); ++i)
        out << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{},{}\n", p.position[i][0],
                           p.position[i][1], p.position[i][2], p.radius[i], p.id[i],
                           static_cast<int>(p.phase[i]));
    if (!out)
        throw std::runtime_error("cannot write '" + path.string() + "'");
}

} // namespace tomodem::packing
