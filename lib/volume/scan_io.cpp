// SPDX-License-Identifier: GPL-3.0-or-later
#include "volume/scan_io.hpp"

#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/text.hpp"
#include "volume/nrrd.hpp"
#include "volume/raw_volume.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tiffio.h>
#include <type_traits>
#include <unistd.h>

namespace tomodem::volume {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const std::string& message) {
    throw InputError(message);
}

bool is_tiff(const fs::path& p) {
    const std::string ext = to_lower(p.extension().string());
    return ext == ".tif" || ext == ".tiff";
}

bool is_slice_file(const fs::path& p) {
    return is_tiff(p) || to_lower(p.extension().string()) == ".png";
}

template <class T> void to_gray(const RawVolume& raw, const std::string& name, Scan& scan) {
    const std::size_t n = raw.dims.count();
    const auto value = [&](std::size_t i) {
        T x;
        std::memcpy(&x, raw.bytes.data() + i * sizeof(T), sizeof(T));
        return static_cast<double>(x);
    };
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool integral = true;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = value(i);
        if (!std::isfinite(x))
            bad("'" + name + "' holds a NaN or infinite intensity");
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        integral = integral && x == std::floor(x);
    }
    auto& g = scan.gray;
    g.dims = raw.dims;
    g.values.resize(n);
    scan.element_type = element_name(raw.type);
    if (integral && lo >= 0 && hi <= 65535) {
        for (std::size_t i = 0; i < n; ++i)
            g.values[i] = static_cast<std::uint16_t>(value(i));
        scan.bit_depth = sizeof(T) == 1 ? 8 : 16;
        return;
    }
    // Not representable as 16-bit gray levels: map [lo, hi] linearly onto 0..65535.
    const double scale = hi > lo ? (hi - lo) / 65535.0 : 1.0;
    for (std::size_t i = 0; i < n; ++i)
        g.values[i] = static_cast<std::uint16_t>(std::lround((value(i) - lo) / scale));
    scan.bit_depth = 16;
    scan.intensity_offset = lo;
    scan.intensity_scale = scale;
    scan.notes.push_back(fmt::format(
        "{} intensities in [{:g}, {:g}] mapped linearly onto gray levels 0..65535 "
        "(intensity = {:g} + {:g} x gray); gray-level options and outputs are in these levels",
        scan.element_type, lo, hi, lo, scale));
}

void raw_to_gray(const RawVolume& raw, const std::string& name, Scan& scan) {
    with_element_type(raw.type, [&](auto x) { to_gray<decltype(x)>(raw, name, scan); });
}

// libtiff reports through global handlers; keep its last message for our one-line errors.
thread_local std::string tiff_message;

// The format attribute tells the compiler that libtiff passes the format with its arguments.
__attribute__((format(printf, 2, 0))) void tiff_handler(const char*, const char* format,
                                                        va_list args) {
    char buffer[512];
    std::vsnprintf(buffer, sizeof buffer, format, args);
    tiff_message = buffer;
}

void install_tiff_handlers() {
    static const bool done = [] {
        TIFFSetErrorHandler(tiff_handler);
        TIFFSetWarningHandler(nullptr);
        return true;
    }();
    (void)done;
}

struct TiffCloser {
    void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffPtr = std::unique_ptr<TIFF, TiffCloser>;

TiffPtr open_tiff(const fs::path& file, const char* mode) {
    install_tiff_handlers();
    tiff_message.clear();
    TiffPtr t(TIFFOpen(file.string().c_str(), mode));
    if (!t)
        bad("cannot decode TIFF '" + file.string() + "'" +
            (tiff_message.empty() ? "" : ": " + tiff_message));
    return t;
}

/// The key=value lines of an ImageDescription (ImageJ's and ours).
std::map<std::string, std::string> description_keys(TIFF* t) {
    std::map<std::string, std::string> keys;
    char* text = nullptr;
    if (!TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &text) || !text)
        return keys;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const auto eq = line.find('=');
        if (eq != std::string::npos)
            keys[std::string(trim(line.substr(0, eq)))] = std::string(trim(line.substr(eq + 1)));
    }
    return keys;
}

/// The voxel size the current page states: our exact key, else XResolution/YResolution in the
/// ImageJ `unit=` or the ResolutionUnit (inch, cm), z from ImageJ's `spacing=` (else z = x).
std::optional<std::array<double, 3>> tiff_voxel_size(TIFF* t, const std::string& name,
                                                     std::vector<std::string>& notes) {
    const auto keys = description_keys(t);
    if (auto it = keys.find("tomodem_voxel_size_m"); it != keys.end()) {
        std::vector<double> v;
        for (auto f : split_fields(it->second, " \t")) {
            double x = 0;
            if (!parse_double(f, x) || !(x > 0) || !std::isfinite(x))
                bad("'" + name + "': tomodem_voxel_size_m must be three positive numbers");
            v.push_back(x);
        }
        if (v.size() != 3)
            bad("'" + name + "': tomodem_voxel_size_m must be three positive numbers");
        return std::array<double, 3>{v[0], v[1], v[2]};
    }
    float xres = 0, yres = 0;
    std::uint16_t res_unit = RESUNIT_INCH;
    if (!TIFFGetField(t, TIFFTAG_XRESOLUTION, &xres) || !(xres > 0) || !std::isfinite(xres))
        return std::nullopt;
    if (!TIFFGetField(t, TIFFTAG_YRESOLUTION, &yres) || !(yres > 0) || !std::isfinite(yres))
        yres = xres;
    TIFFGetFieldDefaulted(t, TIFFTAG_RESOLUTIONUNIT, &res_unit);
    std::optional<double> unit;
    if (auto it = keys.find("unit"); keys.count("ImageJ") && it != keys.end())
        unit = length_unit_m(it->second);
    else if (res_unit == RESUNIT_INCH)
        unit = 0.0254;
    else if (res_unit == RESUNIT_CENTIMETER)
        unit = 1e-2;
    if (!unit)
        return std::nullopt;
    const double x = *unit / xres, y = *unit / yres;
    double z = x;
    double spacing = 0;
    if (auto it = keys.find("spacing");
        it != keys.end() && parse_double(it->second, spacing) && spacing > 0)
        z = std::fabs(spacing) * *unit;
    else
        notes.push_back(fmt::format("'{}' gives no z spacing: taken equal to x, {:g} m", name, x));
    return std::array<double, 3>{x, y, z};
}

