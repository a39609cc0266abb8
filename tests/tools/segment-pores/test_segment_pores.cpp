// SPDX-License-Identifier: GPL-3.0-or-later
// segment-pores from the command line: outputs, porosity matching, modes, bad and extreme scans.
#include "phantom/phantom.hpp"
#include "segment/scoring.hpp"
#include "segment_test_helpers.hpp"

#include <cmath>
#include <random>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

const fs::path sample_scan = test::source_dir() / "sample_data" / "scan";
const fs::path sample_truth = test::source_dir() / "sample_data" / "truth.vdb";

double mask_dice(const volume::Volume<std::uint8_t>& mask,
                 const volume::Volume<std::uint8_t>& labels, bool (*is_phase)(std::uint8_t)) {
    double both = 0, a = 0, b = 0;
    for (std::size_t i = 0; i < mask.size(); ++i) {
        const bool t = is_phase(labels.values[i]);
        both += mask.values[i] && t;
        a += mask.values[i] != 0;
        b += t;
    }
    return 2 * both / (a + b);
}

bool is_pore(std::uint8_t l) {
    return l == volume::Phase::pore;
}
bool is_specimen(std::uint8_t l) {
    return l != volume::Phase::background;
}

} // namespace

TEST(SegmentPoresTool, HelpAndVersion) {
    const auto help = test::run_tool("segment-pores", {"--help"});
    EXPECT_EQ(help.exit_code, 0);
    for (const char* option :
         {"--porosity", "--threshold", "--mode", "--background", "--min-pore-voxels", "--report"})
        EXPECT_NE(help.out.find(option), std::string::npos) << option;
    EXPECT_EQ(test::run_tool("segment-pores", {"--version"}).exit_code, 0);
}

