// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <tiffio.h>

using namespace tomodem;
using namespace tomodem::volume;
namespace fs = std::filesystem;

namespace {

Volume<std::uint16_t> random_volume(Dims d, int bits, unsigned seed = 7) {
    Volume<std::uint16_t> v(d, {2e-4, 3e-4, 5e-4});
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(0, bits == 8 ? 255 : 65535);
    for (auto& x : v.values)
        x = static_cast<std::uint16_t>(u(rng));
    return v;
}

void expect_same(const Volume<std::uint16_t>& a, const Volume<std::uint16_t>& b) {
    ASSERT_EQ(a.dims, b.dims);
    EXPECT_EQ(a.values, b.values);
}

void expect_input_error(const fs::path& p, const std::string& fragment) {
    try {
        read_scan(p);
        ADD_FAILURE() << "no error for " << p;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
    }
}

} // namespace

TEST(ScanIo, SlicesRoundTrip16Bit) {
    const auto dir = test::scratch_dir() / "scan";
    fs::create_directory(dir);
    const auto v = random_volume({17, 9, 12}, 16);
    write_tiff_slices(dir, v, 16, R"({"tool":"test"})");
    const auto scan = read_scan(dir);
    expect_same(scan.gray, v);
    EXPECT_EQ(scan.bit_depth, 16);
    EXPECT_TRUE(scan.voxel_size_known);
    for (int a = 0; a < 3; ++a)
        EXPECT_DOUBLE_EQ(scan.gray.voxel_size_m[a], v.voxel_size_m[a]);
}

TEST(ScanIo, SlicesRoundTrip8Bit) {
    const auto dir = test::scratch_dir() / "scan";
    fs::create_directory(dir);
    const auto v = random_volume({8, 8, 5}, 8);
    write_tiff_slices(dir, v, 8, "");
    const auto scan = read_scan(dir);
    expect_same(scan.gray, v);
    EXPECT_EQ(scan.bit_depth, 8);
}

TEST(ScanIo, SlicesAreSortedNaturallyAndPngIsAccepted) {
    const auto dir = test::scratch_dir();
    // Slice z holds the constant value z; names would sort 0, 1, 10, 11, 2, ... as strings.
    for (int z = 0; z < 12; ++z)
        cv::imwrite((dir / ("img" + std::to_string(z) + ".png")).string(),
                    cv::Mat(4, 5, CV_16UC1, cv::Scalar(z * 1000)));
    const auto scan = read_scan(dir, {std::nullopt, "gray", false});
    ASSERT_EQ(scan.gray.dims.nz, 12);
    for (int z = 0; z < 12; ++z)
        EXPECT_EQ(scan.gray(2, 1, z), z * 1000);
    EXPECT_FALSE(scan.voxel_size_known);
}

TEST(ScanIo, MultipageTiffRoundTrip) {
    const auto file = test::scratch_dir() / "stack.tif";
    const auto v = random_volume({11, 6, 7}, 16);
    write_multipage_tiff(file, v, 16, "");
    const auto scan = read_scan(file);
    expect_same(scan.gray, v);
    EXPECT_EQ(scan.format, "multipage-tiff");
    const auto with_size = read_scan(file, {std::array<double, 3>{1e-3, 1e-3, 2e-3}, "gray"});
    EXPECT_DOUBLE_EQ(with_size.gray.voxel_size_m[2], 2e-3);
}

TEST(ScanIo, MhdRoundTripBothDepths) {
    const auto dir = test::scratch_dir();
    for (int bits : {8, 16}) {
        const auto v = random_volume({9, 4, 6}, bits);
        const auto header = dir / ("v" + std::to_string(bits) + ".mhd");
        const std::string raw = "v" + std::to_string(bits) + ".raw";
        write_mhd(header, dir / raw, raw, v, bits);
        const auto scan = read_scan(header);
        expect_same(scan.gray, v);
        EXPECT_EQ(scan.bit_depth, bits);
        EXPECT_NEAR(scan.gray.voxel_size_m[1], 3e-4, 1e-15);
    }
}

