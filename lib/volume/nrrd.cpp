// SPDX-License-Identifier: GPL-3.0-or-later
#include "volume/nrrd.hpp"

#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <type_traits>
#include <zlib.h>

namespace tomodem::volume {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const std::string& message) {
    throw InputError(message);
}

const std::map<std::string, Element>& element_types() {
    static const std::map<std::string, Element> types = {{"uchar", Element::u8},
                                                         {"unsigned char", Element::u8},
                                                         {"uint8", Element::u8},
                                                         {"uint8_t", Element::u8},
                                                         {"signed char", Element::i8},
                                                         {"int8", Element::i8},
                                                         {"int8_t", Element::i8},
                                                         {"short", Element::i16},
                                                         {"short int", Element::i16},
                                                         {"signed short", Element::i16},
                                                         {"signed short int", Element::i16},
                                                         {"int16", Element::i16},
                                                         {"int16_t", Element::i16},
                                                         {"ushort", Element::u16},
                                                         {"unsigned short", Element::u16},
                                                         {"unsigned short int", Element::u16},
                                                         {"uint16", Element::u16},
                                                         {"uint16_t", Element::u16},
                                                         {"int", Element::i32},
                                                         {"signed int", Element::i32},
                                                         {"int32", Element::i32},
                                                         {"int32_t", Element::i32},
                                                         {"uint", Element::u32},
                                                         {"unsigned int", Element::u32},
                                                         {"uint32", Element::u32},
                                                         {"uint32_t", Element::u32},
                                                         {"float", Element::f32}};
    return types;
}

// Fields that describe the data but not where or how its voxels lie: read past.
const std::set<std::string> descriptive_fields = {"content",
                                                  "kinds",
                                                  "labels",
                                                  "centers",
                                                  "centerings",
                                                  "min",
                                                  "max",
                                                  "old min",
                                                  "old max",
                                                  "axis mins",
                                                  "axis maxs",
                                                  "thicknesses",
                                                  "sample units",
                                                  "measurement frame",
                                                  "number",
                                                  "space",
                                                  "space dimension",
                                                  "comment"};

/// "(a,b,c) (d,e,f) ..." as vectors; "none" is a non-spatial axis, which a scan cannot have.
std::vector<std::array<double, 3>> vectors(const std::string& h, const std::string& field,
                                           const std::string& value) {
    std::vector<std::array<double, 3>> out;
    std::size_t i = 0;
    while (true) {
        i = value.find_first_not_of(" \t", i);
        if (i == std::string::npos)
            break;
        if (value.compare(i, 4, "none") == 0)
            bad(fmt::format("'{}': {} has a non-spatial axis ('none'): not a 3-D scan", h, field));
        const auto close = value.find(')', i);
        if (value[i] != '(' || close == std::string::npos)
            bad(fmt::format("'{}': {} is not a list of (x,y,z) vectors: {}", h, field, value));
        std::array<double, 3> v{};
        const auto parts = split_fields(std::string_view(value).substr(i + 1, close - i - 1), ",");
        if (parts.size() != 3)
            bad(fmt::format("'{}': {} has a vector without 3 components: {}", h, field, value));
        for (std::size_t a = 0; a < 3; ++a)
            if (!parse_double(trim(parts[a]), v[a]) || !std::isfinite(v[a]))
                bad(fmt::format("'{}': {} is not numeric: {}", h, field, value));
        out.push_back(v);
        i = close + 1;
    }
    return out;
}

/// The three quoted unit strings of "space units" or "units", each a length unit, in metres;
/// nothing if they are all empty (unstated, as teem's unu writes them).
std::optional<std::array<double, 3>> units(const std::string& h, const std::string& field,
                                           const std::string& value) {
    std::vector<std::string> names;
    for (std::size_t i = value.find('"'); i != std::string::npos; i = value.find('"', i + 1)) {
        const auto close = value.find('"', i + 1);
        if (close == std::string::npos)
            bad(fmt::format("'{}': {} has an unclosed quote: {}", h, field, value));
        names.push_back(value.substr(i + 1, close - i - 1));
        i = close;
    }
    if (names.size() != 3)
        bad(fmt::format("'{}': {} needs 3 quoted units, found {}", h, field, names.size()));
    if (std::all_of(names.begin(), names.end(), [](const std::string& n) { return n.empty(); }))
        return std::nullopt;
    std::array<double, 3> m{};
    for (std::size_t a = 0; a < 3; ++a) {
        const auto u = length_unit_m(names[a]);
        if (!u)
            bad(fmt::format("'{}': {} '{}' is not a length unit (mm, um, m, ...)", h, field,
                            names[a]));
        m[a] = *u;
    }
    return m;
}

