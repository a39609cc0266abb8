// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "test_support.hpp"
#include "volume/roi.hpp"
#include "volume/scan_io.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <numeric>

using namespace tomodem;
using namespace tomodem::volume;
namespace fs = std::filesystem;

namespace {

// A linear ramp: the mean of a block is the ramp at the block's centre, exactly.
template <class T> Volume<T> ramp(Dims d, double a, double b, double c) {
    Volume<T> v(d, {1e-4, 2e-4, 3e-4});
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x)
                v(x, y, z) =
                    static_cast<T>(a * static_cast<double>(x) + b * static_cast<double>(y) +
                                   c * static_cast<double>(z));
    return v;
}

// Distinct values everywhere, so a shifted or transposed crop cannot pass.
Volume<std::uint16_t> numbered(Dims d) {
    Volume<std::uint16_t> v(d, {1e-4, 2e-4, 3e-4});
    std::iota(v.values.begin(), v.values.end(), std::uint16_t{0});
    return v;
}

template <class F> std::string input_error(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
        return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return {};
}

} // namespace

TEST(Roi, ParsesBoundsAndEdges) {
    const auto r = parse_roi("1:5,:7, 2:");
    EXPECT_EQ(r.begin, (std::array<std::int64_t, 3>{1, 0, 2}));
    EXPECT_EQ(r.end[0], 5);
    EXPECT_EQ(r.end[1], 7);
    EXPECT_FALSE(r.end[2]);
    const Box box = resolve_roi(r, {10, 10, 10});
    EXPECT_EQ(box.text(), "1:5,0:7,2:10");
    EXPECT_EQ(box.dims(), (Dims{4, 7, 8}));
}

TEST(Roi, BadBoxesAreOneLineErrors) {
    for (const char* text : {"", "1:5,2:3", "1:5,2:3,4:5,6:7", "1-5,2:3,4:5", "a:5,2:3,4:5",
                             "-1:5,2:3,4:5", "1:5:6,2:3,4:5", "1.5:5,2:3,4:5"})
        EXPECT_NE(input_error([&] { parse_roi(text); }).find("expected x0:x1,y0:y1,z0:z1"),
                  std::string::npos)
            << text;
    const Dims d{10, 8, 6};
    EXPECT_NE(input_error([&] { resolve_roi(parse_roi("3:3,:,:"), d); }).find("is empty"),
              std::string::npos);
    EXPECT_NE(input_error([&] { resolve_roi(parse_roi("5:2,:,:"), d); }).find("is empty"),
              std::string::npos);
    EXPECT_NE(input_error([&] { resolve_roi(parse_roi(":,:,2:7"), d); }).find("reaches past"),
              std::string::npos);
    EXPECT_NE(input_error([&] { resolve_roi(parse_roi(":,9:,:"), d); }).find("is empty"),
              std::string::npos);
}

TEST(Roi, CropIsTheSourceSubBoxWithItsOrigin) {
    const auto v = numbered({9, 7, 5});
    const Box box = resolve_roi(parse_roi("2:6,1:4,3:5"), v.dims);
    const auto c = crop(v, box);
    ASSERT_EQ(c.dims, (Dims{4, 3, 2}));
    EXPECT_EQ(c.voxel_size_m, v.voxel_size_m);
    for (std::int64_t z = 0; z < 2; ++z)
        for (std::int64_t y = 0; y < 3; ++y)
            for (std::int64_t x = 0; x < 4; ++x)
                EXPECT_EQ(c(x, y, z), v(x + 2, y + 1, z + 3));
    const auto o = box_origin_m(box, v.voxel_size_m);
    EXPECT_DOUBLE_EQ(o[0], 2 * 1e-4);
    EXPECT_DOUBLE_EQ(o[1], 1 * 2e-4);
    EXPECT_DOUBLE_EQ(o[2], 3 * 3e-4);
}

TEST(Binning, ARampBinsToItsBlockMeansExactly) {
    // Float: b = 2, the block means are the ramp at half-integer centres.
    const auto f = ramp<float>({6, 4, 8}, 1, 10, 100);
    const auto bf = bin(f, 2);
    ASSERT_EQ(bf.dims, (Dims{3, 2, 4}));
    for (std::int64_t z = 0; z < 4; ++z)
        for (std::int64_t y = 0; y < 2; ++y)
            for (std::int64_t x = 0; x < 3; ++x)
                EXPECT_EQ(bf(x, y, z), static_cast<float>((2.0 * x + 0.5) + 10 * (2.0 * y + 0.5) +
                                                          100 * (2.0 * z + 0.5)))
                    << x << " " << y << " " << z;
    EXPECT_DOUBLE_EQ(bf.voxel_size_m[0], 2e-4);
    EXPECT_DOUBLE_EQ(bf.voxel_size_m[2], 6e-4);
    // 16-bit: b = 3, integer centres, so no rounding either.
    const auto g = ramp<std::uint16_t>({9, 6, 3}, 1, 9, 54);
    const auto bg = bin(g, 3);
    ASSERT_EQ(bg.dims, (Dims{3, 2, 1}));
    for (std::int64_t y = 0; y < 2; ++y)
        for (std::int64_t x = 0; x < 3; ++x)
            EXPECT_EQ(bg(x, y, 0), g(3 * x + 1, 3 * y + 1, 1));
    // 16-bit, b = 2: the means 2x + 1/2 round to the nearest level, halves up.
    const auto h = bin(ramp<std::uint16_t>({8, 2, 2}, 1, 0, 0), 2);
    for (std::int64_t x = 0; x < 4; ++x)
        EXPECT_EQ(h(x, 0, 0), 2 * x + 1);
}