TEST(ScanIo, MhdBigEndianAndLocalData) {
    const auto dir = test::scratch_dir();
    {
        std::ofstream h(dir / "be.mhd");
        h << "NDims = 3\nDimSize = 2 1 1\nElementType = MET_USHORT\n"
             "BinaryDataByteOrderMSB = True\nElementDataFile = LOCAL\n";
        const unsigned char bytes[4] = {0x01, 0x02, 0x00, 0xFF};
        h.write(reinterpret_cast<const char*>(bytes), 4);
    }
    const auto scan = read_scan(dir / "be.mhd", {std::array<double, 3>{1, 1, 1}});
    EXPECT_EQ(scan.gray.values[0], 0x0102);
    EXPECT_EQ(scan.gray.values[1], 0x00FF);
}

TEST(ScanIoErrors, MissingPath) {
    expect_input_error("/nonexistent/scan", "does not exist");
}

TEST(ScanIoErrors, EmptyDirectory) {
    expect_input_error(test::scratch_dir(), "holds no .tif");
}

TEST(ScanIoErrors, SlicesOfDifferentSizes) {
    const auto dir = test::scratch_dir();
    cv::imwrite((dir / "a0.tif").string(), cv::Mat(4, 5, CV_16UC1, cv::Scalar(1)));
    cv::imwrite((dir / "a1.tif").string(), cv::Mat(4, 6, CV_16UC1, cv::Scalar(1)));
    expect_input_error(dir, "6x4 pixels but the first slice is 5x4");
}

TEST(ScanIoErrors, MixedBitDepths) {
    const auto dir = test::scratch_dir();
    cv::imwrite((dir / "a0.tif").string(), cv::Mat(4, 5, CV_16UC1, cv::Scalar(1)));
    cv::imwrite((dir / "a1.tif").string(), cv::Mat(4, 5, CV_8UC1, cv::Scalar(1)));
    expect_input_error(dir, "is uint8 but the first slice is uint16");
}

TEST(ScanIoErrors, ColourSlice) {
    const auto dir = test::scratch_dir();
    cv::imwrite((dir / "a0.png").string(), cv::Mat(4, 5, CV_8UC3, cv::Scalar(1, 2, 3)));
    expect_input_error(dir, "3 channels");
}

TEST(ScanIoErrors, UndecodableSlice) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "a0.tif") << "not a tiff";
    expect_input_error(dir, "cannot decode");
}

TEST(ScanIoErrors, TruncatedRaw) {
    const auto dir = test::scratch_dir();
    const auto v = random_volume({9, 4, 6}, 16);
    write_mhd(dir / "v.mhd", dir / "v.raw", "v.raw", v, 16);
    fs::resize_file(dir / "v.raw", 100);
    expect_input_error(dir / "v.mhd", "truncated");
}

TEST(ScanIoErrors, RawLargerThanHeaderSays) {
    const auto dir = test::scratch_dir();
    const auto v = random_volume({9, 4, 6}, 16);
    write_mhd(dir / "v.mhd", dir / "v.raw", "v.raw", v, 16);
    fs::resize_file(dir / "v.raw", 9 * 4 * 6 * 2 + 10);
    expect_input_error(dir / "v.mhd", "larger than");
}