Element tiff_element(TIFF* t, const std::string& name) {
    std::uint16_t bits = 0, samples = 1, format = SAMPLEFORMAT_UINT;
    TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &samples);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &format);
    if (samples != 1)
        bad(fmt::format("'{}' has {} channels; expected a single-channel gray image", name,
                        samples));
    if (format == SAMPLEFORMAT_UINT && bits == 8)
        return Element::u8;
    if (format == SAMPLEFORMAT_UINT && bits == 16)
        return Element::u16;
    if (format == SAMPLEFORMAT_UINT && bits == 32)
        return Element::u32;
    if (format == SAMPLEFORMAT_INT && bits == 8)
        return Element::i8;
    if (format == SAMPLEFORMAT_INT && bits == 16)
        return Element::i16;
    if (format == SAMPLEFORMAT_INT && bits == 32)
        return Element::i32;
    if (format == SAMPLEFORMAT_IEEEFP && bits == 32)
        return Element::f32;
    bad(fmt::format("'{}' has {}-bit samples of format {}; supported: 8/16/32-bit signed or "
                    "unsigned integers, 32-bit floats",
                    name, bits, format));
}

/// Checks the current page against (or, on the first page, sets) the volume's type and size,
/// then decodes it into slice z.
void read_tiff_page(TIFF* t, const std::string& name, std::int64_t z, std::int64_t nz,
                    RawVolume& raw) {
    std::uint32_t w = 0, h = 0;
    TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h);
    const Element type = tiff_element(t, name);
    if (z == 0) {
        if (w == 0 || h == 0)
            bad("'" + name + "' has no pixels");
        raw.type = type;
        raw.dims = {w, h, nz};
        raw.bytes.assign(raw.dims.count() * element_bytes(type), 0);
    } else {
        if (w != raw.dims.nx || h != raw.dims.ny)
            bad(fmt::format("'{}' is {}x{} pixels but the first slice is {}x{}", name, w, h,
                            raw.dims.nx, raw.dims.ny));
        if (type != raw.type)
            bad(fmt::format("'{}' is {} but the first slice is {}", name, element_name(type),
                            element_name(raw.type)));
    }
    const std::size_t bytes = element_bytes(type);
    unsigned char* out = raw.slice(z);
    const auto failed = [&] {
        bad("cannot decode '" + name + "'" + (tiff_message.empty() ? "" : ": " + tiff_message));
    };
    if (TIFFIsTiled(t)) {
        std::uint32_t tw = 0, th = 0;
        TIFFGetField(t, TIFFTAG_TILEWIDTH, &tw);
        TIFFGetField(t, TIFFTAG_TILELENGTH, &th);
        std::vector<unsigned char> tile(static_cast<std::size_t>(TIFFTileSize(t)));
        if (tw == 0 || th == 0 || tile.size() < std::size_t{tw} * th * bytes)
            failed();
        for (std::uint32_t y0 = 0; y0 < h; y0 += th)
            for (std::uint32_t x0 = 0; x0 < w; x0 += tw) {
                if (TIFFReadTile(t, tile.data(), x0, y0, 0, 0) < 0)
                    failed();
                const std::uint32_t cols = std::min(tw, w - x0), rows = std::min(th, h - y0);
                for (std::uint32_t r = 0; r < rows; ++r)
                    std::memcpy(out + ((std::size_t{y0} + r) * w + x0) * bytes,
                                tile.data() + std::size_t{r} * tw * bytes, cols * bytes);
            }
    } else {
        if (static_cast<std::size_t>(TIFFScanlineSize(t)) != std::size_t{w} * bytes)
            failed();
        for (std::uint32_t y = 0; y < h; ++y)
            if (TIFFReadScanline(t, out + std::size_t{y} * w * bytes, y, 0) < 0)
                failed();
    }
}

/// What `work` printed on stderr, which is caught instead of printed: libpng writes its
/// errors and warnings there before OpenCV's imread returns, beside the tool's one error line.
template <class Work> std::string caught_stderr(Work&& work) {
    std::fflush(stderr);
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::tmpfile(), &std::fclose);
    const int saved = file ? ::dup(STDERR_FILENO) : -1;
    if (saved < 0 || ::dup2(::fileno(file.get()), STDERR_FILENO) < 0) {
        if (saved >= 0)
            ::close(saved);
        work();
        return {};
    }
    struct Restore {
        int saved;
        ~Restore() {
            std::fflush(stderr);
            ::dup2(saved, STDERR_FILENO);
            ::close(saved);
        }
    };
    {
        const Restore restore{saved};
        work();
    }
    std::string text;
    std::rewind(file.get());
    for (int c; (c = std::fgetc(file.get())) != EOF;)
        text += c == '\n' ? ' ' : static_cast<char>(c);
    return std::string(trim(text));
}

