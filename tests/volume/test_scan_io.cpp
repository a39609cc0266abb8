#include "core/error.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <random>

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
    const auto scan = read_scan(dir);
    ASSERT_EQ(scan.gray.dims.nz, 12);
    for (int z = 0; z < 12; ++z)
        EXPECT_EQ(scan.gray(2, 1, z), z * 1000);
    EXPECT_FALSE(scan.voxel_size_known);
}

TEST(ScanIo, MultipageTiffRoundTrip) {
    const auto file = test::scratch_dir() / "stack.tif";
    const auto v = random_volume({11, 6, 7}, 16);
    write_multipage_tiff(file, v, 16);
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
    const auto scan = read_scan(dir / "be.mhd");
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
    expect_input_error(dir, "8-bit but the first slice is 16-bit");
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
    std::ofstream(dir / "float.mhd") << "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\n"
                                        "ElementDataFile = x.raw\n";
    expect_input_error(dir / "float.mhd", "MET_FLOAT is not supported");
    std::ofstream(dir / "dims.mhd") << "NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\n"
                                       "ElementDataFile = x.raw\n";
    expect_input_error(dir / "dims.mhd", "NDims must be 3");
}

TEST(ScanIoErrors, UnknownExtension) {
    const auto file = test::scratch_dir() / "scan.jpg";
    std::ofstream(file) << "x";
    expect_input_error(file, "is not a scan");
}