TEST(Binning, KeepsTheMeanOfADivisibleVolume) {
    auto v = numbered({12, 8, 4});
    for (std::size_t i = 0; i < v.size(); ++i)
        v.values[i] = static_cast<std::uint16_t>((i * 7919) % 1000); // no block is constant
    Volume<float> f(v.dims, v.voxel_size_m);
    std::copy(v.values.begin(), v.values.end(), f.values.begin());
    const auto b = bin(f, 4);
    const auto mean = [](const auto& x) {
        return std::accumulate(x.values.begin(), x.values.end(), 0.0) /
               static_cast<double>(x.size());
    };
    EXPECT_NEAR(mean(b), mean(f), 1e-9 * mean(f));
    EXPECT_EQ(bin(f, 1).values, f.values);
}

TEST(Binning, BadFactorsAreRefused) {
    const Dims d{8, 6, 4};
    EXPECT_NE(input_error([&] { check_binning(d, 0); }).find(">= 1"), std::string::npos);
    EXPECT_NE(input_error([&] { check_binning(d, -2); }).find(">= 1"), std::string::npos);
    EXPECT_NE(input_error([&] { check_binning(d, 5); }).find("larger than the 4 voxels along z"),
              std::string::npos);
    EXPECT_NE(input_error([&] { check_binning(d, 4); })
                  .find("the 6 voxels along y are not a "
                        "multiple of 4"),
              std::string::npos);
    EXPECT_NO_THROW(check_binning(d, 2));
}

TEST(RoiRead, EveryFormGivesTheSourceSubBox) {
    const auto dir = test::scratch_dir();
    const auto v = numbered({9, 7, 6});
    fs::create_directory(dir / "slices");
    write_tiff_slices(dir / "slices", v, 16, "");
    write_multipage_tiff(dir / "stack.tif", v, 16, "");
    write_mhd(dir / "v.mhd", dir / "v.raw", "v.raw", v, 16);
    ScanReadOptions o;
    o.roi = parse_roi("1:8,2:,3:5");
    for (const auto& p : {dir / "slices", dir / "stack.tif", dir / "v.mhd"}) {
        const auto scan = read_scan(p, o);
        ASSERT_EQ(scan.gray.dims, (Dims{7, 5, 2})) << p;
        for (std::int64_t z = 0; z < 2; ++z)
            for (std::int64_t y = 0; y < 5; ++y)
                for (std::int64_t x = 0; x < 7; ++x)
                    ASSERT_EQ(scan.gray(x, y, z), v(x + 1, y + 2, z + 3)) << p;
        EXPECT_EQ(scan.box.text(), "1:8,2:7,3:5") << p;
        EXPECT_EQ(scan.source_dims, v.dims) << p;
        EXPECT_NE(input_error([&] {
                      ScanReadOptions past;
                      past.roi = parse_roi(":,:,4:7");
                      read_scan(p, past);
                  }).find("reaches past the scan, which has 6 voxels along z"),
                  std::string::npos);
    }
}

TEST(RoiRead, SlicesOutsideTheBoxAreNotRead) {
    const auto dir = test::scratch_dir() / "slices";
    fs::create_directory(dir);
    const auto v = numbered({5, 4, 6});
    write_tiff_slices(dir, v, 16, "");
    // Slices 0 and 5 are damaged: the whole scan is unreadable, slices 1 to 4 are not.
    for (const char* name : {"slice_0000.tif", "slice_0005.tif"})
        std::ofstream(dir / name, std::ios::trunc) << "not a TIFF";
    EXPECT_THROW(read_scan(dir), InputError);
    ScanReadOptions o;
    o.roi = parse_roi(":,:,1:5");
    const auto scan = read_scan(dir, o);
    ASSERT_EQ(scan.gray.dims, (Dims{5, 4, 4}));
    EXPECT_EQ(scan.gray.values,
              std::vector<std::uint16_t>(v.values.begin() + 20, v.values.begin() + 100));
}

TEST(Roi, MillimetresRoundToTheNearestVoxelBoundary) {
    // 0.25 mm voxels along x and y, 0.5 mm along z.
    const std::array<double, 3> voxel{2.5e-4, 2.5e-4, 5e-4};
    const auto r = parse_roi_mm("1:4.1, :2.9,0.74:", voxel);
    EXPECT_EQ(r.begin, (std::array<std::int64_t, 3>{4, 0, 1}));
    EXPECT_EQ(r.end[0], 16);
    EXPECT_EQ(r.end[1], 12);
    EXPECT_FALSE(r.end[2]);
    for (const char* text : {"1:4,2:3", "-1:4,:,:", "a:4,:,:", "1:nan,:,:", "1:inf,:,:"})
        EXPECT_NE(input_error([&] { parse_roi_mm(text, voxel); }).find("--roi-mm"),
                  std::string::npos)
            << text;
}