/// A PNG slice through OpenCV (8- or 16-bit unsigned).
void read_png_page(const fs::path& file, std::int64_t z, std::int64_t nz, RawVolume& raw) {
    const std::string name = file.string();
    cv::Mat m;
    const std::string said = caught_stderr([&] { m = cv::imread(name, cv::IMREAD_UNCHANGED); });
    if (m.empty())
        bad("cannot decode image '" + name + "'" + (said.empty() ? "" : " (" + said + ")"));
    if (m.channels() != 1)
        bad(fmt::format("'{}' has {} channels; expected a single-channel gray image", name,
                        m.channels()));
    if (m.depth() != CV_8U && m.depth() != CV_16U)
        bad("'" + name + "' is neither 8-bit nor 16-bit unsigned");
    const Element type = m.depth() == CV_8U ? Element::u8 : Element::u16;
    if (z == 0) {
        raw.type = type;
        raw.dims = {m.cols, m.rows, nz};
        raw.bytes.assign(raw.dims.count() * element_bytes(type), 0);
    } else if (m.cols != raw.dims.nx || m.rows != raw.dims.ny) {
        bad(fmt::format("'{}' is {}x{} pixels but the first slice is {}x{}", name, m.cols, m.rows,
                        raw.dims.nx, raw.dims.ny));
    } else if (type != raw.type) {
        bad(fmt::format("'{}' is {} but the first slice is {}", name, element_name(type),
                        element_name(raw.type)));
    }
    const std::size_t row = static_cast<std::size_t>(m.cols) * element_bytes(type);
    for (int y = 0; y < m.rows; ++y)
        std::memcpy(raw.slice(z) + static_cast<std::size_t>(y) * row, m.ptr(y), row);
}

/// Slices [z0, z1) of `n`: all of them, or the ROI's.
std::array<std::int64_t, 2> slices_to_read(const std::optional<RoiSpec>& roi, std::int64_t n) {
    return roi ? resolve_axis(*roi, 2, n) : std::array<std::int64_t, 2>{0, n};
}

/// What a reader of slices read: slices [z0, z1) of a volume of nz.
void set_slices_read(Scan& scan, const RawVolume& raw, std::int64_t nz,
                     std::array<std::int64_t, 2> z) {
    const auto& d = raw.dims;
    scan.source_dims = {d.nx, d.ny, nz};
    scan.box = {{0, 0, z[0]}, {d.nx, d.ny, z[1]}};
}

// The readers of the three forms fill `raw` with the voxels as stored and return the scan's
// metadata; read_scan makes gray levels of them, read_id_volume ids.
Scan read_slices(const fs::path& dir, const std::optional<RoiSpec>& roi, RawVolume& raw) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && is_slice_file(e.path()))
            files.push_back(e.path());
    if (files.empty())
        bad("directory '" + dir.string() + "' holds no .tif, .tiff or .png slices");
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
        return natural_less(a.filename().string(), b.filename().string());
    });
    Scan scan;
    scan.format = "slices";
    std::optional<std::array<double, 3>> tagged;
    const auto nz = static_cast<std::int64_t>(files.size());
    const auto range = slices_to_read(roi, nz);
    const std::int64_t reading = range[1] - range[0];
    for (std::int64_t z = 0; z < reading; ++z) {
        const fs::path& f = files[static_cast<std::size_t>(range[0] + z)];
        if (!is_tiff(f)) {
            read_png_page(f, z, reading, raw);
            continue;
        }
        const auto t = open_tiff(f, "r");
        if (z == 0)
            tagged = tiff_voxel_size(t.get(), f.string(), scan.notes);
        read_tiff_page(t.get(), f.string(), z, reading, raw);
    }
    set_slices_read(scan, raw, nz, range);
    const fs::path sidecar = dir / slice_sidecar_name;
    if (fs::exists(sidecar)) {
        try {
            std::ifstream in(sidecar);
            const auto j = nlohmann::json::parse(in);
            const auto vs = j.at("voxel_size_m").get<std::vector<double>>();
            if (vs.size() != 3 || !std::all_of(vs.begin(), vs.end(),
                                               [](double v) { return std::isfinite(v) && v > 0; }))
                bad("'" + sidecar.string() + "': voxel_size_m must be three positive numbers");
            scan.gray.voxel_size_m = {vs[0], vs[1], vs[2]};
            scan.voxel_size_known = true;
            // A lost, extra or stale slice would shift every slice after it.
            if (j.contains("dims")) {
                const auto n = j.at("dims").get<std::vector<std::int64_t>>();
                const auto& d = raw.dims;
                if (n.size() != 3 || n[0] != d.nx || n[1] != d.ny || n[2] != nz)
                    bad(fmt::format("'{}' holds {} slices of {}x{} pixels but its {} says {}: a "
                                    "slice is missing, or a file there is not one of its slices",
                                    dir.string(), nz, d.nx, d.ny, slice_sidecar_name,
                                    fmt::join(n, "x")));
            }
        } catch (const nlohmann::json::exception& e) {
            bad("'" + sidecar.string() + "' is not a valid scan sidecar: " + e.what());
        }
    } else if (tagged) {
        scan.gray.voxel_size_m = *tagged;
        scan.voxel_size_known = true;
    }
    return scan;
}

