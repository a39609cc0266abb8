// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;
using namespace tomodem::volume;
namespace fs = std::filesystem;

namespace {

Volume<std::uint8_t> random_labels(Dims d, int max_label, unsigned seed) {
    Volume<std::uint8_t> v(d, {1e-4, 2e-4, 4e-4});
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(0, max_label);
    for (auto& x : v.values)
        x = static_cast<std::uint8_t>(u(rng));
    return v;
}

} // namespace

TEST(VdbIo, MaskLabelsAndGrayRoundTripWithVoxelSizeAndMetadata) {
    const auto file = test::scratch_dir() / "v.vdb";
    // Non-cubic voxels and an extent that is not a multiple of the 8^3 leaf size.
    const auto mask = random_labels({13, 7, 10}, 1, 1);
    const auto labels = random_labels({13, 7, 10}, 3, 2);
    Volume<float> gray({13, 7, 10}, {1e-4, 2e-4, 4e-4});
    for (std::size_t i = 0; i < gray.size(); ++i)
        gray.values[i] = 0.5f * static_cast<float>(i);
    GridMetadata meta;
    meta.numbers["threshold"] = 1234.5;
    meta.strings["method"] = "test";
    VdbWriter w(R"({"tool":"test"})");
    w.add_mask("pores", mask, meta);
    w.add_labels("phases", labels);
    w.add_gray("gray", gray);
    w.write(file);

    const auto m = read_vdb_mask(file, "pores");
    const auto l = read_vdb_labels(file, "phases");
    const auto g = read_vdb_gray(file, "gray");
    EXPECT_EQ(m.dims, mask.dims);
    EXPECT_EQ(m.values, mask.values);
    EXPECT_EQ(l.values, labels.values);
    EXPECT_EQ(g.values, gray.values);
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(m.voxel_size_m[a], mask.voxel_size_m[a], 1e-15);

    const auto grids = list_vdb_grids(file);
    ASSERT_EQ(grids.size(), 3u);
    const auto& pores = *std::find_if(grids.begin(), grids.end(),
                                      [](const VdbGridInfo& info) { return info.name == "pores"; });
    EXPECT_EQ(pores.name, "pores");
    EXPECT_EQ(pores.type, "bool");
    EXPECT_DOUBLE_EQ(pores.metadata.numbers.at("threshold"), 1234.5);
    EXPECT_EQ(pores.metadata.strings.at("method"), "test");
    EXPECT_EQ(pores.metadata.strings.at("provenance"), R"({"tool":"test"})");
    EXPECT_EQ(pores.metadata.strings.at("voxel_size_unit"), "m");
}

TEST(VdbIo, AnEmptyMaskKeepsItsExtent) {
    const auto file = test::scratch_dir() / "empty.vdb";
    Volume<std::uint8_t> empty({5, 6, 7}, {1e-3, 1e-3, 1e-3}, 0);
    VdbWriter w("");
    w.add_mask("pores", empty);
    w.write(file);
    const auto m = read_vdb_mask(file, "pores");
    EXPECT_EQ(m.dims, empty.dims);
    EXPECT_EQ(m.values, empty.values);
}

TEST(VdbIo, ScanReaderAcceptsAGrayGrid) {
    const auto file = test::scratch_dir() / "gray.vdb";
    Volume<std::uint16_t> gray({4, 4, 4}, {1e-3, 1e-3, 1e-3});
    for (std::size_t i = 0; i < gray.size(); ++i)
        gray.values[i] = static_cast<std::uint16_t>(i * 300);
    VdbWriter w("");
    w.add_gray("gray", gray);
    w.write(file);
    const auto scan = read_scan(file);
    EXPECT_EQ(scan.gray.values, gray.values);
    EXPECT_EQ(scan.bit_depth, 16);
}

TEST(VdbIoErrors, WrongGridTypeNamesIt) {
    const auto file = test::scratch_dir() / "v.vdb";
    VdbWriter w("");
    w.add_labels("phases", random_labels({4, 4, 4}, 3, 3));
    w.write(file);
    try {
        read_vdb_mask(file, "phases");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("int32 grid, expected bool"), std::string::npos)
            << e.what();
    }
}

TEST(VdbIoErrors, MissingGridListsTheOthers) {
    const auto file = test::scratch_dir() / "v.vdb";
    VdbWriter w("");
    w.add_labels("phases", random_labels({4, 4, 4}, 3, 3));
    w.write(file);
    try {
        read_vdb_mask(file, "pores");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no grid named 'pores' (grids: phases)"),
                  std::string::npos)
            << e.what();
    }
}

TEST(VdbIoErrors, CorruptAndTruncatedFiles) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "junk.vdb") << "this is not a vdb file at all";
    EXPECT_THROW(read_vdb_mask(dir / "junk.vdb", "pores"), InputError);
    EXPECT_THROW(list_vdb_grids(dir / "junk.vdb"), InputError);

    VdbWriter w("");
    w.add_labels("phases", random_labels({40, 40, 40}, 3, 4));
    w.write(dir / "ok.vdb");
    fs::copy_file(dir / "ok.vdb", dir / "cut.vdb");
    fs::resize_file(dir / "cut.vdb", fs::file_size(dir / "ok.vdb") / 2);
    EXPECT_THROW(read_vdb_labels(dir / "cut.vdb", "phases"), InputError);
    EXPECT_THROW(read_vdb_labels(dir / "absent.vdb", "phases"), InputError);
}

// OpenVDB refuses transforms whose scale determinant is below 3e-15; voxels of 1..14 um used to
// make every write fail. Each kind of grid keeps such a voxel size exactly.
TEST(VdbIo, MicrometreVoxelsRoundTripExactly) {
    const auto file = test::scratch_dir() / "fine.vdb";
    for (const std::array<double, 3> vs :
         {std::array<double, 3>{1e-6, 1e-6, 1e-6}, std::array<double, 3>{3.7e-6, 1.1e-6, 12e-6},
          std::array<double, 3>{2e-5, 2e-5, 2e-5}}) {
        Volume<std::uint8_t> mask = random_labels({6, 5, 4}, 1, 11);
        mask.voxel_size_m = vs;
        Volume<std::uint16_t> gray({3, 3, 3}, vs, 7);
        VdbWriter w("");
        w.add_mask("pores", mask);
        w.add_labels("phases", mask);
        w.add_gray("gray", gray);
        w.write(file);
        EXPECT_EQ(read_vdb_mask(file, "pores").voxel_size_m, vs);
        EXPECT_EQ(read_vdb_mask(file, "pores").values, mask.values);
        EXPECT_EQ(read_vdb_labels(file, "phases").voxel_size_m, vs);
        EXPECT_EQ(read_vdb_gray(file, "gray").voxel_size_m, vs);
    }
}
