// SPDX-License-Identifier: GPL-3.0-or-later
#include "packing/packing.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace tomodem;
namespace fs = std::filesystem;

TEST(ToolRoundTrips, PhantomThroughEveryScanFormatKeepsValuesAndVoxelSize) {
    const auto dir = test::scratch_dir();
    auto r = test::run_tool("make-phantom",
                            {"--size", "40", "--slices", "24", "--seed", "3", "-o",
                             (dir / "slices").string(), "-t", (dir / "truth.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto original = volume::read_scan(dir / "slices");
    EXPECT_EQ(original.gray.dims, (volume::Dims{40, 40, 24}));
    EXPECT_DOUBLE_EQ(original.gray.voxel_size_m[0], 0.25e-3);

    // slices -> mhd -> nrrd -> vdb -> slices, each step through the tool.
    ASSERT_EQ(
        test::run_tool("convert-scan", {(dir / "slices").string(), (dir / "a.mhd").string(), "-q"})
            .exit_code,
        0);
    ASSERT_EQ(
        test::run_tool("convert-scan", {(dir / "a.mhd").string(), (dir / "a.nrrd").string(), "-q"})
            .exit_code,
        0);
    ASSERT_EQ(
        test::run_tool("convert-scan", {(dir / "a.nrrd").string(), (dir / "b.vdb").string(), "-q"})
            .exit_code,
        0);
    ASSERT_EQ(test::run_tool("convert-scan", {(dir / "b.vdb").string(), (dir / "c").string(), "-q"})
                  .exit_code,
              0);
    const auto back = volume::read_scan(dir / "c");
    EXPECT_EQ(back.gray.values, original.gray.values);
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(back.gray.voxel_size_m[a], original.gray.voxel_size_m[a], 1e-12);
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());

    const auto truth = volume::read_vdb_labels(dir / "truth.vdb", "phases");
    EXPECT_EQ(truth.dims, original.gray.dims);
}

TEST(ToolRoundTrips, EightBitPhantomAndMultipageTiff) {
    const auto dir = test::scratch_dir();
    ASSERT_EQ(
        test::run_tool("make-phantom", {"--size", "32", "--bit-depth", "8", "-o",
                                        (dir / "s").string(), "-t", (dir / "t.vdb").string(), "-q"})
            .exit_code,
        0);
    const auto scan = volume::read_scan(dir / "s");
    EXPECT_EQ(scan.bit_depth, 8);
    const auto r = test::run_tool("convert-scan", {(dir / "s").string(), (dir / "m.tif").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto tiff = volume::read_scan(dir / "m.tif");
    EXPECT_EQ(tiff.gray.values, scan.gray.values);
    EXPECT_EQ(tiff.gray.voxel_size_m, scan.gray.voxel_size_m);
}

TEST(ToolRoundTrips, TextPackingToHdf5AndBack) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "p.txt") << "#format x_y_z_r\n1 2 3 0.5\n4 5 6 0.25\n";
    auto r = test::run_tool("import-packing",
                            {(dir / "p.txt").string(), (dir / "p.h5").string(), "--unit", "mm",
                             "--box", "0", "0", "0", "10", "10", "10", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto p = packing::read_packing(dir / "p.h5");
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p.position[1][2], 6e-3);
    EXPECT_DOUBLE_EQ(p.box.max[0], 10e-3);
    r = test::run_tool("import-packing",
                       {(dir / "p.h5").string(), (dir / "back.csv").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("import-packing",
                       {(dir / "back.csv").string(), (dir / "again.h5").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto q = packing::read_packing(dir / "again.h5");
    EXPECT_EQ(q.position, p.position);
    EXPECT_EQ(q.radius, p.radius);
    EXPECT_EQ(q.box.max, p.box.max);
    r = test::run_tool("tomodem-info", {(dir / "again.h5").string()});
    EXPECT_NE(r.out.find("tomodem packing, 2 spheres"), std::string::npos) << r.out;
}

TEST(ToolRoundTrips, PhantomTruthAsTiffMetaImageAndNrrd) {
    const auto dir = test::scratch_dir();
    for (const char* truth : {"t.vdb", "t.tif", "t.mhd", "t.nrrd"}) {
        const auto r =
            test::run_tool("make-phantom", {"--size", "24", "--seed", "5", "-o",
                                            (dir / (std::string(truth) + ".scan")).string(), "-t",
                                            (dir / truth).string(), "-q"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const auto labels = volume::read_vdb_labels(dir / "t.vdb", "phases");
    for (const char* truth : {"t.tif", "t.mhd", "t.nrrd"}) {
        SCOPED_TRACE(truth);
        const auto back = volume::read_scan(dir / truth);
        ASSERT_EQ(back.gray.dims, labels.dims);
        EXPECT_TRUE(
            std::equal(labels.values.begin(), labels.values.end(), back.gray.values.begin()));
        EXPECT_NEAR(back.gray.voxel_size_m[0], labels.voxel_size_m[0], 1e-15);
    }
}