Scan read_multipage(const fs::path& file, const std::optional<RoiSpec>& roi, RawVolume& raw) {
    const std::string name = file.string();
    const auto t = open_tiff(file, "r");
    const auto pages = static_cast<std::int64_t>(TIFFNumberOfDirectories(t.get()));
    if (pages < 1)
        bad("cannot decode TIFF '" + name + "'");
    // A truncated file loses its last pages with no error from libtiff: ImageJ's description
    // (ours too) says how many there are.
    const auto keys = description_keys(t.get());
    if (const auto it = keys.find("images"); it != keys.end()) {
        std::int64_t stated = 0;
        if (parse_int64(it->second, stated) && stated != pages)
            bad(fmt::format("'{}' holds {} pages but its description says {}: the file is "
                            "truncated or damaged",
                            name, pages, stated));
    }
    Scan scan;
    scan.format = "multipage-tiff";
    const auto tagged = tiff_voxel_size(t.get(), name, scan.notes);
    const auto range = slices_to_read(roi, pages);
    for (std::int64_t z = range[0]; z < range[1]; ++z) {
        if (!TIFFSetDirectory(t.get(), static_cast<tdir_t>(z)))
            bad(fmt::format("cannot decode '{}' page {}", name, z));
        read_tiff_page(t.get(), fmt::format("{} page {}", name, z), z - range[0],
                       range[1] - range[0], raw);
    }
    set_slices_read(scan, raw, pages, range);
    if (tagged) {
        scan.gray.voxel_size_m = *tagged;
        scan.voxel_size_known = true;
    }
    return scan;
}

/// A note on where the file's frame puts the first voxel's centre (`field`, in
/// scan.file_first_voxel_centre_m), which is not applied, unless it is the half voxel that
/// tomodem itself writes.
void note_first_voxel_centre(Scan& scan, const std::string& h, const char* field) {
    if (!scan.file_first_voxel_centre_m)
        return;
    const auto& c = *scan.file_first_voxel_centre_m;
    const auto& vs = scan.gray.voxel_size_m;
    std::array<double, 3> shift{};
    bool ours = true;
    for (std::size_t a = 0; a < 3; ++a) {
        shift[a] = c[a] - 0.5 * vs[a];
        ours = ours && std::abs(shift[a]) <= 1e-6 * vs[a];
    }
    if (!scan.voxel_size_known)
        scan.notes.push_back(
            fmt::format("'{}': its {} puts the first voxel's centre at ({:g}, {:g}, {:g}) mm; "
                        "positions here have that voxel's corner at 0",
                        h, field, c[0] * 1e3, c[1] * 1e3, c[2] * 1e3));
    else if (!ours)
        scan.notes.push_back(fmt::format(
            "'{}': its {} puts the first voxel's centre at ({:g}, {:g}, {:g}) mm; "
            "positions here have that voxel's corner at 0: add ({:g}, {:g}, {:g}) mm to go "
            "back to the file's frame",
            h, field, c[0] * 1e3, c[1] * 1e3, c[2] * 1e3, shift[0] * 1e3, shift[1] * 1e3,
            shift[2] * 1e3));
}

// MetaImage keys we understand; anything else is a typo or a feature we do not support.
const std::set<std::string> known_mhd_keys = {"ObjectType",
                                              "NDims",
                                              "DimSize",
                                              "ElementType",
                                              "ElementSpacing",
                                              "ElementSize",
                                              "ElementDataFile",
                                              "HeaderSize",
                                              "BinaryData",
                                              "BinaryDataByteOrderMSB",
                                              "ElementByteOrderMSB",
                                              "CompressedData",
                                              "ElementNumberOfChannels",
                                              "Offset",
                                              "Origin",
                                              "Position",
                                              "TransformMatrix",
                                              "Rotation",
                                              "Orientation",
                                              "CenterOfRotation",
                                              "AnatomicalOrientation",
                                              "Comment",
                                              "ObjectSubType",
                                              "Name"};

bool truthy(const std::string& v) {
    const std::string l = to_lower(v);
    return l == "true" || l == "1";
}

