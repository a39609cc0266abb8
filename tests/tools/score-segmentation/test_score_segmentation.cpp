// SPDX-License-Identifier: GPL-3.0-or-later
// score-segmentation from the command line.
#include "segment_test_helpers.hpp"

#include <cmath>
#include <map>
#include <set>
#include <tuple>

using namespace tomodem;

TEST(ScoreSegmentationTool, TruthAgainstItselfAndAgainstAnotherPhantom) {
    const auto dir = test::scratch_dir();
    const auto truth = (test::source_dir() / "sample_data" / "truth.vdb").string();
    auto r = test::run_tool("score-segmentation",
                            {truth, "-t", truth, "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("confusion matrix"), std::string::npos);
    auto rep = test::read_json(dir / "r.json");
    for (const char* p : {"background", "mortar", "aggregate", "pore"})
        EXPECT_DOUBLE_EQ(rep.at("phases").at(p).at("dice").get<double>(), 1.0) << p;
    EXPECT_DOUBLE_EQ(rep.at("phases").at("pore").at("fraction_error").get<double>(), 0.0);

    // Two phantoms of other seeds: same fractions by construction, unrelated geometry.
    test::make_phantom(dir, 128, 45);
    r = test::run_tool("score-segmentation", {(dir / "truth.vdb").string(), "-t", truth, "-q",
                                              "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    rep = test::read_json(dir / "r.json");
    EXPECT_LT(rep.at("phases").at("aggregate").at("dice").get<double>(), 0.6);
    EXPECT_LT(std::abs(rep.at("phases").at("aggregate").at("fraction_error").get<double>()), 0.005);
    std::uint64_t total = 0;
    for (const auto& row : rep.at("confusion_matrix"))
        for (const auto& v : row)
            total += v.get<std::uint64_t>();
    EXPECT_EQ(total, 128u * 128u * 128u);
}

TEST(ScoreSegmentationTool, MismatchedOrMissingVolumes) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 32, 46);
    const auto truth = (test::source_dir() / "sample_data" / "truth.vdb").string();
    test::expect_one_line_error(
        test::run_tool("score-segmentation", {(dir / "truth.vdb").string(), "-t", truth}),
        "score-segmentation", "voxels");
    // The same grid of voxels at another voxel size: another specimen.
    std::filesystem::create_directory(dir / "coarse");
    test::make_phantom(dir / "coarse", 128, 46, {"--voxel-size", "5e-4"});
    test::expect_one_line_error(
        test::run_tool("score-segmentation",
                       {(dir / "coarse" / "truth.vdb").string(), "-t", truth}),
        "score-segmentation",
        "the truth's voxels are 0.00025 x 0.00025 x 0.00025 m but the "
        "segmentation's 0.0005 x 0.0005 x 0.0005 m");
    test::expect_one_line_error(
        test::run_tool("score-segmentation", {truth, "-t", truth, "--grid", "nothing"}),
        "score-segmentation", "no grid named 'nothing'");
    test::expect_one_line_error(
        test::run_tool("score-segmentation", {(dir / "none.vdb").string(), "-t", truth}),
        "score-segmentation", "does not exist");
    // A phase truth is no object truth.
    test::expect_one_line_error(
        test::run_tool("score-segmentation", {truth, "-t", truth, "--truth-objects", truth}),
        "score-segmentation", "no grid named 'aggregate_ids'");
}

TEST(MakePhantomTool, ObjectTruthHoldsOneIdPerAggregateAndPore) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 48, 47,
                       {"--truth-objects", (dir / "objects.vdb").string(), "--report",
                        (dir / "phantom.json").string(), "--touching-aggregates"});
    const auto rep = test::read_json(dir / "phantom.json");
    EXPECT_TRUE(rep.at("touching_aggregates").get<bool>());
    const auto phases = volume::read_vdb_labels(dir / "truth.vdb", "phases");
    for (const auto& [grid, phase, count] :
         {std::tuple{"aggregate_ids", volume::Phase::aggregate, "aggregate_count"},
          std::tuple{"pore_ids", volume::Phase::pore, "pore_count"}}) {
        const auto ids = volume::read_vdb_ids(dir / "objects.vdb", grid);
        ASSERT_EQ(ids.dims, phases.dims);
        std::set<std::int32_t> seen;
        for (std::size_t i = 0; i < ids.size(); ++i) {
            ASSERT_EQ(ids.values[i] != 0, phases.values[i] == phase) << grid << " at " << i;
            if (ids.values[i])
                seen.insert(ids.values[i]);
        }
        const auto n = rep.at(count).get<std::int32_t>();
        ASSERT_GT(n, 2);
        EXPECT_EQ(seen.size(), static_cast<std::size_t>(n)) << grid;
        EXPECT_EQ(*seen.rbegin(), n) << grid;
    }
    // 32-bit ids have no 8-bit TIFF form: one line, nothing written.
    test::expect_one_line_error(
        test::run_tool("make-phantom", {"--size", "16", "-o", (dir / "s2").string(), "-t",
                                        (dir / "t2.vdb").string(), "--truth-objects",
                                        (dir / "objects.tif").string()}),
        "make-phantom", "must be a .vdb file");
    EXPECT_FALSE(std::filesystem::exists(dir / "s2"));
    EXPECT_FALSE(std::filesystem::exists(dir / "objects.tif"));
}