std::vector<unsigned char> inflate_all(const std::string& name,
                                       const std::vector<unsigned char>& packed) {
    z_stream z{};
    // 15 + 32: the window of any zlib or gzip stream, its header detected.
    if (inflateInit2(&z, 15 + 32) != Z_OK)
        throw std::runtime_error("zlib: cannot start inflating");
    std::vector<unsigned char> out;
    unsigned char chunk[1 << 16];
    z.next_in = const_cast<unsigned char*>(packed.data());
    z.avail_in = static_cast<uInt>(packed.size());
    int status = Z_OK;
    while (status == Z_OK) {
        z.next_out = chunk;
        z.avail_out = sizeof chunk;
        status = inflate(&z, Z_NO_FLUSH);
        out.insert(out.end(), chunk, chunk + (sizeof chunk - z.avail_out));
        if (status == Z_BUF_ERROR && z.avail_in == 0)
            break; // the stream ends early: truncated
    }
    inflateEnd(&z);
    if (status != Z_STREAM_END)
        bad(fmt::format("'{}': its gzip data is {}", name,
                        status == Z_BUF_ERROR ? "truncated" : "damaged"));
    return out;
}

} // namespace

Scan read_nrrd(const fs::path& header_path, RawVolume& raw) {
    const std::string h = header_path.string();
    std::ifstream in(header_path, std::ios::binary);
    if (!in)
        bad("cannot read '" + h + "'");
    std::string line;
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r')
        line.pop_back();
    if (line.rfind("NRRD000", 0) != 0 || line.size() != 8 || line[7] < '1' || line[7] > '5')
        bad("'" + h + "' is not an NRRD file (its first line is not NRRD0001 ... NRRD0005)");
    std::map<std::string, std::string> fields;
    int line_no = 1;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty())
            break; // the header ends; attached data follow
        if (line[0] == '#' || line.find(":=") != std::string::npos)
            continue; // a comment or a key/value pair
        const auto colon = line.find(": ");
        if (colon == std::string::npos)
            bad(fmt::format("'{}' line {}: expected 'field: value'", h, line_no));
        const std::string field = to_lower(trim(std::string_view(line).substr(0, colon)));
        const std::string value(trim(std::string_view(line).substr(colon + 2)));
        fields[field == "datafile" ? "data file" : field] = value;
        if (field == "data file" || field == "datafile")
            break; // detached: nothing but the data file follows the header's last field
    }
    const std::streamoff header_end = in ? std::streamoff(in.tellg()) : std::streamoff(-1);
    for (const char* required : {"type", "dimension", "sizes", "encoding"})
        if (!fields.count(required))
            bad(fmt::format("'{}': missing field '{}'", h, required));
    for (const auto& [field, value] : fields) {
        static const std::set<std::string> understood = {
            "type",     "dimension",        "sizes",       "encoding",     "endian",    "spacings",
            "units",    "space directions", "space units", "space origin", "data file", "byte skip",
            "line skip"};
        if (!understood.count(field) && !descriptive_fields.count(field))
            bad(fmt::format("'{}': the NRRD field '{}' is not supported", h, field));
    }
    if (fields["dimension"] != "3")
        bad(fmt::format("'{}': dimension must be 3 (a single-channel volume), found {}", h,
                        fields["dimension"]));
    const auto type = element_types().find(to_lower(fields["type"]));
    if (type == element_types().end())
        bad(fmt::format("'{}': type '{}' is not supported (8/16/32-bit integers or float)", h,
                        fields["type"]));
    raw.type = type->second;
    std::vector<std::int64_t> size;
    for (auto f : split_fields(fields["sizes"], " \t")) {
        std::int64_t v = 0;
        if (!parse_int64(f, v) || v < 1 || v > 1000000)
            bad(fmt::format("'{}': sizes must be positive integers: {}", h, fields["sizes"]));
        size.push_back(v);
    }
    if (size.size() != 3)
        bad(fmt::format("'{}': sizes needs 3 values, found {}", h, size.size()));
    raw.dims = {size[0], size[1], size[2]};
    const std::string encoding = to_lower(fields["encoding"]);
    const bool gzip = encoding == "gzip" || encoding == "gz";
    if (!gzip && encoding != "raw")
        bad(fmt::format("'{}': encoding '{}' is not supported (raw or gzip)", h,
                        fields["encoding"]));
    const std::size_t bytes = element_bytes(raw.type);
    bool big_endian = false;
    if (bytes > 1) {
        if (!fields.count("endian"))
            bad("'" + h + "': missing field 'endian' for multi-byte voxels");
        const std::string e = to_lower(fields["endian"]);
        if (e != "little" && e != "big")
            bad(fmt::format("'{}': endian must be little or big, found {}", h, fields["endian"]));
        big_endian = e == "big";
    }

    Scan scan;
    scan.format = "nrrd";
    std::optional<std::array<double, 3>> lengths;
    std::optional<std::array<double, 3>> unit_m;
    if (fields.count("space directions")) {
        const auto v = vectors(h, "space directions", fields["space directions"]);
        if (v.size() != 3)
            bad(fmt::format("'{}': space directions needs 3 vectors, found {}", h, v.size()));
        std::array<double, 3> l{};
        bool axis_aligned = true;
        for (std::size_t a = 0; a < 3; ++a) {
            l[a] = std::hypot(v[a][0], v[a][1], v[a][2]);
            for (std::size_t b = 0; b < 3; ++b)
                axis_aligned = axis_aligned && (a == b || v[a][b] == 0);
        }
        lengths = l;
        if (!axis_aligned)
            scan.notes.push_back(fmt::format("'{}': its space directions rotate the axes; the "
                                             "rotation is ignored, the scan read along its own "
                                             "axes with their lengths as the voxel size",
                                             h));
        if (fields.count("space units"))
            unit_m = units(h, "space units", fields["space units"]);
    } else if (fields.count("spacings")) {
        const auto s = header_numbers(h, "spacings", fields["spacings"], 3);
        lengths = {s[0], s[1], s[2]};
        if (fields.count("units"))
            unit_m = units(h, "units", fields["units"]);
    }
    if (lengths) {
        for (double l : *lengths)
            if (!(l > 0) || !std::isfinite(l))
                bad("'" + h + "': its voxel size must be positive");
        if (!unit_m) {
            unit_m = std::array<double, 3>{1e-3, 1e-3, 1e-3};
            scan.notes.push_back(fmt::format(
                "'{}' states no unit for its voxel size: read as millimetres, as 3D Slicer and "
                "ITK do",
                h));
        }
        for (std::size_t a = 0; a < 3; ++a)
            scan.gray.voxel_size_m[a] = (*lengths)[a] * (*unit_m)[a];
        scan.voxel_size_known = true;
    }
    if (fields.count("space origin")) {
        const auto o = vectors(h, "space origin", fields["space origin"]);
        if (o.size() != 1)
            bad(fmt::format("'{}': space origin needs one (x,y,z) vector", h));
        const auto u = unit_m.value_or(std::array<double, 3>{1e-3, 1e-3, 1e-3});
        scan.file_first_voxel_centre_m = {o[0][0] * u[0], o[0][1] * u[1], o[0][2] * u[2]};
    }

    // Where the voxels are: after the header, or in the data file (relative to the header).
    const bool detached = fields.count("data file") > 0;
    fs::path data_path = header_path;
    if (detached) {
        const std::string name = fields["data file"];
        if (name.rfind("LIST", 0) == 0 || name.find('%') != std::string::npos ||
            split_fields(name, " \t").size() != 1)
            bad(fmt::format("'{}': a data file list or pattern ('{}') is not supported", h, name));
        data_path =
            fs::path(name).is_absolute() ? fs::path(name) : header_path.parent_path() / name;
    } else if (header_end < 0) {
        bad("'" + h + "' has no data: its header is not followed by a blank line and the voxels");
    }
    std::ifstream data(data_path, std::ios::binary);
    if (!data)
        bad(fmt::format("'{}': data file '{}' does not exist", h, data_path.string()));
    if (!detached)
        data.seekg(header_end);
    std::int64_t line_skip = 0, byte_skip = 0;
    if (fields.count("line skip") &&
        (!parse_int64(fields["line skip"], line_skip) || line_skip < 0))
        bad(fmt::format("'{}': line skip must be an integer >= 0", h));
    if (fields.count("byte skip") &&
        (!parse_int64(fields["byte skip"], byte_skip) || byte_skip < -1))
        bad(fmt::format("'{}': byte skip must be an integer >= -1", h));
    for (std::int64_t i = 0; i < line_skip && std::getline(data, line); ++i) {
    }
    if (!data)
        bad(fmt::format("'{}' has fewer lines than its line skip ({})", data_path.string(),
                        line_skip));
    const std::streamoff start = data.tellg();
    data.seekg(0, std::ios::end);
    std::vector<unsigned char> stored(static_cast<std::size_t>(
        std::max<std::streamoff>(std::streamoff(data.tellg()) - start, 0)));
    data.seekg(start);
    data.read(reinterpret_cast<char*>(stored.data()), static_cast<std::streamsize>(stored.size()));
    if (!data)
        bad("cannot read voxel data from '" + data_path.string() + "'");
    if (gzip)
        stored = inflate_all(data_path.string(), stored);
    const std::size_t expected = raw.dims.count() * bytes;
    std::size_t offset = 0;
    if (byte_skip == -1)
        offset = stored.size() >= expected ? stored.size() - expected : 0;
    else
        offset = static_cast<std::size_t>(byte_skip);
    if (stored.size() < offset + expected)
        bad(fmt::format("'{}' is truncated: {} bytes of voxel data expected, {} found",
                        data_path.string(), expected,
                        stored.size() > offset ? stored.size() - offset : 0));
    if (stored.size() > offset + expected)
        bad(fmt::format("'{}' is larger than sizes x type says ({} bytes of voxel data expected, "
                        "{} found)",
                        data_path.string(), expected, stored.size() - offset));
    stored.erase(stored.begin(), stored.begin() + static_cast<std::ptrdiff_t>(offset));
    raw.bytes = std::move(stored);
    if (big_endian)
        raw.reverse_byte_order();
    scan.source_dims = raw.dims;
    scan.box = whole(raw.dims);
    return scan;
}