Scan read_mhd(const fs::path& header_path, RawVolume& raw) {
    std::ifstream in(header_path);
    if (!in)
        bad("cannot read '" + header_path.string() + "'");
    const std::string h = header_path.string();
    std::map<std::string, std::string> keys;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        const auto t = trim(line);
        if (t.empty())
            continue;
        const auto eq = t.find('=');
        if (eq == std::string_view::npos)
            bad(fmt::format("'{}' line {}: expected 'Key = Value'", h, line_no));
        const std::string key(trim(t.substr(0, eq)));
        const std::string value(trim(t.substr(eq + 1)));
        if (!known_mhd_keys.count(key))
            bad(fmt::format("'{}' line {}: unknown MetaImage key '{}'", h, line_no, key));
        keys[key] = value;
        if (key == "ElementDataFile")
            break; // the header ends here (data may follow: LOCAL)
    }
    const std::streamoff header_end = in.tellg();
    for (const char* required : {"NDims", "DimSize", "ElementType", "ElementDataFile"})
        if (!keys.count(required))
            bad("'" + h + "': missing key " + required);
    if (keys["NDims"] != "3")
        bad("'" + h + "': NDims must be 3, found " + keys["NDims"]);
    if (keys.count("CompressedData") && truthy(keys["CompressedData"]))
        bad("'" + h + "': compressed MetaImage data is not supported");
    if (keys.count("BinaryData") && !truthy(keys["BinaryData"]))
        bad("'" + h + "': only binary MetaImage data is supported");
    if (keys.count("ElementNumberOfChannels") && keys["ElementNumberOfChannels"] != "1")
        bad("'" + h + "': only single-channel volumes are supported");

    Scan scan;
    scan.format = "mhd";
    const auto dim = header_numbers(h, "DimSize", keys["DimSize"], 3);
    for (double d : dim)
        if (d < 1 || d != std::floor(d) || d > 1e6)
            bad("'" + h + "': DimSize must be positive integers");
    raw.dims = {static_cast<std::int64_t>(dim[0]), static_cast<std::int64_t>(dim[1]),
                static_cast<std::int64_t>(dim[2])};
    static const std::map<std::string, Element> types = {
        {"MET_UCHAR", Element::u8},  {"MET_CHAR", Element::i8},  {"MET_USHORT", Element::u16},
        {"MET_SHORT", Element::i16}, {"MET_UINT", Element::u32}, {"MET_INT", Element::i32},
        {"MET_FLOAT", Element::f32}};
    const auto type = types.find(keys["ElementType"]);
    if (type == types.end())
        bad("'" + h + "': ElementType " + keys["ElementType"] +
            " is not supported (MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, "
            "MET_FLOAT)");
    raw.type = type->second;
    const std::size_t bytes = element_bytes(raw.type);
    const std::string spacing_key = keys.count("ElementSpacing") ? "ElementSpacing" : "ElementSize";
    if (keys.count(spacing_key)) {
        const auto s = header_numbers(h, spacing_key, keys[spacing_key], 3);
        for (double v : s)
            if (!(v > 0) || !std::isfinite(v))
                bad("'" + h + "': " + spacing_key + " must be positive");
        // MetaImage spacing is in millimetres by convention.
        scan.gray.voxel_size_m = {s[0] * 1e-3, s[1] * 1e-3, s[2] * 1e-3};
        scan.voxel_size_known = true;
    }
    // Offset (or its synonyms Origin, Position) places the first voxel's centre in the file's
    // frame. tomodem's frame has that voxel's corner at 0 (formats.md), so the offset is not
    // applied; it is kept, and a note says how to go back unless it is the half voxel that
    // tomodem itself writes.
    for (const char* key : {"Offset", "Origin", "Position"})
        if (keys.count(key)) {
            const auto o = header_numbers(h, key, keys[key], 3);
            for (double v : o)
                if (!std::isfinite(v))
                    bad("'" + h + "': " + key + " must be finite");
            scan.file_first_voxel_centre_m = {o[0] * 1e-3, o[1] * 1e-3, o[2] * 1e-3};
            break;
        }
    note_first_voxel_centre(scan, h, "Offset");
    if (keys.count("TransformMatrix")) {
        const auto m = header_numbers(h, "TransformMatrix", keys["TransformMatrix"], 9);
        const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        if (!std::equal(m.begin(), m.end(), identity))
            scan.notes.push_back(fmt::format("'{}': its TransformMatrix (a rotation of the axes) "
                                             "is ignored: the scan is read along its own axes",
                                             h));
    }
    const bool msb =
        (keys.count("BinaryDataByteOrderMSB") && truthy(keys["BinaryDataByteOrderMSB"])) ||
        (keys.count("ElementByteOrderMSB") && truthy(keys["ElementByteOrderMSB"]));

    const std::string data_name = keys["ElementDataFile"];
    const bool local = data_name == "LOCAL";
    const fs::path data_path = local ? header_path : header_path.parent_path() / data_name;
    std::error_code ec;
    if (!fs::is_regular_file(data_path, ec))
        bad("'" + h + "': data file '" + data_path.string() + "' does not exist");
    const std::uintmax_t file_size = fs::file_size(data_path);
    const std::uintmax_t expected = raw.dims.count() * bytes;
    std::uintmax_t offset = local ? static_cast<std::uintmax_t>(header_end) : 0;
    if (keys.count("HeaderSize")) {
        double hs = 0;
        if (!parse_double(keys["HeaderSize"], hs) || hs < -1 || hs != std::floor(hs))
            bad("'" + h + "': HeaderSize must be an integer >= -1");
        // Checked as a double: a size beyond the file may be beyond any integer type too.
        if (hs > static_cast<double>(file_size))
            bad(fmt::format("'{}': HeaderSize {} is beyond the end of '{}' ({} bytes)", h,
                            keys["HeaderSize"], data_path.string(), file_size));
        offset = hs < 0 ? (file_size >= expected ? file_size - expected : 0)
                        : static_cast<std::uintmax_t>(hs);
    }
    if (file_size < offset + expected)
        bad(fmt::format("'{}' is truncated: {} bytes of voxel data expected, {} found",
                        data_path.string(), expected, file_size > offset ? file_size - offset : 0));
    if (file_size > offset + expected)
        bad(fmt::format("'{}' is larger than DimSize x ElementType says ({} bytes expected after "
                        "the header, {} found)",
                        data_path.string(), expected, file_size - offset));

    std::ifstream in_raw(data_path, std::ios::binary);
    in_raw.seekg(static_cast<std::streamoff>(offset));
    raw.bytes.resize(expected);
    in_raw.read(reinterpret_cast<char*>(raw.bytes.data()), static_cast<std::streamsize>(expected));
    if (!in_raw)
        bad("cannot read voxel data from '" + data_path.string() + "'");
    if (msb)
        raw.reverse_byte_order();
    scan.source_dims = raw.dims;
    scan.box = whole(raw.dims);
    return scan;
}