TEST(ScanIoErrors, WrongMhdKeys) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "typo.mhd") << "NDims = 3\nDimSizes = 2 2 2\nElementType = MET_UCHAR\n"
                                       "ElementDataFile = x.raw\n";
    expect_input_error(dir / "typo.mhd", "unknown MetaImage key 'DimSizes'");
    std::ofstream(dir / "missing.mhd") << "NDims = 3\nElementType = MET_UCHAR\n"
                                          "ElementDataFile = x.raw\n";
    expect_input_error(dir / "missing.mhd", "missing key DimSize");
    std::ofstream(dir / "double.mhd") << "NDims = 3\nDimSize = 2 2 2\nElementType = MET_DOUBLE\n"
                                         "ElementDataFile = x.raw\n";
    expect_input_error(dir / "double.mhd", "MET_DOUBLE is not supported");
    std::ofstream(dir / "dims.mhd") << "NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\n"
                                       "ElementDataFile = x.raw\n";
    expect_input_error(dir / "dims.mhd", "NDims must be 3");
    // Beyond the file, and beyond any integer type (found by tests/fuzz/fuzz_mhd.cpp).
    for (const char* size : {"9", "1e30"}) {
        std::ofstream(dir / "skip.mhd") << "NDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\n"
                                        << "HeaderSize = " << size << "\nElementDataFile = x.raw\n";
        std::ofstream(dir / "x.raw") << 'x';
        expect_input_error(dir / "skip.mhd", "is beyond the end of");
    }
}

TEST(ScanIoErrors, UnknownExtension) {
    const auto file = test::scratch_dir() / "scan.jpg";
    std::ofstream(file) << "x";
    expect_input_error(file, "is not a scan");
}

// --- every stored type, voxel sizes from each source --------------------------------------

namespace {

template <class T> struct Sample;
template <> struct Sample<std::uint8_t> {
    static constexpr const char* met = "MET_UCHAR";
    static constexpr int bits = 8, format = SAMPLEFORMAT_UINT;
};
template <> struct Sample<std::int8_t> {
    static constexpr const char* met = "MET_CHAR";
    static constexpr int bits = 8, format = SAMPLEFORMAT_INT;
};
template <> struct Sample<std::uint16_t> {
    static constexpr const char* met = "MET_USHORT";
    static constexpr int bits = 16, format = SAMPLEFORMAT_UINT;
};
template <> struct Sample<std::int16_t> {
    static constexpr const char* met = "MET_SHORT";
    static constexpr int bits = 16, format = SAMPLEFORMAT_INT;
};
template <> struct Sample<std::uint32_t> {
    static constexpr const char* met = "MET_UINT";
    static constexpr int bits = 32, format = SAMPLEFORMAT_UINT;
};
template <> struct Sample<std::int32_t> {
    static constexpr const char* met = "MET_INT";
    static constexpr int bits = 32, format = SAMPLEFORMAT_INT;
};
template <> struct Sample<float> {
    static constexpr const char* met = "MET_FLOAT";
    static constexpr int bits = 32, format = SAMPLEFORMAT_IEEEFP;
};

constexpr Dims typed_dims{5, 4, 3};

template <class T> void write_typed_mhd(const fs::path& header, const std::vector<T>& v) {
    std::ofstream(header) << "NDims = 3\nDimSize = 5 4 3\nElementSpacing = 0.01 0.01 0.02\n"
                          << "ElementType = " << Sample<T>::met
                          << "\nElementDataFile = " << header.stem().string() << ".raw\n";
    std::ofstream raw(header.parent_path() / (header.stem().string() + ".raw"), std::ios::binary);
    raw.write(reinterpret_cast<const char*>(v.data()),
              static_cast<std::streamsize>(v.size() * sizeof(T)));
}

struct TiffTags {
    std::optional<float> resolution; // pixels per unit, both axes
    std::uint16_t unit = RESUNIT_CENTIMETER;
    std::string description;
};

/// One page per z of `typed_dims`, starting at slice z0 (all slices when count = nz).
template <class T>
void write_typed_tiff(const fs::path& file, const std::vector<T>& v, std::int64_t z0,
                      std::int64_t count, const TiffTags& tags = {}) {
    TIFF* t = TIFFOpen(file.string().c_str(), "w");
    ASSERT_NE(t, nullptr);
    const auto w = static_cast<std::uint32_t>(typed_dims.nx);
    const auto h = static_cast<std::uint32_t>(typed_dims.ny);
    for (std::int64_t z = z0; z < z0 + count; ++z) {
        TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
        TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
        TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, std::uint16_t{Sample<T>::bits});
        TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, std::uint16_t{Sample<T>::format});
        TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t{1});
        TIFFSetField(t, TIFFTAG_PHOTOMETRIC, std::uint16_t{PHOTOMETRIC_MINISBLACK});
        TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, std::uint32_t{2});
        if (tags.resolution) {
            TIFFSetField(t, TIFFTAG_XRESOLUTION, *tags.resolution);
            TIFFSetField(t, TIFFTAG_YRESOLUTION, *tags.resolution);
            TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, tags.unit);
        }
        if (!tags.description.empty() && z == z0)
            TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, tags.description.c_str());
        for (std::uint32_t y = 0; y < h; ++y)
            ASSERT_GE(
                TIFFWriteScanline(
                    t, const_cast<T*>(v.data() + (z * typed_dims.ny + y) * typed_dims.nx), y, 0),
                0);
        ASSERT_TRUE(TIFFWriteDirectory(t));
    }
    TIFFClose(t);
}

