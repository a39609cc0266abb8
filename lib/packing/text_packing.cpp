// SPDX-License-Identifier: GPL-3.0-or-later
#include "packing/text_packing.hpp"

#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/phase.hpp"
#include "core/text.hpp"
#include "packing/text_formats.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>

namespace tomodem::packing {

const char* text_format_name(TextFormat format) {
    switch (format) {
    case TextFormat::csv:
        return "csv";
    case TextFormat::yade:
        return "yade";
    case TextFormat::lammps_data:
        return "lammps-data";
    case TextFormat::lammps_dump:
        return "lammps-dump";
    }
    return "?";
}

std::optional<TextFormat> text_format_of_extension(const std::filesystem::path& path) {
    const std::string ext = to_lower(path.extension().string());
    if (ext == ".csv")
        return TextFormat::csv;
    if (ext == ".txt" || ext == ".yade")
        return TextFormat::yade;
    if (ext == ".data" || ext == ".lmp")
        return TextFormat::lammps_data;
    if (ext == ".dump" || ext == ".lammpstrj")
        return TextFormat::lammps_dump;
    return std::nullopt;
}

TextFormat detect_text_format(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read '" + path.string() + "'");
    std::string line;
    // A data file's header comes within its first lines: the title, then "N atoms".
    for (int line_no = 0; line_no < 40 && std::getline(in, line); ++line_no) {
        const auto t = trim(line);
        if (t == "ITEM: TIMESTEP")
            return TextFormat::lammps_dump;
        const auto fields = split_fields(t.substr(0, t.find('#')), " \t");
        std::int64_t n = 0;
        if (line_no > 0 && fields.size() == 2 && fields[1] == "atoms" && parse_int64(fields[0], n))
            return TextFormat::lammps_data;
    }
    return TextFormat::csv;
}

namespace detail {

bool has_decimal_comma(std::string_view field) {
    const auto comma = field.find(',');
    const auto digit = [](char c) { return c >= '0' && c <= '9'; };
    return comma != std::string_view::npos && comma > 0 && comma + 1 < field.size() &&
           digit(field[comma - 1]) && digit(field[comma + 1]);
}

void finish(Packing& p, const std::optional<Box>& file_box, const TextImportOptions& options,
            const std::string& file) {
    if (p.size() == 0)
        throw InputError("'" + file + "' holds no spheres");
    if (options.box) {
        p.box = *options.box;
    } else if (file_box) {
        p.box = *file_box;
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
}

namespace {

/// Where each quantity sits in a row, and the factor to metres of the length columns.
struct Layout {
    int x = 0, y = 1, z = 2, r = 3;
    int id = -1, phase = -1, aggregate = -1;
    double factor[4] = {1, 1, 1, 1}; // x, y, z, radius: metres per file unit
    bool named = false;              // from a header row or a "# columns:" comment
};

/// One file's column reader: separator, layout and field count fixed by its first row.
class ColumnReader {
public:
    ColumnReader(const std::filesystem::path& path, const TextImportOptions& options)
        : file_(path.string()), options_(options) {
        if (!(options.length_scale > 0) || !std::isfinite(options.length_scale))
            throw InputError("the length scale must be positive");
        for (double& f : layout_.factor)
            f = options.length_scale;
    }

    Packing read() {
        std::ifstream in(file_);
        if (!in)
            throw InputError("cannot read '" + file_ + "'");
        std::string line;
        while (std::getline(in, line)) {
            ++line_no_;
            const auto t = trim(line);
            if (t.empty())
                continue;
            if (t[0] == '#')
                comment(t.substr(1));
            else
                row(t);
        }
        std::optional<Box> file_box;
        if (box_min_ && box_max_)
            file_box = Box{*box_min_, *box_max_};
        finish(p_, file_box, options_, file_);
        return p_;
    }

private:
    [[noreturn]] void bad(const std::string& what) const {
        throw InputError(fmt::format("'{}' line {}: {}", file_, line_no_, what));
    }

    void comment(std::string_view text) {
        const auto fields = split_fields(text, " \t");
        if (fields.empty())
            return;
        if (fields.size() == 4 && (fields[0] == "box_min_m:" || fields[0] == "box_max_m:")) {
            std::array<double, 3> b{};
            for (int a = 0; a < 3; ++a)
                if (!parse_double(fields[static_cast<std::size_t>(a + 1)], b[a]))
                    bad("bad box comment");
            (fields[0] == "box_min_m:" ? box_min_ : box_max_) = b;
        } else if (fields[0] == "columns:" && !started_) {
            name_columns({fields.begin() + 1, fields.end()});
        } else if (fields[0] == "format" && fields.size() == 2) {
            yade_format(fields[1]);
        }
    }

    /// YADE's export.textExt formats (the "#format" line ymport reads).
    void yade_format(std::string_view format) {
        if (format == "x_y_z_r" || format == "x_y_z_r_matId" || format == "x_y_z_r_attrs")
            return; // x y z r first; the material id or attributes follow (named by "# columns:")
        if (format == "id_x_y_z_r_matId") {
            const double f = layout_.factor[0];
            layout_ = Layout{1, 2, 3, 4, 0, -1, -1, {f, f, f, f}, false};
            return;
        }
        bad(fmt::format("unsupported YADE format '{}', expected x_y_z_r, x_y_z_r_matId, "
                        "x_y_z_r_attrs or id_x_y_z_r_matId",
                        format));
    }

    /// A header row (or "# columns:" comment): x, y, z and r (or d), with an optional unit
    /// suffix (_m, _mm, _um), and id, phase, aggregate_id; other names are ignored.
    void name_columns(const std::vector<std::string_view>& names) {
        Layout l;
        l.x = l.y = l.z = l.r = -1;
        l.named = true;
        bool diameter = false;
        for (std::size_t i = 0; i < names.size(); ++i) {
            std::string name = to_lower(names[i]);
            double factor = options_.length_scale;
            for (const auto& [suffix, f] :
                 {std::pair<const char*, double>{"_m", 1.0}, {"_mm", 1e-3}, {"_um", 1e-6}}) {
                const std::string s(suffix);
                if (name.size() > s.size() &&
                    name.compare(name.size() - s.size(), s.size(), s) == 0) {
                    name.resize(name.size() - s.size());
                    factor = f;
                    break;
                }
            }
            const int k = static_cast<int>(i);
            const auto set = [&](int& slot, int axis) {
                if (slot >= 0)
                    bad(fmt::format("column '{}' repeats a quantity", names[i]));
                slot = k;
                if (axis >= 0)
                    l.factor[axis] = factor;
            };
            if (name == "x")
                set(l.x, 0);
            else if (name == "y")
                set(l.y, 1);
            else if (name == "z")
                set(l.z, 2);
            else if (name == "r" || name == "rad" || name == "radius")
                set(l.r, 3);
            else if (name == "d" || name == "diam" || name == "diameter") {
                set(l.r, 3);
                diameter = true;
            } else if (name == "id")
                set(l.id, -1);
            else if (name == "phase")
                set(l.phase, -1);
            else if (name == "aggregate_id" || name == "aggregate")
                set(l.aggregate, -1);
        }
        if (l.x < 0 || l.y < 0 || l.z < 0 || l.r < 0)
            bad("the header does not name x, y, z and r (or radius, d, diameter) columns");
        if (diameter)
            l.factor[3] *= 0.5;
        layout_ = l;
        fields_ = static_cast<int>(names.size());
    }

    std::vector<std::string_view> split(std::string_view t) const {
        if (separator_ == ' ')
            return split_fields(t, " \t");
        std::vector<std::string_view> out;
        std::size_t start = 0;
        while (true) {
            const auto at = t.find(separator_, start);
            out.push_back(trim(t.substr(start, at - start)));
            if (at == std::string_view::npos)
                return out;
            start = at + 1;
        }
    }

    void row(std::string_view t) {
        if (!started_) {
            started_ = true;
            // One separator per file: a semicolon (European CSV, decimal commas), a comma,
            // else blanks. Mixing them is what turns "1,5 2,5" into four numbers.
            separator_ = t.find(';') != std::string_view::npos   ? ';'
                         : t.find(',') != std::string_view::npos ? ','
                                                                 : ' ';
            const auto fields = split(t);
            // Column names start with a letter; numbers (even malformed ones) do not.
            const char first = fields[0].empty() ? '0' : fields[0][0];
            if ((first >= 'a' && first <= 'z') || (first >= 'A' && first <= 'Z')) {
                name_columns(fields);
                return;
            }
            if (!layout_.named) {
                // Without a header, comma- or semicolon-separated rows are x, y, z, r exactly,
                // so that decimal commas ("1,5,2,5,3,0,0,5") cannot pass for extra columns.
                if (separator_ != ' ' && fields.size() != 4)
                    bad(fmt::format("{} fields separated by '{}' and no header row: expected x, "
                                    "y, z, r (a decimal comma? decimals take a point; name "
                                    "extra columns in a header row)",
                                    fields.size(), separator_));
                const Layout& l = layout_;
                const int needed = std::max({l.x, l.y, l.z, l.r, l.id, l.phase, l.aggregate}) + 1;
                if (static_cast<int>(fields.size()) < needed)
                    bad(fmt::format("expected at least {} columns (x y z r), found {}", needed,
                                    fields.size()));
                fields_ = static_cast<int>(fields.size());
            }
        }
        const auto fields = split(t);
        if (static_cast<int>(fields.size()) != fields_) {
            const bool comma = std::any_of(fields.begin(), fields.end(), has_decimal_comma);
            bad(fmt::format("{} fields where the {} has {}{}", fields.size(),
                            layout_.named ? "header" : "first row", fields_,
                            comma || separator_ == ',' ? " (a decimal comma? write decimals "
                                                         "with a point)"
                                                       : ""));
        }
        const auto number = [&](int column) {
            const auto field = fields[static_cast<std::size_t>(column)];
            double v = 0;
            if (has_decimal_comma(field) ||
                (separator_ == ',' && field.find_first_of(" \t") != std::string_view::npos))
                bad(fmt::format("'{}' is not a number: a decimal comma? write decimals with a "
                                "point (1.5, not 1,5)",
                                field));
            if (!parse_double(field, v) || !std::isfinite(v))
                bad(fmt::format("'{}' is not a finite number", field));
            return v;
        };
        const auto integer = [&](int column, const char* what) {
            const auto field = fields[static_cast<std::size_t>(column)];
            std::int64_t v = 0;
            if (!parse_int64(field, v))
                bad(fmt::format("{} '{}' is not an integer", what, field));
            return v;
        };
        const Layout& l = layout_;
        const double x = number(l.x) * l.factor[0], y = number(l.y) * l.factor[1],
                     z = number(l.z) * l.factor[2], r = number(l.r) * l.factor[3];
        if (r <= 0)
            bad(fmt::format("radius {} is not positive", fields[static_cast<std::size_t>(l.r)]));
        p_.add({x, y, z}, r);
        if (l.id >= 0)
            p_.id.back() = integer(l.id, "id");
        if (l.phase >= 0) {
            const auto phase = integer(l.phase, "phase");
            if (phase < Phase::background || phase > Phase::aggregate)
                bad(fmt::format("phase {} is not 0 (untagged), 1 (mortar) or 2 (aggregate)",
                                phase));
            p_.phase.back() = static_cast<std::uint8_t>(phase);
        }
        if (l.aggregate >= 0) {
            const auto aggregate = integer(l.aggregate, "aggregate_id");
            if (aggregate < -1 || aggregate > std::numeric_limits<std::int32_t>::max())
                bad(fmt::format("aggregate_id {} is not -1 (none) or a non-negative number",
                                aggregate));
            p_.aggregate_id.resize(p_.size());
            p_.aggregate_id.back() = static_cast<std::int32_t>(aggregate);
        }
    }

    std::string file_;
    TextImportOptions options_;
    Packing p_;
    Layout layout_;
    int fields_ = 0;
    char separator_ = ' ';
    bool started_ = false;
    int line_no_ = 0;
    std::optional<std::array<double, 3>> box_min_, box_max_;
};

} // namespace

Packing read_columns(const std::filesystem::path& path, const TextImportOptions& options) {
    return ColumnReader(path, options).read();
}

void write_columns(std::ostream& out, const Packing& p, const std::string& provenance_json,
                   bool yade) {
    const bool aggregates = !p.aggregate_id.empty();
    if (yade)
        out << "#format x_y_z_r_attrs\n"
            << "# tomodem packing for YADE: ymport.text(file) gives the spheres, "
               "ymport.textExt(file, attrs=a) also the attributes a[i] after the radius\n";
    else
        out << "# tomodem packing\n";
    out << "# lengths in metres; phase 0 untagged, 1 mortar, 2 aggregate; aggregate_id -1 "
           "none\n";
    if (!provenance_json.empty())
        out << "# provenance: " << provenance_json << '\n';
    out << fmt::format("# box_min_m: {:.17g} {:.17g} {:.17g}\n", p.box.min[0], p.box.min[1],
                       p.box.min[2]);
    out << fmt::format("# box_max_m: {:.17g} {:.17g} {:.17g}\n", p.box.max[0], p.box.max[1],
                       p.box.max[2]);
    const char* sep = yade ? " " : ",";
    if (yade)
        out << "# columns: x_m y_m z_m radius_m id phase" << (aggregates ? " aggregate_id" : "")
            << '\n';
    else
        out << "x_m,y_m,z_m,radius_m,id,phase" << (aggregates ? ",aggregate_id" : "") << '\n';
    for (std::size_t i = 0; i < p.size(); ++i) {
        out << fmt::format("{:.17g}{}{:.17g}{}{:.17g}{}{:.17g}{}{}{}{}", p.position[i][0], sep,
                           p.position[i][1], sep, p.position[i][2], sep, p.radius[i], sep, p.id[i],
                           sep, static_cast<int>(p.phase[i]));
        if (aggregates)
            out << sep << p.aggregate_id[i];
        out << '\n';
    }
}

} // namespace detail

Packing read_text_packing(const std::filesystem::path& path, const TextImportOptions& options) {
    switch (options.format ? *options.format : detect_text_format(path)) {
    case TextFormat::lammps_data:
        return detail::read_lammps_data(path, options);
    case TextFormat::lammps_dump:
        return detail::read_lammps_dump(path, options);
    case TextFormat::csv:
    case TextFormat::yade:
        break;
    }
    return detail::read_columns(path, options);
}

void write_text_packing(const std::filesystem::path& path, const Packing& p,
                        const std::string& provenance_json, const TextExportOptions& options) {
    std::ofstream out(path);
    if (!out)
        throw std::runtime_error("cannot write '" + path.string() + "'");
    switch (options.format) {
    case TextFormat::csv:
    case TextFormat::yade:
        detail::write_columns(out, p, provenance_json, options.format == TextFormat::yade);
        break;
    case TextFormat::lammps_data:
        detail::write_lammps_data(out, p, provenance_json, options.density_kg_m3);
        break;
    case TextFormat::lammps_dump:
        detail::write_lammps_dump(out, p);
        break;
    }
    finish_output(out, path);
}

} // namespace tomodem::packing