Scan read_vdb_scan(const fs::path& file, const std::string& grid) {
    Scan scan;
    scan.format = "vdb";
    const Volume<float> g = read_vdb_gray(file, grid);
    scan.gray.dims = g.dims;
    scan.gray.voxel_size_m = g.voxel_size_m;
    scan.gray.values.resize(g.values.size());
    float max_value = 0;
    for (std::size_t i = 0; i < g.values.size(); ++i) {
        const float x = g.values[i];
        if (!(x >= 0 && x <= 65535))
            bad("'" + file.string() + "': gray levels must lie in [0, 65535]");
        max_value = std::max(max_value, x);
        scan.gray.values[i] = static_cast<std::uint16_t>(std::lround(x));
    }
    scan.bit_depth = max_value <= 255 ? 8 : 16;
    scan.element_type = "float32";
    scan.voxel_size_known = true;
    return scan;
}

} // namespace

namespace {

/// A slice directory, multipage TIFF or MetaImage, as stored.
Scan read_raw(const fs::path& path, const std::optional<RoiSpec>& roi, RawVolume& raw) {
    std::error_code ec;
    const std::string ext = to_lower(path.extension().string());
    if (fs::is_directory(path, ec))
        return read_slices(path, roi, raw);
    if (ext == ".tif" || ext == ".tiff")
        return read_multipage(path, roi, raw);
    if (ext == ".mhd" || ext == ".mha")
        return read_mhd(path, raw);
    if (ext == ".nrrd" || ext == ".nhdr") {
        Scan scan = read_nrrd(path, raw);
        note_first_voxel_centre(scan, path.string(), "space origin");
        return scan;
    }
    bad("'" + path.string() +
        "' is not a scan: expected a slice directory, .tif/.tiff, .mhd, .nrrd/.nhdr or .vdb");
}

template <class T>
void to_ids(const RawVolume& raw, const std::string& name, Volume<std::int32_t>& ids) {
    for (std::size_t i = 0; i < ids.values.size(); ++i) {
        T x;
        std::memcpy(&x, raw.bytes.data() + i * sizeof(T), sizeof(T));
        if constexpr (std::is_signed_v<T>) {
            if (x < 0)
                bad(fmt::format("'{}' is no id volume: it holds the negative value {}", name, x));
        }
        if constexpr (sizeof(T) == 4 && !std::is_signed_v<T>) {
            if (x > static_cast<T>(std::numeric_limits<std::int32_t>::max()))
                bad(fmt::format("'{}' holds the id {}, beyond 2^31 - 1", name, x));
        }
        ids.values[i] = static_cast<std::int32_t>(x);
    }
}

} // namespace

Volume<std::int32_t> read_id_volume(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        bad("id volume '" + path.string() + "' does not exist");
    RawVolume raw;
    const Scan scan = read_raw(path, std::nullopt, raw);
    if (!scan.voxel_size_known)
        bad("'" + path.string() +
            "' does not state its voxel size (no scan.json, TIFF resolution, MetaImage "
            "ElementSpacing or NRRD spacings)");
    Volume<std::int32_t> ids(raw.dims, scan.gray.voxel_size_m);
    const std::string name = path.string();
    with_element_type(raw.type, [&](auto x) {
        using T = decltype(x);
        if constexpr (std::is_floating_point_v<T>)
            bad("'" + name + "' is no id volume: its values are 32-bit floats, not integers");
        else
            to_ids<T>(raw, name, ids);
    });
    return ids;
}

void cut_to_roi(Scan& scan, const RoiSpec& roi) {
    // The slice readers read the box's slices only: the rest of the box is cut here.
    const Box box = resolve_roi(roi, scan.source_dims);
    Box read = box;
    for (std::size_t a = 0; a < 3; ++a) {
        read.begin[a] -= scan.box.begin[a];
        read.end[a] -= scan.box.begin[a];
    }
    if (read.dims() != scan.gray.dims)
        scan.gray = crop(scan.gray, read);
    scan.box = box;
}

Scan read_scan(const fs::path& path, const ScanReadOptions& options) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        bad("scan '" + path.string() + "' does not exist");
    Scan scan;
    if (to_lower(path.extension().string()) == ".vdb") {
        scan = read_vdb_scan(path, options.vdb_grid);
        scan.source_dims = scan.gray.dims;
        scan.box = whole(scan.gray.dims);
    } else {
        RawVolume raw;
        scan = read_raw(path, options.roi, raw);
        raw_to_gray(raw, path.string(), scan);
    }
    if (options.roi)
        cut_to_roi(scan, *options.roi);
    if (options.voxel_size_m) {
        for (double v : *options.voxel_size_m)
            if (!(v > 0) || !std::isfinite(v))
                bad("the voxel size must be positive");
        scan.gray.voxel_size_m = *options.voxel_size_m;
        scan.voxel_size_known = true;
    }
    if (!scan.voxel_size_known && options.require_voxel_size)
        bad("'" + path.string() +
            "' does not state its voxel size (no scan.json, TIFF resolution, MetaImage "
            "ElementSpacing or NRRD spacings): pass --voxel-size");
    return scan;
}