template <class T> std::vector<T> ramp(double first, double step) {
    std::vector<T> v(typed_dims.count());
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = static_cast<T>(first + step * static_cast<double>(i));
    return v;
}

/// The gray levels a reader made of `stored`: kept as they are when every value is an integer
/// in 0..65535, otherwise an order-keeping linear map whose inverse gives the values back.
template <class T> void expect_mapped(const Scan& scan, const std::vector<T>& stored) {
    ASSERT_EQ(scan.gray.dims, typed_dims);
    const auto [lo, hi] = std::minmax_element(stored.begin(), stored.end());
    const bool fits = std::all_of(stored.begin(), stored.end(), [](T x) {
        const auto d = static_cast<double>(x);
        return d >= 0 && d <= 65535 && d == std::floor(d);
    });
    EXPECT_EQ(scan.rescaled(), !fits);
    for (std::size_t i = 0; i < stored.size(); ++i) {
        const double back = scan.intensity_offset + scan.intensity_scale * scan.gray.values[i];
        if (fits)
            EXPECT_EQ(scan.gray.values[i], static_cast<double>(stored[i]));
        else
            EXPECT_NEAR(back, static_cast<double>(stored[i]), scan.intensity_scale / 2 + 1e-9);
    }
    if (!fits) {
        EXPECT_EQ(scan.gray.values[static_cast<std::size_t>(lo - stored.begin())], 0);
        EXPECT_EQ(scan.gray.values[static_cast<std::size_t>(hi - stored.begin())], 65535);
        EXPECT_FALSE(scan.notes.empty());
    }
}

template <class T> void round_trip_every_form(const std::vector<T>& v, const std::string& tag) {
    const auto dir = test::scratch_dir() / tag;
    fs::create_directories(dir / "slices");
    write_typed_mhd(dir / "v.mhd", v);
    const TiffTags cm{1000.0f, RESUNIT_CENTIMETER, ""}; // 10 um pixels
    write_typed_tiff(dir / "v.tif", v, 0, typed_dims.nz, cm);
    for (std::int64_t z = 0; z < typed_dims.nz; ++z)
        write_typed_tiff(dir / "slices" / ("s" + std::to_string(z) + ".tif"), v, z, 1, cm);
    for (const auto& path : {dir / "v.mhd", dir / "v.tif", dir / "slices"}) {
        SCOPED_TRACE(path.string());
        const auto scan = read_scan(path);
        expect_mapped(scan, v);
        EXPECT_EQ(scan.element_type, tag.substr(0, tag.find('_')));
    }
}

} // namespace

