// SPDX-License-Identifier: GPL-3.0-or-later
// segment-aggregates from the command line: the accuracy targets on 256^3 phantoms (default
// noise, twice the noise, a seed no development run used), outputs, figures, bad input.
#include "segment_test_helpers.hpp"
#include "volume/roi.hpp"

#include <cmath>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <random>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

const fs::path sample_scan = test::source_dir() / "sample_data" / "scan";

/// segment-pores then segment-aggregates on dir/scan, then score-segmentation against
/// dir/truth.vdb; returns the score report.
nlohmann::json segment_and_score(const fs::path& dir, std::vector<std::string> extra = {},
                                 std::vector<std::string> pore_options = {}) {
    std::vector<std::string> pore_args = {(dir / "scan").string(), "-o",
                                          (dir / "pores.vdb").string(), "-q"};
    pore_args.insert(pore_args.end(), pore_options.begin(), pore_options.end());
    auto r = test::run_tool("segment-pores", pore_args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> args = {(dir / "scan").string(),
                                     "--pores",
                                     (dir / "pores.vdb").string(),
                                     "-o",
                                     (dir / "phases.vdb").string(),
                                     "-q",
                                     "--report",
                                     (dir / "aggregates.json").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    r = test::run_tool("segment-aggregates", args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("score-segmentation",
                       {(dir / "phases.vdb").string(), "-t", (dir / "truth.vdb").string(), "-q",
                        "--report", (dir / "score.json").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return test::read_json(dir / "score.json");
}

void expect_accuracy_targets(const nlohmann::json& score) {
    const auto& p = score.at("phases");
    EXPECT_GE(p.at("pore").at("dice").get<double>(), 0.90);
    EXPECT_GE(p.at("aggregate").at("dice").get<double>(), 0.90);
    for (const char* phase : {"mortar", "aggregate", "pore"})
        EXPECT_LT(std::abs(p.at(phase).at("fraction_error").get<double>()), 0.01) << phase;
}

} // namespace

// The targets at 256^3: Dice >= 0.90 for pores and aggregates, each phase fraction within
// 1 % (absolute). The seeds below were never used while the method was developed and calibrated.
TEST(SegmentAggregatesTool, AccuracyTargetsAtDefaultNoise) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 256, 5101);
    expect_accuracy_targets(segment_and_score(dir));
}

TEST(SegmentAggregatesTool, AccuracyTargetsAtTwiceTheNoise) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 256, 5102, {"--noise", "1200"});
    expect_accuracy_targets(segment_and_score(dir));
}

TEST(SegmentAggregatesTool, AccuracyTargetsOnAnotherSeed) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 256, 5103);
    expect_accuracy_targets(segment_and_score(dir));
}