TEST(SegmentPoresTool, SampleScanMatchesThePorosityAndTheTruth) {
    const auto dir = test::scratch_dir();
    const auto r =
        test::run_tool("segment-pores", {sample_scan.string(), "-o", (dir / "pores.vdb").string(),
                                         "--report", (dir / "report.json").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    const auto rep = test::read_json(dir / "report.json");
    EXPECT_NEAR(rep.at("porosity").get<double>(), 0.035, 1e-4);
    EXPECT_GT(rep.at("pore_count").get<int>(), 100);
    EXPECT_TRUE(rep.at("threshold_gray").is_number());
    EXPECT_EQ(rep.at("mode"), "slice");
    EXPECT_TRUE(rep.contains("provenance"));

    const auto grids = volume::list_vdb_grids(dir / "pores.vdb");
    ASSERT_EQ(grids.size(), 2u);
    for (const auto& g : grids) {
        EXPECT_TRUE(g.name == "pores" || g.name == "specimen") << g.name;
        EXPECT_EQ(g.type, "bool");
        EXPECT_TRUE(g.metadata.strings.count("provenance"));
        // The names docs/formats.md lists for the segmentation grids.
        for (const char* key :
             {"threshold_gray", "porosity", "porosity_target", "air_threshold_gray"})
            EXPECT_TRUE(g.metadata.numbers.count(key)) << key;
        EXPECT_EQ(g.metadata.strings.at("background_mode"), "slice");
        EXPECT_NEAR(g.metadata.numbers.at("porosity"), 0.035, 1e-4);
    }
    const auto truth = volume::read_vdb_labels(sample_truth, "phases");
    const auto pores = volume::read_vdb_mask(dir / "pores.vdb", "pores");
    const auto specimen = volume::read_vdb_mask(dir / "pores.vdb", "specimen");
    EXPECT_GE(mask_dice(pores, truth, is_pore), 0.95);
    EXPECT_GE(mask_dice(specimen, truth, is_specimen), 0.999);
}

TEST(SegmentPoresTool, SliceAndVolumeModesAgreeOnACylinder) {
    const auto dir = test::scratch_dir();
    std::uint64_t specimen[2];
    int i = 0;
    for (const char* mode : {"slice", "volume"}) {
        const auto out = dir / (std::string(mode) + ".vdb");
        const auto r =
            test::run_tool("segment-pores", {sample_scan.string(), "-o", out.string(), "--mode",
                                             mode, "-q", "--report", (dir / "r.json").string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        specimen[i++] = test::read_json(dir / "r.json").at("specimen_voxels").get<std::uint64_t>();
    }
    // Pores are closed cavities: both modes find the same specimen, to a handful of voxels.
    EXPECT_NEAR(static_cast<double>(specimen[0]), static_cast<double>(specimen[1]),
                1e-4 * static_cast<double>(specimen[0]));
}

TEST(SegmentPoresTool, PorosityTargetsAtAndBeyondTheLimits) {
    const auto dir = test::scratch_dir();
    const auto out = (dir / "p.vdb").string();
    for (const char* p : {"1", "1.5", "-0.2"})
        test::expect_one_line_error(
            test::run_tool("segment-pores", {sample_scan.string(), "-o", out, "--porosity", p}),
            "segment-pores", "--porosity must lie in [0, 1)");
    const auto zero =
        test::run_tool("segment-pores", {sample_scan.string(), "-o", out, "--porosity", "0", "-q",
                                         "--report", (dir / "r.json").string()});
    ASSERT_EQ(zero.exit_code, 0) << zero.err;
    const auto rep = test::read_json(dir / "r.json");
    EXPECT_EQ(rep.at("pore_voxels").get<int>(), 0);
    EXPECT_TRUE(rep.at("threshold_gray").is_null());
    EXPECT_EQ(test::run_tool("segment-pores", {sample_scan.string(), "-o", out, "--porosity",
                                               "0.03", "--threshold", "9000"})
                  .exit_code,
              2);
}

TEST(SegmentPoresTool, SmallPoresAreDiscardedAndCounted) {
    const auto dir = test::scratch_dir();
    const auto r = test::run_tool(
        "segment-pores", {sample_scan.string(), "-o", (dir / "p.vdb").string(), "--min-pore-voxels",
                          "40", "-q", "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rep = test::read_json(dir / "r.json");
    EXPECT_GT(rep.at("removed_pore_count").get<int>(), 0);
    EXPECT_NEAR(rep.at("porosity").get<double>(), 0.035, 2e-4); // re-matched after removal
    EXPECT_EQ(rep.at("min_pore_voxels").get<int>(), 40);
}

TEST(SegmentPoresTool, UniformAndAirOnlyScansAreClearErrors) {
    const auto dir = test::scratch_dir();
    const volume::Volume<std::uint16_t> uniform({32, 32, 8}, {2.5e-4, 2.5e-4, 2.5e-4}, 20000);
    test::expect_one_line_error(
        test::run_tool("segment-pores", {test::write_mhd_scan(dir, "uniform", uniform).string(),
                                         "-o", (dir / "p.vdb").string()}),
        "segment-pores", "uniform");
    volume::Volume<std::uint16_t> air({48, 48, 12}, {2.5e-4, 2.5e-4, 2.5e-4});
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(3000, 600);
    for (auto& v : air.values)
        v = static_cast<std::uint16_t>(std::max(0.0, noise(rng)));
    test::expect_one_line_error(
        test::run_tool("segment-pores", {test::write_mhd_scan(dir, "air", air).string(), "-o",
                                         (dir / "p.vdb").string()}),
        "segment-pores", "do not split into air and material");
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    EXPECT_FALSE(fs::exists(dir / "p.vdb"));
}

TEST(SegmentPoresTool, SpecimenTouchingTheSides) {
    const auto dir = test::scratch_dir();
    // A cylinder as wide as the scan: the four air corners are background.
    phantom::PhantomOptions o;
    o.dims = {96, 96, 48};
    o.specimen_diameter_fraction = 1.0;
    o.seed = 41;
    const auto ph = phantom::make_phantom(o);
    const auto wide = test::write_mhd_scan(dir, "wide", ph.gray);
    auto r =
        test::run_tool("segment-pores", {wide.string(), "-o", (dir / "wide.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GE(
        mask_dice(volume::read_vdb_mask(dir / "wide.vdb", "specimen"), ph.labels, is_specimen),
        0.999);
    EXPECT_GE(mask_dice(volume::read_vdb_mask(dir / "wide.vdb", "pores"), ph.labels, is_pore), 0.9);

    // A cube cut inside the specimen has no air: the default refuses and says what to do.
    volume::Volume<std::uint16_t> cube({40, 40, 40}, ph.gray.voxel_size_m);
    volume::Volume<std::uint8_t> cube_truth(cube.dims, cube.voxel_size_m);
    for (std::int64_t z = 0; z < 40; ++z)
        for (std::int64_t y = 0; y < 40; ++y)
            for (std::int64_t x = 0; x < 40; ++x) {
                cube(x, y, z) = ph.gray(x + 28, y + 28, z + 4);
                cube_truth(x, y, z) = ph.labels(x + 28, y + 28, z + 4);
            }
    const auto cut = test::write_mhd_scan(dir, "cube", cube);
    test::expect_one_line_error(
        test::run_tool("segment-pores", {cut.string(), "-o", (dir / "cube.vdb").string()}),
        "segment-pores", "--background keep");
    std::uint64_t pores = 0;
    for (auto l : cube_truth.values)
        pores += l == volume::Phase::pore;
    r = test::run_tool("segment-pores",
                       {cut.string(), "-o", (dir / "cube.vdb").string(), "--background", "keep",
                        "--porosity", std::to_string(static_cast<double>(pores) / 64000), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GE(mask_dice(volume::read_vdb_mask(dir / "cube.vdb", "pores"), cube_truth, is_pore),
              0.9);
}

TEST(SegmentPoresTool, EightBitSlices) {
    const auto dir = test::scratch_dir();
    test::make_phantom(dir, 96, 42, {"--bit-depth", "8"});
    const auto r =
        test::run_tool("segment-pores", {(dir / "scan").string(), "-o", (dir / "p.vdb").string(),
                                         "-q", "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rep = test::read_json(dir / "r.json");
    EXPECT_EQ(rep.at("bit_depth").get<int>(), 8);
    EXPECT_LT(rep.at("threshold_gray").get<int>(), 256);
    EXPECT_NEAR(rep.at("porosity").get<double>(), 0.035, 2e-3); // 256 levels only
    EXPECT_GE(mask_dice(volume::read_vdb_mask(dir / "p.vdb", "pores"),
                        volume::read_vdb_labels(dir / "truth.vdb", "phases"), is_pore),
              0.9);
}

TEST(SegmentPoresTool, BadArgumentsAndPaths) {
    const auto dir = test::scratch_dir();
    test::expect_one_line_error(test::run_tool("segment-pores", {(dir / "missing").string(), "-o",
                                                                 (dir / "p.vdb").string()}),
                                "segment-pores", "missing");
    test::expect_one_line_error(test::run_tool("segment-pores", {sample_scan.string(), "-o",
                                                                 (dir / "no" / "p.vdb").string()}),
                                "segment-pores", "no");
    EXPECT_EQ(test::run_tool("segment-pores", {sample_scan.string(), "-o", (dir / "p.vdb").string(),
                                               "--mode", "diagonal"})
                  .exit_code,
              2);
    EXPECT_EQ(test::run_tool("segment-pores", {sample_scan.string()}).exit_code, 2);
    test::expect_one_line_error(
        test::run_tool("segment-pores", {sample_scan.string(), "-o", (dir / "p.vdb").string(),
                                         "--voxel-size", "1e-4", "2e-4"}),
        "segment-pores", "1 value (cubic voxels) or 3");
    test::expect_one_line_error(
        test::run_tool("segment-pores", {sample_scan.string(), "-o", (dir / "p.vdb").string(),
                                         "--voxel-size", "-1"}),
        "segment-pores", "--voxel-size: must be a finite number > 0");
}

TEST(SegmentPoresTool, VdbGrayInput) {
    const auto dir = test::scratch_dir();
    const auto scan = volume::read_scan(sample_scan);
    volume::VdbWriter w("{}");
    w.add_gray("gray", scan.gray);
    w.write(dir / "scan.vdb");
    const auto r = test::run_tool("segment-pores",
                                  {(dir / "scan.vdb").string(), "-o", (dir / "p.vdb").string(),
                                   "-q", "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rep = test::read_json(dir / "r.json");
    EXPECT_NEAR(rep.at("porosity").get<double>(), 0.035, 1e-4);
    EXPECT_EQ(rep.at("voxel_size_m"), (nlohmann::json{2.5e-4, 2.5e-4, 2.5e-4}));
}

TEST(SegmentPoresTool, AScanWithoutVoxelSizeIsRefusedUnlessGiven) {
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint16_t> gray({8, 8, 4}, {1e-4, 1e-4, 1e-4});
    for (std::size_t i = 0; i < gray.size(); ++i)
        gray.values[i] = static_cast<std::uint16_t>(1000 + (i * 7919) % 50000);
    const auto header = test::write_mhd_scan(dir, "plain", gray);
    {
        // The same header without its ElementSpacing.
        std::ifstream in(header);
        std::string text, line;
        while (std::getline(in, line))
            if (line.rfind("ElementSpacing", 0) != 0)
                text += line + "\n";
        in.close();
        std::ofstream(header) << text;
    }
    const auto out = (dir / "p.vdb").string();
    test::expect_one_line_error(test::run_tool("segment-pores", {header.string(), "-o", out}),
                                "segment-pores", "does not state its voxel size");
    EXPECT_FALSE(fs::exists(out));
    const auto r = test::run_tool("segment-pores", {header.string(), "-o", out, "--voxel-size",
                                                    "1e-6", "--background", "keep", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(volume::read_vdb_mask(out, "pores").voxel_size_m,
              (std::array<double, 3>{1e-6, 1e-6, 1e-6}));
}

TEST(SegmentPoresTool, MasksAsTiffAndMetaImageMatchTheVdb) {
    const auto dir = test::scratch_dir();
    for (const char* name : {"p.vdb", "p.tif", "p.mhd"})
        ASSERT_EQ(test::run_tool("segment-pores",
                                 {sample_scan.string(), "-o", (dir / name).string(), "-q"})
                      .exit_code,
                  0)
            << name;
    EXPECT_TRUE(fs::exists(dir / "p.raw"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    const auto pores = volume::read_vdb_mask(dir / "p.vdb", "pores");
    const auto specimen = volume::read_vdb_mask(dir / "p.vdb", "specimen");
    for (const char* name : {"p.tif", "p.mhd"}) {
        SCOPED_TRACE(name);
        const auto codes = volume::read_scan(dir / name);
        ASSERT_EQ(codes.gray.dims, pores.dims);
        EXPECT_EQ(codes.bit_depth, 8);
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(codes.gray.voxel_size_m[a], pores.voxel_size_m[a], 1e-15);
        std::size_t wrong = 0;
        for (std::size_t i = 0; i < pores.size(); ++i) {
            const int expected = pores.values[i]      ? volume::Phase::pore
                                 : specimen.values[i] ? volume::Phase::mortar
                                                      : volume::Phase::background;
            wrong += codes.gray.values[i] != expected;
        }
        EXPECT_EQ(wrong, 0u);
    }
}