namespace {

/// The header, then `v`'s values as `Stored`, little-endian (this machine's order, checked).
template <class Stored, class T>
void write_nrrd_as(const fs::path& file, const Volume<T>& v, const char* type,
                   const std::string& provenance_json) {
    static_assert(std::is_unsigned_v<Stored>);
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "NRRD writer assumes little-endian");
    std::ofstream out(file, std::ios::binary);
    out << "NRRD0004\n";
    if (!provenance_json.empty())
        out << "# provenance: " << nlohmann::json::parse(provenance_json).dump() << '\n';
    const auto& vs = v.voxel_size_m;
    out << "type: " << type << "\ndimension: 3\n"
        << fmt::format("sizes: {} {} {}\n", v.dims.nx, v.dims.ny, v.dims.nz)
        << fmt::format("spacings: {:.17g} {:.17g} {:.17g}\n", vs[0] * 1e3, vs[1] * 1e3, vs[2] * 1e3)
        << "units: \"mm\" \"mm\" \"mm\"\n"
        // Voxels are cells whose first one has its corner at 0 (tomodem's frame).
        << "centers: cell cell cell\naxis mins: 0 0 0\n"
        << (sizeof(Stored) > 1 ? "endian: little\n" : "") << "encoding: raw\n\n";
    write_values_as<Stored>(out, v);
    finish_output(out, file);
}

} // namespace

void write_nrrd(const fs::path& file, const Volume<std::uint16_t>& gray, int bit_depth,
                const std::string& provenance_json) {
    check_bit_depth(gray, bit_depth);
    if (bit_depth == 16)
        write_nrrd_as<std::uint16_t>(file, gray, "uint16", provenance_json);
    else
        write_nrrd_as<std::uint8_t>(file, gray, "uint8", provenance_json);
}

void write_nrrd(const fs::path& file, const Volume<std::uint8_t>& labels,
                const std::string& provenance_json) {
    write_nrrd_as<std::uint8_t>(file, labels, "uint8", provenance_json);
}

void write_nrrd(const fs::path& file, const Volume<std::int32_t>& ids,
                const std::string& provenance_json) {
    if (id_bits(ids) == 16)
        write_nrrd_as<std::uint16_t>(file, ids, "uint16", provenance_json);
    else
        write_nrrd_as<std::uint32_t>(file, ids, "uint32", provenance_json);
}

} // namespace tomodem::volume