TEST(SegmentAggregatesTool, OutputsReportAndFigures) {
    const auto dir = test::scratch_dir();
    auto r = test::run_tool("segment-pores",
                            {sample_scan.string(), "-o", (dir / "pores.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("segment-aggregates",
                       {sample_scan.string(), "--pores", (dir / "pores.vdb").string(), "-o",
                        (dir / "phases.vdb").string(), "--slice-png", (dir / "slice.png").string(),
                        "--slice", "20", "--histogram-png", (dir / "hist.png").string(),
                        "--histogram-svg", (dir / "hist.svg").string(), "--report",
                        (dir / "r.json").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());

    const auto rep = test::read_json(dir / "r.json");
    EXPECT_LT(rep.at("low_peak_std").get<double>(), rep.at("threshold_std").get<double>());
    EXPECT_LT(rep.at("threshold_std").get<double>(), rep.at("high_peak_std").get<double>());
    EXPECT_EQ(rep.at("threshold_source"), "valley");
    EXPECT_EQ(rep.at("window_voxels"), (nlohmann::json{5, 5, 5}));
    const auto& f = rep.at("fractions");
    EXPECT_NEAR(f.at("mortar").get<double>() + f.at("aggregate").get<double>() +
                    f.at("pore").get<double>(),
                1.0, 1e-12);
    EXPECT_GT(rep.at("aggregate_count").get<int>(), 50);
    const auto& sizes = rep.at("size_distribution");
    int counted = 0;
    for (const auto& c : sizes.at("count"))
        counted += c.get<int>();
    EXPECT_EQ(counted, rep.at("aggregate_count").get<int>());
    EXPECT_GE(rep.at("equivalent_diameter_m").at("min").get<double>(),
              rep.at("min_aggregate_diameter_m").get<double>());
    const auto& table = rep.at("aggregates");
    EXPECT_EQ(table.at("columns").at(4), "sphericity");
    ASSERT_EQ(table.at("rows").size(), rep.at("aggregate_count").get<std::size_t>());
    for (const auto& row : table.at("rows")) {
        EXPECT_GT(row.at(4).get<double>(), 0.5);
        EXPECT_LT(row.at(4).get<double>(), 1.1);
    }

    const auto grids = volume::list_vdb_grids(dir / "phases.vdb");
    ASSERT_EQ(grids.size(), 3u);
    for (const auto& g : grids) {
        EXPECT_EQ(g.type, g.name == "aggregates" ? "bool" : "int32") << g.name;
        EXPECT_TRUE(g.name == "phases" || g.name == "aggregates" || g.name == "aggregate_ids")
            << g.name;
        EXPECT_TRUE(g.metadata.strings.count("provenance"));
        for (const char* key : {"threshold_std", "window_voxels", "min_aggregate_diameter_m"})
            EXPECT_TRUE(g.metadata.numbers.count(key)) << key;
        EXPECT_EQ(g.metadata.strings.at("boundary"), "restore");
        if (g.name == "phases") {
            EXPECT_TRUE(g.metadata.strings.count("codes"));
            for (const char* key : {"mortar_fraction", "aggregate_fraction", "pore_fraction"})
                EXPECT_TRUE(g.metadata.numbers.count(key)) << key;
        }
    }
    const auto phases = volume::read_vdb_labels(dir / "phases.vdb", "phases");
    const auto aggregates = volume::read_vdb_mask(dir / "phases.vdb", "aggregates");
    const auto ids = volume::read_vdb_ids(dir / "phases.vdb", "aggregate_ids");
    std::vector<std::uint64_t> voxels(table.at("rows").size() + 1, 0);
    for (std::size_t i = 0; i < phases.size(); ++i) {
        ASSERT_EQ(aggregates.values[i] != 0, phases.values[i] == volume::Phase::aggregate) << i;
        ASSERT_EQ(ids.values[i] != 0, aggregates.values[i] != 0) << i;
        ASSERT_LT(static_cast<std::size_t>(ids.values[i]), voxels.size());
        ++voxels[static_cast<std::size_t>(ids.values[i])];
    }
    for (std::size_t k = 1; k < voxels.size(); ++k)
        EXPECT_EQ(voxels[k], table.at("rows").at(k - 1).at(1).get<std::uint64_t>()) << k;

    const cv::Mat slice = cv::imread((dir / "slice.png").string());
    EXPECT_EQ(slice.cols, 2 * 128 * 4 + 10); // 128 pixels scaled by 4, two panels
    const cv::Mat hist = cv::imread((dir / "hist.png").string());
    EXPECT_EQ(hist.cols, 900);
    // The same figure as SVG, its marks labelled with the report's thresholds.
    const std::string svg = test::read_file(dir / "hist.svg");
    EXPECT_NE(svg.find(fmt::format(">valley threshold = {:.4g}</text>",
                                   rep.at("threshold_std").get<double>())),
              std::string::npos)
        << svg.substr(0, 2000);
}

// Touching aggregates (no gap, blurred) are one connected mask; the watershed gives them back
// as grains. Seed 5104 was not used in tuning --grain-h (seeds 1-3 at 160^3 were).
TEST(SegmentAggregatesTool, TouchingAggregatesAreCountedAsGrains) {
    const auto dir = test::scratch_dir();
    test::make_phantom(
        dir, 128, 5104,
        {"--touching-aggregates", "--truth-objects", (dir / "objects.vdb").string()});
    auto objects = [&](const std::vector<std::string>& options) {
        segment_and_score(dir, options);
        const auto r = test::run_tool("score-segmentation",
                                      {(dir / "phases.vdb").string(), "-t",
                                       (dir / "truth.vdb").string(), "--truth-objects",
                                       (dir / "objects.vdb").string(), "--min-aggregate-size",
                                       "1.5", "-q", "--report", (dir / "objects.json").string()});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return test::read_json(dir / "objects.json").at("objects").at("aggregate");
    };
    // Measured: 291 grains for 313 (-7 %), grading within 7.3 %, matched Dice 0.82.
    const auto split = objects({});
    EXPECT_LT(std::abs(split.at("count_error").get<double>()), 0.15);
    EXPECT_LT(split.at("grading_max_error").get<double>(), 0.10);
    EXPECT_GT(split.at("matched_dice_mean").get<double>(), 0.75);
    // Connected components instead: 115 (-63 %).
    const auto merged = objects({"--grain-h", "0"});
    EXPECT_LT(merged.at("count_error").get<double>(), -0.4);
}

// Noise below the porosity-matched threshold makes speckles of a voxel or two; the size filter
// inside the match keeps them out of the pores. Seed 5105 at noise 2000 and blur 0.8 was not
// used in choosing segment-pores' default.
TEST(SegmentAggregatesTool, NoiseSpecklesAreNoPores) {
    const auto dir = test::scratch_dir();
    test::make_phantom(
        dir, 128, 5105,
        {"--noise", "2000", "--blur", "0.8", "--truth-objects", (dir / "objects.vdb").string()});
    auto pores = [&](const std::vector<std::string>& options) {
        const auto score = segment_and_score(dir, {}, options);
        const auto r = test::run_tool(
            "score-segmentation",
            {(dir / "phases.vdb").string(), "-t", (dir / "truth.vdb").string(), "--truth-objects",
             (dir / "objects.vdb").string(), "-q", "--report", (dir / "objects.json").string()});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_LT(std::abs(score.at("phases").at("pore").at("fraction_error").get<double>()), 1e-3);
        return test::read_json(dir / "objects.json").at("objects").at("pore");
    };
    // Measured: 279 pores for 287 (-2.8 %); without the filter 1504 (+424 %).
    EXPECT_LT(std::abs(pores({}).at("count_error").get<double>()), 0.15);
    EXPECT_GT(pores({"--min-pore-voxels", "1"}).at("count_error").get<double>(), 1.0);
}

// Ring artefacts read as texture to the standard-deviation filter, so the aggregates they cross
// are lost; convert-scan --remove-rings before the segmentation gives them back. Seed 5106.
TEST(SegmentAggregatesTool, RingsRemovedByConvertScanGiveTheAggregatesBack) {
    const auto dir = test::scratch_dir();
    const auto plain = dir / "plain", ringed = dir / "ringed", removed = dir / "removed";
    for (const auto& d : {plain, ringed, removed})
        fs::create_directories(d);
    test::make_phantom(plain, 128, 5106, {"--touching-aggregates"});
    test::make_phantom(ringed, 128, 5106,
                       {"--touching-aggregates", "--rings", "12", "--ring-amplitude", "2500"});
    fs::copy_file(ringed / "truth.vdb", removed / "truth.vdb");
    auto r = test::run_tool("convert-scan", {(ringed / "scan").string(),
                                             (removed / "scan").string(), "--remove-rings", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto dice = [](const nlohmann::json& score) {
        return score.at("phases").at("aggregate").at("dice").get<double>();
    };
    const double clean = dice(segment_and_score(plain)),
                 with_rings = dice(segment_and_score(ringed)),
                 after = dice(segment_and_score(removed));
    // Measured: 0.931 without rings, 0.831 with them, 0.930 once removed.
    EXPECT_LT(with_rings, clean - 0.05);
    EXPECT_GT(after, clean - 0.01);

    // A box off the axis: the axis stays the source's centre, so the box's voxels are corrected
    // as in the whole scan's correction; an axis 8 voxels off is not.
    auto box = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args = {(ringed / "scan").string(),
                                         (ringed / name).string(),
                                         "--remove-rings",
                                         "--roi",
                                         "16:128,:,:",
                                         "-q"};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto run = test::run_tool("convert-scan", args);
        EXPECT_EQ(run.exit_code, 0) << run.err;
        return volume::read_scan(ringed / name).gray;
    };
    const auto whole = volume::read_scan(removed / "scan").gray,
               source = volume::read_scan(ringed / "scan").gray;
    auto rms_against_whole = [&](const volume::Volume<std::uint16_t>& cut) {
        double sum = 0;
        for (std::int64_t z = 0; z < cut.dims.nz; ++z)
            for (std::int64_t y = 0; y < cut.dims.ny; ++y)
                for (std::int64_t x = 0; x < cut.dims.nx; ++x) {
                    const double d = static_cast<double>(cut(x, y, z)) - whole(x + 16, y, z);
                    sum += d * d;
                }
        return std::sqrt(sum / static_cast<double>(cut.size()));
    };
    const double uncorrected =
        rms_against_whole(volume::crop(source, {{16, 0, 0}, {128, 128, 128}}));
    EXPECT_LT(rms_against_whole(box("axis.mhd", {})), 0.3 * uncorrected);
    EXPECT_GT(rms_against_whole(box("off.mhd", {"--ring-centre", "56", "64"})), 0.6 * uncorrected);
}

TEST(SegmentAggregatesTool, EightBitScan) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 128, 43, {"--bit-depth", "8"});
    const auto s = segment_and_score(dir);
    EXPECT_GE(s.at("phases").at("aggregate").at("dice").get<double>(), 0.88);
    EXPECT_LT(std::abs(s.at("phases").at("aggregate").at("fraction_error").get<double>()), 0.02);
}

TEST(SegmentAggregatesTool, NonCubicVoxels) {
    // The sample with pairs of slices averaged: 0.25 x 0.25 x 0.5 mm voxels. The window stays
    // cubic in millimetres (5 x 5 x 3 voxels) and the segmentation matches the truth's even slices.
    const auto dir = test::scratch_dir();
    const auto fine = volume::read_scan(sample_scan);
    const auto fine_truth =
        volume::read_vdb_labels(test::source_dir() / "sample_data" / "truth.vdb", "phases");
    const auto& d = fine.gray.dims;
    const std::array<double, 3> vs{fine.gray.voxel_size_m[0], fine.gray.voxel_size_m[1],
                                   2 * fine.gray.voxel_size_m[2]};
    volume::Volume<std::uint16_t> coarse({d.nx, d.ny, d.nz / 2}, vs);
    volume::Volume<std::uint8_t> truth(coarse.dims, vs);
    for (std::int64_t z = 0; z < d.nz / 2; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                coarse(x, y, z) = static_cast<std::uint16_t>(
                    (fine.gray(x, y, 2 * z) + fine.gray(x, y, 2 * z + 1) + 1) / 2);
                truth(x, y, z) = fine_truth(x, y, 2 * z);
            }
    test::write_mhd_scan(dir, "scan", coarse);
    fs::rename(dir / "scan.mhd", dir / "coarse.mhd");
    volume::VdbWriter w("{}");
    w.add_labels("phases", truth);
    w.write(dir / "truth.vdb");
    const auto mhd = (dir / "coarse.mhd").string();
    auto r = test::run_tool("segment-pores", {mhd, "-o", (dir / "pores.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("segment-aggregates", {mhd, "--pores", (dir / "pores.vdb").string(), "-o",
                                              (dir / "phases.vdb").string(), "-q", "--report",
                                              (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(test::read_json(dir / "r.json").at("window_voxels"), (nlohmann::json{5, 5, 3}));
    r = test::run_tool("score-segmentation",
                       {(dir / "phases.vdb").string(), "-t", (dir / "truth.vdb").string(), "-q",
                        "--report", (dir / "s.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto s = test::read_json(dir / "s.json").at("phases");
    EXPECT_GE(s.at("aggregate").at("dice").get<double>(), 0.85);
    EXPECT_GE(s.at("pore").at("dice").get<double>(), 0.85);
}

TEST(SegmentAggregatesTool, WindowTooLargeOrEvenAndMismatchedMasks) {
    const auto dir = test::scratch_dir();
    auto r = test::run_tool("segment-pores",
                            {sample_scan.string(), "-o", (dir / "pores.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<std::string> base = {sample_scan.string(), "--pores",
                                           (dir / "pores.vdb").string(), "-o",
                                           (dir / "phases.vdb").string()};
    auto with = [&](std::vector<std::string> extra) {
        auto args = base;
        args.insert(args.end(), extra.begin(), extra.end());
        return test::run_tool("segment-aggregates", args);
    };
    test::expect_one_line_error(with({"--window", "129"}), "segment-aggregates",
                                "larger than the scan");
    test::expect_one_line_error(with({"--window", "4"}), "segment-aggregates", "odd");
    test::expect_one_line_error(with({"--slice", "500", "--slice-png", (dir / "s.png").string()}),
                                "segment-aggregates", "outside the scan");
    test::expect_one_line_error(with({"--voxel-size", "1e-3"}), "segment-aggregates", "voxel size");
    // Masks of another scan.
    test::make_phantom(dir, 32, 44);
    test::expect_one_line_error(
        test::run_tool("segment-aggregates",
                       {(dir / "scan").string(), "--pores", (dir / "pores.vdb").string(), "-o",
                        (dir / "phases.vdb").string()}),
        "segment-aggregates", "masks");
    EXPECT_FALSE(fs::exists(dir / "phases.vdb"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(SegmentAggregatesTool, NoTwoPeaksSuggestsTheThreshold) {
    // A cube of textureless noise: the filtered histogram has a single peak.
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint16_t> noise({48, 48, 48}, {2.5e-4, 2.5e-4, 2.5e-4});
    std::mt19937 rng(9);
    std::normal_distribution<double> n(27000, 1500);
    for (auto& v : noise.values)
        v = static_cast<std::uint16_t>(n(rng));
    const auto scan = test::write_mhd_scan(dir, "noise", noise).string();
    auto r = test::run_tool("segment-pores", {scan, "-o", (dir / "pores.vdb").string(),
                                              "--background", "keep", "--porosity", "0", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<std::string> base = {
        scan, "--pores", (dir / "pores.vdb").string(), "-o", (dir / "phases.vdb").string(), "-q"};
    test::expect_one_line_error(test::run_tool("segment-aggregates", base), "segment-aggregates",
                                "--threshold");
    auto args = base;
    args.insert(args.end(), {"--threshold", "1400", "--report", (dir / "r.json").string()});
    r = test::run_tool("segment-aggregates", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rep = test::read_json(dir / "r.json");
    EXPECT_EQ(rep.at("threshold_source"), "given");
    EXPECT_DOUBLE_EQ(rep.at("threshold_std").get<double>(), 1400);
    EXPECT_FALSE(rep.at("peaks_found").get<bool>());
}

TEST(SegmentAggregatesTool, PhasesAsTiffAndMetaImageMatchTheVdb) {
    const auto dir = test::scratch_dir();
    ASSERT_EQ(test::run_tool("segment-pores",
                             {sample_scan.string(), "-o", (dir / "pores.vdb").string(), "-q"})
                  .exit_code,
              0);
    for (const char* name : {"phases.vdb", "phases.tif", "phases.mhd"})
        ASSERT_EQ(test::run_tool("segment-aggregates",
                                 {sample_scan.string(), "--pores", (dir / "pores.vdb").string(),
                                  "-o", (dir / name).string(), "-q"})
                      .exit_code,
                  0)
            << name;
    const auto phases = volume::read_vdb_labels(dir / "phases.vdb", "phases");
    for (const char* name : {"phases.tif", "phases.mhd"}) {
        SCOPED_TRACE(name);
        const auto codes = volume::read_scan(dir / name);
        ASSERT_EQ(codes.gray.dims, phases.dims);
        EXPECT_TRUE(
            std::equal(phases.values.begin(), phases.values.end(), codes.gray.values.begin()));
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(codes.gray.voxel_size_m[a], phases.voxel_size_m[a], 1e-15);
    }
}

// segment-pores' masks as an 8-bit TIFF or MetaImage feed segment-aggregates as the .vdb does.
TEST(SegmentAggregatesTool, PoresAsTiffOrMetaImageGiveTheSamePhases) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 64, 5107);
    auto phases = [&](const std::string& pores) {
        auto r = test::run_tool("segment-pores",
                                {(dir / "scan").string(), "-o", (dir / pores).string(), "-q"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        const auto out = dir / (pores + ".phases.tif");
        r = test::run_tool(
            "segment-aggregates",
            {(dir / "scan").string(), "--pores", (dir / pores).string(), "-o", out.string(), "-q"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return volume::read_scan(out).gray.values;
    };
    const auto from_vdb = phases("pores.vdb");
    EXPECT_EQ(phases("pores.tif"), from_vdb);
    EXPECT_EQ(phases("pores.mhd"), from_vdb);
    // Phase labels are no pore masks: the aggregate code 2 is refused in one line.
    const auto r = test::run_tool("segment-aggregates", {(dir / "scan").string(), "--pores",
                                                         (dir / "pores.vdb.phases.tif").string(),
                                                         "-o", (dir / "no.tif").string()});
    test::expect_one_line_error(r, "segment-aggregates", "holds the code 2");
    EXPECT_FALSE(fs::exists(dir / "no.tif"));
}