TEST(ScanIoTypes, EveryStoredTypeInEveryForm) {
    round_trip_every_form(ramp<std::uint8_t>(0, 4), "uint8");
    round_trip_every_form(ramp<std::int8_t>(-60, 2), "int8_negative");
    round_trip_every_form(ramp<std::int8_t>(0, 2), "int8_positive");
    round_trip_every_form(ramp<std::uint16_t>(3, 1000), "uint16");
    round_trip_every_form(ramp<std::int16_t>(-1000, 37), "int16_negative");
    round_trip_every_form(ramp<std::int16_t>(0, 300), "int16_positive");
    round_trip_every_form(ramp<std::uint32_t>(70000, 123457), "uint32_large");
    round_trip_every_form(ramp<std::uint32_t>(0, 1000), "uint32_small");
    round_trip_every_form(ramp<std::int32_t>(-5000000, 99991), "int32_negative");
    round_trip_every_form(ramp<float>(-0.25, 0.0137), "float32_fraction");
    round_trip_every_form(ramp<float>(0, 1000), "float32_integral");
}

TEST(ScanIoTypes, ANanIsRefused) {
    const auto dir = test::scratch_dir();
    auto v = ramp<float>(0, 1);
    v[7] = std::numeric_limits<float>::quiet_NaN();
    write_typed_mhd(dir / "nan.mhd", v);
    expect_input_error(dir / "nan.mhd", "NaN");
}

TEST(ScanIoVoxelSize, FromTiffResolutionTags) {
    const auto dir = test::scratch_dir();
    const auto v = ramp<std::uint16_t>(0, 1);
    write_typed_tiff(dir / "cm.tif", v, 0, 3, {2000.0f, RESUNIT_CENTIMETER, ""});
    write_typed_tiff(dir / "inch.tif", v, 0, 3, {5080.0f, RESUNIT_INCH, ""});
    // ImageJ: resolution in pixels per `unit`, ResolutionUnit none, z spacing in the description.
    write_typed_tiff(dir / "imagej.tif", v, 0, 3,
                     {0.5f, RESUNIT_NONE, "ImageJ=1.54f\nimages=3\nunit=micron\nspacing=3.5\n"});
    const auto cm = read_scan(dir / "cm.tif").gray.voxel_size_m;
    EXPECT_NEAR(cm[0], 5e-6, 1e-15);
    EXPECT_NEAR(cm[2], 5e-6, 1e-15); // no z spacing: cubic
    EXPECT_FALSE(read_scan(dir / "cm.tif").notes.empty());
    const auto inch = read_scan(dir / "inch.tif").gray.voxel_size_m;
    EXPECT_NEAR(inch[1], 5e-6, 1e-15);
    const auto ij = read_scan(dir / "imagej.tif").gray.voxel_size_m;
    EXPECT_NEAR(ij[0], 2e-6, 1e-15);
    EXPECT_NEAR(ij[1], 2e-6, 1e-15);
    EXPECT_NEAR(ij[2], 3.5e-6, 1e-15);
}

TEST(ScanIoVoxelSize, FromMetaImageSpacing) {
    const auto dir = test::scratch_dir();
    write_typed_mhd(dir / "v.mhd", ramp<std::uint8_t>(0, 1));
    const auto vs = read_scan(dir / "v.mhd").gray.voxel_size_m;
    EXPECT_NEAR(vs[0], 1e-5, 1e-18);
    EXPECT_NEAR(vs[2], 2e-5, 1e-18);
}

TEST(ScanIoVoxelSize, MissingIsAnErrorUnlessGiven) {
    const auto dir = test::scratch_dir();
    const auto v = ramp<std::uint16_t>(0, 1);
    write_typed_tiff(dir / "plain.tif", v, 0, 3);
    write_typed_tiff(dir / "none.tif", v, 0, 3, {100.0f, RESUNIT_NONE, ""});
    std::ofstream(dir / "plain.mhd") << "NDims = 3\nDimSize = 5 4 3\nElementType = MET_USHORT\n"
                                        "ElementDataFile = plain.raw\n";
    std::ofstream(dir / "plain.raw", std::ios::binary)
        .write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(2 * v.size()));
    for (const char* name : {"plain.tif", "none.tif", "plain.mhd"}) {
        expect_input_error(dir / name, "does not state its voxel size");
        const auto given = read_scan(dir / name, {std::array<double, 3>{1e-6, 1e-6, 2e-6}});
        EXPECT_EQ(given.gray.voxel_size_m, (std::array<double, 3>{1e-6, 1e-6, 2e-6}));
    }
}