// Pores below --min-pore-size leave the object scores on both sides: a truth scored against
// itself counts exactly its pores of that size and more.
TEST(ScoreSegmentationTool, PoresBelowTheMinimumSizeAreLeftOutOfTheObjectScores) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 64, 48,
                       {"--truth-objects", (dir / "objects.vdb").string(), "--pore-min-diameter",
                        "0.00025", "--pore-max-diameter", "0.002"});
    const auto ids = volume::read_vdb_ids(dir / "objects.vdb", "pore_ids");
    std::map<std::int32_t, std::uint64_t> voxels;
    for (auto id : ids.values)
        if (id)
            ++voxels[id];
    const double voxel = ids.voxel_volume_m3();
    std::size_t large = 0;
    for (const auto& [id, n] : voxels)
        large += std::cbrt(6 * static_cast<double>(n) * voxel / 3.141592653589793) >= 1e-3;
    ASSERT_GT(large, 0u);
    ASSERT_LT(large, voxels.size());
    const auto truth = (dir / "truth.vdb").string();
    const auto r =
        test::run_tool("score-segmentation",
                       {truth, "-t", truth, "--truth-objects", (dir / "objects.vdb").string(),
                        "--min-pore-size", "1", "-q", "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto pores = test::read_json(dir / "r.json").at("objects").at("pore");
    EXPECT_EQ(pores.at("truth_count").get<std::size_t>(), large);
    EXPECT_EQ(pores.at("segmented_count").get<std::size_t>(), large);
    EXPECT_DOUBLE_EQ(pores.at("min_diameter_m").get<double>(), 1e-3);
}

// Labels from elsewhere come as 8-bit TIFF or MetaImage: scored as the .vdb they came from.
TEST(ScoreSegmentationTool, LabelsAsTiffOrMetaImageScoreAsTheVdb) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 48, 49);
    const auto truth = (dir / "truth.vdb").string();
    for (const std::string form : {"t.tif", "t.mhd"}) {
        ASSERT_EQ(
            test::run_tool("convert-scan", {"-q", truth, (dir / form).string(), "--grid", "phases"})
                .exit_code,
            0);
        const auto r =
            test::run_tool("score-segmentation", {(dir / form).string(), "-t", truth, "-q",
                                                  "--report", (dir / "r.json").string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto rep = test::read_json(dir / "r.json");
        for (const char* p : {"background", "mortar", "aggregate", "pore"})
            EXPECT_DOUBLE_EQ(rep.at("phases").at(p).at("dice").get<double>(), 1.0) << form << p;
    }
}