namespace {

/// The description Fiji reads (unit, z spacing, stack size) plus our exact voxel size and the
/// provenance, one key=value per line.
std::string tiff_description(const std::array<double, 3>& vs, std::int64_t pages,
                             const std::string& provenance_json) {
    std::string d = "ImageJ=1.11a\n";
    if (pages > 1)
        d += fmt::format("images={}\nslices={}\n", pages, pages);
    d += fmt::format("unit=cm\nspacing={:.17g}\nloop=false\n", vs[2] * 1e2);
    d += fmt::format("tomodem_voxel_size_m={:.17g} {:.17g} {:.17g}\n", vs[0], vs[1], vs[2]);
    if (!provenance_json.empty())
        d += "provenance=" + nlohmann::json::parse(provenance_json).dump() + "\n";
    return d;
}

/// Writes slices [z0, z0 + count) of `v` as the pages of one TIFF of unsigned `Stored`
/// samples: deflate, the voxel size in XResolution/YResolution (pixels per cm) and in the
/// description.
template <class Stored, class T>
void write_tiff_pages(const fs::path& file, const Volume<T>& v, std::int64_t z0, std::int64_t count,
                      const std::string& description) {
    const auto fail = [&] {
        throw std::runtime_error("cannot write '" + file.string() + "'" +
                                 (tiff_message.empty() ? "" : ": " + tiff_message));
    };
    install_tiff_handlers();
    tiff_message.clear();
    TiffPtr t(TIFFOpen(file.string().c_str(), "w"));
    if (!t)
        fail();
    const auto w = static_cast<std::uint32_t>(v.dims.nx);
    const auto h = static_cast<std::uint32_t>(v.dims.ny);
    std::vector<Stored> converted(w);
    for (std::int64_t k = 0; k < count; ++k) {
        TIFF* tp = t.get();
        TIFFSetField(tp, TIFFTAG_IMAGEWIDTH, w);
        TIFFSetField(tp, TIFFTAG_IMAGELENGTH, h);
        TIFFSetField(tp, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(8 * sizeof(Stored)));
        TIFFSetField(tp, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t{1});
        TIFFSetField(tp, TIFFTAG_SAMPLEFORMAT, std::uint16_t{SAMPLEFORMAT_UINT});
        TIFFSetField(tp, TIFFTAG_PHOTOMETRIC, std::uint16_t{PHOTOMETRIC_MINISBLACK});
        TIFFSetField(tp, TIFFTAG_PLANARCONFIG, std::uint16_t{PLANARCONFIG_CONTIG});
        // Deflate keeps noisy 16-bit slices about a third smaller, losslessly.
        TIFFSetField(tp, TIFFTAG_COMPRESSION, std::uint16_t{COMPRESSION_ADOBE_DEFLATE});
        TIFFSetField(tp, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(tp, 0));
        TIFFSetField(tp, TIFFTAG_RESOLUTIONUNIT, std::uint16_t{RESUNIT_CENTIMETER});
        TIFFSetField(tp, TIFFTAG_XRESOLUTION, 1e-2 / v.voxel_size_m[0]);
        TIFFSetField(tp, TIFFTAG_YRESOLUTION, 1e-2 / v.voxel_size_m[1]);
        if (count > 1) {
            TIFFSetField(tp, TIFFTAG_SUBFILETYPE, std::uint32_t{FILETYPE_PAGE});
            TIFFSetField(tp, TIFFTAG_PAGENUMBER, static_cast<std::uint16_t>(k),
                         static_cast<std::uint16_t>(count));
        }
        if (k == 0)
            TIFFSetField(tp, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
        const T* src = v.values.data() + (z0 + k) * v.slice_size();
        for (std::uint32_t y = 0; y < h; ++y) {
            const T* row = src + std::size_t{y} * w;
            void* data = const_cast<T*>(row);
            if constexpr (!std::is_same_v<Stored, T>) {
                std::transform(row, row + w, converted.begin(),
                               [](T x) { return static_cast<Stored>(x); });
                data = converted.data();
            }
            if (TIFFWriteScanline(tp, data, y, 0) < 0)
                fail();
        }
        if (!TIFFWriteDirectory(tp))
            fail();
    }
    TIFF* raw = t.release();
    const bool flushed = TIFFFlush(raw) == 1;
    TIFFClose(raw);
    if (!flushed)
        fail();
}

/// `gray` as 8- or 16-bit pages.
void write_gray_pages(const fs::path& file, const Volume<std::uint16_t>& gray, int bit_depth,
                      std::int64_t z0, std::int64_t count, const std::string& description) {
    if (bit_depth == 8)
        write_tiff_pages<std::uint8_t>(file, gray, z0, count, description);
    else
        write_tiff_pages<std::uint16_t>(file, gray, z0, count, description);
}

/// Writes `v`'s values as unsigned `Stored` to `raw_file`.
template <class Stored, class T> void write_raw(const fs::path& raw_file, const Volume<T>& v) {
    std::ofstream raw(raw_file, std::ios::binary);
    write_values_as<Stored>(raw, v);
    finish_output(raw, raw_file);
}

void write_mhd_header(const fs::path& header, const std::string& element_data_file,
                      const Dims& dims, const std::array<double, 3>& voxel_size_m,
                      const char* element_type) {
    std::ofstream h(header);
    h << "ObjectType = Image\nNDims = 3\n"
      << fmt::format("DimSize = {} {} {}\n", dims.nx, dims.ny, dims.nz)
      << fmt::format("ElementSpacing = {} {} {}\n", voxel_size_m[0] * 1e3, voxel_size_m[1] * 1e3,
                     voxel_size_m[2] * 1e3)
      // MetaImage's Offset is the first voxel's centre; tomodem's frame has its corner at 0.
      << fmt::format("Offset = {} {} {}\n", voxel_size_m[0] * 0.5e3, voxel_size_m[1] * 0.5e3,
                     voxel_size_m[2] * 0.5e3)
      << "ElementType = " << element_type << '\n'
      << "BinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = False\n"
      << "ElementDataFile = " << element_data_file << '\n';
    finish_output(h, header);
}

} // namespace

bool is_written_slice_name(const std::string& file_name) {
    constexpr std::string_view prefix = "slice_", suffix = ".tif";
    if (file_name.size() < prefix.size() + 4 + suffix.size() || file_name.rfind(prefix, 0) != 0 ||
        file_name.compare(file_name.size() - suffix.size(), suffix.size(), suffix) != 0)
        return false;
    const auto digits = std::string_view(file_name).substr(
        prefix.size(), file_name.size() - prefix.size() - suffix.size());
    return std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

void write_tiff_slices(const fs::path& dir, const Volume<std::uint16_t>& gray, int bit_depth,
                       const std::string& provenance_json) {
    check_bit_depth(gray, bit_depth);
    const int digits = std::max<int>(4, static_cast<int>(std::to_string(gray.dims.nz - 1).size()));
    const std::string description = tiff_description(gray.voxel_size_m, 1, "");
    for (std::int64_t z = 0; z < gray.dims.nz; ++z)
        write_gray_pages(dir / fmt::format("slice_{:0{}}.tif", z, digits), gray, bit_depth, z, 1,
                         description);
    nlohmann::json sidecar = {{"voxel_size_m", gray.voxel_size_m},
                              {"dims", {gray.dims.nx, gray.dims.ny, gray.dims.nz}},
                              {"bit_depth", bit_depth}};
    if (!provenance_json.empty())
        sidecar["provenance"] = nlohmann::json::parse(provenance_json);
    std::ofstream out(dir / slice_sidecar_name);
    out << sidecar.dump(2) << '\n';
    finish_output(out, dir / slice_sidecar_name);
}

void write_multipage_tiff(const fs::path& file, const Volume<std::uint16_t>& gray, int bit_depth,
                          const std::string& provenance_json) {
    check_bit_depth(gray, bit_depth);
    write_gray_pages(file, gray, bit_depth, 0, gray.dims.nz,
                     tiff_description(gray.voxel_size_m, gray.dims.nz, provenance_json));
}

void write_multipage_tiff(const fs::path& file, const Volume<std::uint8_t>& labels,
                          const std::string& provenance_json) {
    write_tiff_pages<std::uint8_t>(
        file, labels, 0, labels.dims.nz,
        tiff_description(labels.voxel_size_m, labels.dims.nz, provenance_json));
}

void write_multipage_tiff(const fs::path& file, const Volume<std::int32_t>& ids,
                          const std::string& provenance_json) {
    const std::string description =
        tiff_description(ids.voxel_size_m, ids.dims.nz, provenance_json);
    if (id_bits(ids) == 16)
        write_tiff_pages<std::uint16_t>(file, ids, 0, ids.dims.nz, description);
    else
        write_tiff_pages<std::uint32_t>(file, ids, 0, ids.dims.nz, description);
}

void write_mhd(const fs::path& header, const fs::path& raw_file,
               const std::string& element_data_file, const Volume<std::uint16_t>& gray,
               int bit_depth) {
    check_bit_depth(gray, bit_depth);
    if (bit_depth == 16)
        write_raw<std::uint16_t>(raw_file, gray);
    else
        write_raw<std::uint8_t>(raw_file, gray);
    write_mhd_header(header, element_data_file, gray.dims, gray.voxel_size_m,
                     bit_depth == 16 ? "MET_USHORT" : "MET_UCHAR");
}

void write_mhd(const fs::path& header, const fs::path& raw_file,
               const std::string& element_data_file, const Volume<std::uint8_t>& labels) {
    write_raw<std::uint8_t>(raw_file, labels);
    write_mhd_header(header, element_data_file, labels.dims, labels.voxel_size_m, "MET_UCHAR");
}

void write_mhd(const fs::path& header, const fs::path& raw_file,
               const std::string& element_data_file, const Volume<std::int32_t>& ids) {
    const bool narrow = id_bits(ids) == 16;
    if (narrow)
        write_raw<std::uint16_t>(raw_file, ids);
    else
        write_raw<std::uint32_t>(raw_file, ids);
    write_mhd_header(header, element_data_file, ids.dims, ids.voxel_size_m,
                     narrow ? "MET_USHORT" : "MET_UINT");
}

} // namespace tomodem::volume