TEST(ScanIo, MaskWrittenAsTiffAndMetaImageReadsBackEqual) {
    const auto dir = test::scratch_dir();
    Volume<std::uint8_t> labels({7, 5, 4}, {1e-6, 1.5e-6, 3.7e-6});
    for (std::size_t i = 0; i < labels.size(); ++i)
        labels.values[i] = static_cast<std::uint8_t>((i * 7919) % 4);
    write_multipage_tiff(dir / "labels.tif", labels, R"({"tool":"test"})");
    write_mhd(dir / "labels.mhd", dir / "labels.raw", "labels.raw", labels);
    for (const auto& path : {dir / "labels.tif", dir / "labels.mhd"}) {
        SCOPED_TRACE(path.string());
        const auto scan = read_scan(path);
        EXPECT_EQ(scan.bit_depth, 8);
        EXPECT_EQ(scan.element_type, "uint8");
        ASSERT_EQ(scan.gray.dims, labels.dims);
        EXPECT_TRUE(
            std::equal(labels.values.begin(), labels.values.end(), scan.gray.values.begin()));
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(scan.gray.voxel_size_m[a], labels.voxel_size_m[a],
                        1e-12 * labels.voxel_size_m[a]);
    }
    // The TIFF keeps the exact voxel size for us and the provenance in its description.
    EXPECT_EQ(read_scan(dir / "labels.tif").gray.voxel_size_m, labels.voxel_size_m);
    TIFF* t = TIFFOpen((dir / "labels.tif").string().c_str(), "r");
    ASSERT_NE(t, nullptr);
    char* description = nullptr;
    ASSERT_TRUE(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &description));
    EXPECT_NE(std::string(description).find(R"(provenance={"tool":"test"})"), std::string::npos);
    EXPECT_NE(std::string(description).find("unit=cm"), std::string::npos);
    float xres = 0;
    ASSERT_TRUE(TIFFGetField(t, TIFFTAG_XRESOLUTION, &xres));
    EXPECT_NEAR(xres, 1e4, 1e-2); // pixels per cm
    TIFFClose(t);
}

// Ids are written as 16-bit integers while they fit and 32-bit beyond, and read back as stored,
// never mapped onto gray levels; every integer type a watershed writes reads as ids.
TEST(ScanIo, IdVolumesRoundTripAsStoredAt16And32Bits) {
    const auto dir = test::scratch_dir();
    for (const std::int32_t top : {2177, 70000}) {
        SCOPED_TRACE(top);
        Volume<std::int32_t> ids({9, 6, 5}, {2e-5, 2e-5, 3e-5});
        for (std::size_t i = 0; i < ids.size(); ++i)
            ids.values[i] = static_cast<std::int32_t>((i * 7919) % static_cast<std::size_t>(top));
        ids.values[3] = top;
        const std::string tag = std::to_string(top);
        write_multipage_tiff(dir / (tag + ".tif"), ids, "");
        write_mhd(dir / (tag + ".mhd"), dir / (tag + ".raw"), tag + ".raw", ids);
        for (const auto& path : {dir / (tag + ".tif"), dir / (tag + ".mhd")}) {
            SCOPED_TRACE(path.string());
            EXPECT_EQ(read_scan(path).element_type, top > 65535 ? "uint32" : "uint16");
            const auto back = read_id_volume(path);
            ASSERT_EQ(back.dims, ids.dims);
            EXPECT_EQ(back.values, ids.values);
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(back.voxel_size_m[a], ids.voxel_size_m[a], 1e-12);
        }
    }
    Volume<std::int32_t> negative({2, 2, 2}, {1e-3, 1e-3, 1e-3}, -1);
    EXPECT_THROW(write_multipage_tiff(dir / "neg.tif", negative, ""), std::invalid_argument);
    const auto i16 = ramp<std::int16_t>(0, 300), n16 = ramp<std::int16_t>(-30, 1);
    write_typed_mhd(dir / "i16.mhd", i16);
    const auto from_i16 = read_id_volume(dir / "i16.mhd");
    EXPECT_TRUE(std::equal(i16.begin(), i16.end(), from_i16.values.begin()));
    write_typed_mhd(dir / "n16.mhd", n16);
    write_typed_mhd(dir / "f32.mhd", ramp<float>(0, 1));
    for (const auto& [file, message] :
         std::vector<std::pair<std::string, std::string>>{{"n16.mhd", "negative value -30"},
                                                          {"f32.mhd", "32-bit floats"},
                                                          {"none.tif", "does not exist"}}) {
        try {
            read_id_volume(dir / file);
            ADD_FAILURE() << file << " was read";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    }
}

TEST(ScanIoErrors, ATruncatedMultipageTiffIsRefusedWhereverItIsCut) {
    const auto dir = test::scratch_dir();
    const auto v = random_volume({16, 12, 10}, 16);
    write_multipage_tiff(dir / "whole.tif", v, 16, "");
    const auto size = fs::file_size(dir / "whole.tif");
    // Cut in the last page, at 80 % (pages lost) and in the middle.
    for (const double keep : {0.98, 0.8, 0.5, 0.2}) {
        const auto cut = dir / "cut.tif";
        fs::copy_file(dir / "whole.tif", cut, fs::copy_options::overwrite_existing);
        fs::resize_file(cut, static_cast<std::uintmax_t>(keep * static_cast<double>(size)));
        try {
            const auto scan = read_scan(cut);
            ADD_FAILURE() << "a file cut to " << keep << " read as " << scan.gray.dims.nz
                          << " slices";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }
}

TEST(ScanIoErrors, APageCountDisagreeingWithTheDescriptionIsRefused) {
    const auto dir = test::scratch_dir();
    auto v = random_volume({8, 8, 6}, 16);
    write_multipage_tiff(dir / "stack.tif", v, 16, "");
    // The same description over fewer pages: write 6, then rewrite the file with 5 pages but
    // the 6-page description (what a copy that lost its tail looks like).
    TIFF* in = TIFFOpen((dir / "stack.tif").string().c_str(), "r");
    ASSERT_NE(in, nullptr);
    char* text = nullptr;
    ASSERT_TRUE(TIFFGetField(in, TIFFTAG_IMAGEDESCRIPTION, &text));
    const std::string description = text;
    TIFFClose(in);
    v.dims.nz = 5;
    v.values.resize(v.dims.count());
    write_multipage_tiff(dir / "short.tif", v, 16, "");
    TIFF* t = TIFFOpen((dir / "short.tif").string().c_str(), "r+");
    ASSERT_NE(t, nullptr);
    const auto pos = description.find("images=6");
    ASSERT_NE(pos, std::string::npos) << description;
    TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
    TIFFRewriteDirectory(t);
    TIFFClose(t);
    expect_input_error(dir / "short.tif", "holds 5 pages but its description says 6");
}

TEST(ScanIoErrors, ASliceDirectoryDisagreeingWithItsSidecarIsRefused) {
    const auto v = random_volume({9, 7, 6}, 16);
    const auto fresh = [&] {
        const auto dir = test::scratch_dir() / "scan";
        fs::remove_all(dir);
        fs::create_directories(dir);
        write_tiff_slices(dir, v, 16, "");
        return dir;
    };
    auto dir = fresh();
    fs::remove(dir / "slice_0003.tif"); // a slice lost in the middle
    expect_input_error(dir, "holds 5 slices of 9x7 pixels but its scan.json says 9x7x6");
    dir = fresh();
    fs::remove(dir / "slice_0005.tif"); // the last one
    expect_input_error(dir, "holds 5 slices");
    dir = fresh();
    fs::copy_file(dir / "slice_0001.tif", dir / "slice_0006.tif"); // a stale or stray one
    expect_input_error(dir, "holds 7 slices");
    dir = fresh();
    cv::imwrite((dir / "preview.png").string(), cv::Mat(7, 9, CV_16UC1, cv::Scalar(1)));
    expect_input_error(dir, "holds 7 slices");
    dir = fresh();
    std::ofstream(dir / "notes.txt") << "not a slice\n"; // not an image: not read, no error
    EXPECT_EQ(read_scan(dir).gray.dims, v.dims);
}

TEST(ScanIo, OnlyTheNamesWriteTiffSlicesGivesAreItsOwn) {
    for (const char* own : {"slice_0000.tif", "slice_0127.tif", "slice_12345.tif"})
        EXPECT_TRUE(is_written_slice_name(own)) << own;
    for (const char* other : {"slice_000.tif", "slice_0000.png", "slice_0000.tiff", "scan.json",
                              "my_slice_0000.tif", "slice_00a0.tif", "slice_0000.tif.bak", ""})
        EXPECT_FALSE(is_written_slice_name(other)) << other;
}

// MetaImage's Offset is the first voxel's centre. tomodem writes half a voxel (its frame has
// the corner at 0) and reads that back without a word; any other offset is kept and reported
// with the shift back to the file's frame, and a rotation of the axes is said to be ignored.
TEST(ScanIoFrames, TheMetaImageOffsetIsWrittenAsHalfAVoxelAndOthersAreReported) {
    const auto dir = test::scratch_dir();
    Volume<std::uint16_t> v({5, 4, 3}, {2.5e-4, 2.5e-4, 5e-4}, 300);
    write_mhd(dir / "ours.mhd", dir / "ours.raw", "ours.raw", v, 16);
    EXPECT_NE(test::read_file(dir / "ours.mhd").find("Offset = 0.125 0.125 0.25\n"),
              std::string::npos);
    const auto ours = read_scan(dir / "ours.mhd");
    EXPECT_TRUE(ours.notes.empty());
    ASSERT_TRUE(ours.file_first_voxel_centre_m);
    EXPECT_NEAR((*ours.file_first_voxel_centre_m)[2], 2.5e-4, 1e-15);

    auto header = [&](const std::string& extra) {
        std::ofstream(dir / "theirs.mhd")
            << "NDims = 3\nDimSize = 5 4 3\nElementSpacing = 0.25 0.25 0.5\n"
            << extra << "ElementType = MET_USHORT\nElementDataFile = ours.raw\n";
        return read_scan(dir / "theirs.mhd");
    };
    const auto moved = header("Offset = 10 -20 30.25\n");
    ASSERT_EQ(moved.notes.size(), 1u);
    EXPECT_NE(moved.notes[0].find("add (9.875, -20.125, 30) mm"), std::string::npos)
        << moved.notes[0];
    EXPECT_EQ(moved.gray.values, v.values); // the voxels are read as they are
    const auto turned = header("TransformMatrix = 0 1 0 -1 0 0 0 0 1\n");
    ASSERT_EQ(turned.notes.size(), 1u);
    EXPECT_NE(turned.notes[0].find("TransformMatrix"), std::string::npos);
    EXPECT_TRUE(header("TransformMatrix = 1 0 0 0 1 0 0 0 1\n").notes.empty());
    EXPECT_THROW(header("Offset = 1 2\n"), InputError);
    EXPECT_THROW(header("Origin = 1 nan 2\n"), InputError);
}
