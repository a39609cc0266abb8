// SPDX-License-Identifier: GPL-3.0-or-later
// pack-spheres on the command line: the figures of its report, --spheres, determinism and bad
// input.
#include "mesh/mesh_file.hpp"
#include "mesh_fixtures.hpp"
#include "packing/packing.hpp"
#include "specimen_tool_checks.hpp"

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

/// A 1 cm cube meshed for about 3000 spheres, in the test's own scratch directory (ctest runs
/// tests as parallel processes, so a shared one would race).
fs::path small_mesh(const fs::path& dir) {
    test::run_ok("mesh-cube",
                 {"-q", "-o", (dir / "m.h5").string(), "--cube", "0.01", "--spheres", "3000"});
    return dir / "m.h5";
}

} // namespace

TEST(PackSpheresTool, ReportsTheFiguresOfThePacking) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir).string();
    test::run_ok("pack-spheres", {"-q", "-m", mesh, "-o", (dir / "p.h5").string(), "--report",
                                  (dir / "r.json").string(), "--vtp", (dir / "p.vtp").string()});
    const auto p = packing::read_packing(dir / "p.h5");
    const auto j = test::read_json(dir / "r.json");
    EXPECT_EQ(j["spheres"].get<std::size_t>(), p.size());
    EXPECT_NEAR(j["radius_ratio"].get<double>(), 4, 1e-12);
    EXPECT_GE(j["solid_fraction"].get<double>(), 0.60);
    EXPECT_LE(j["max_overlap_over_rmin"].get<double>(), 1e-4);
    EXPECT_LE(j["max_face_crossing_m"].get<double>(), 0.0);
    EXPECT_LT(j["fabric"]["deviator_over_trace"].get<double>(), 0.05);
    std::size_t binned = 0;
    for (const auto& c : j["radius_histogram"]["counts"])
        binned += c.get<std::size_t>();
    EXPECT_EQ(binned, p.size());
    EXPECT_GT(j["spheres_per_second"].get<double>(), 0);
    EXPECT_GE(j["stages"].size(), 8u);
    EXPECT_EQ(p.box.max, (std::array<double, 3>{0.01, 0.01, 0.01}));
    EXPECT_TRUE(fs::exists(dir / "p.vtp"));
}

TEST(PackSpheresTool, HitsTheRequestedCountWithinFivePercent) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir).string();
    for (const char* n : {"2000"}) {
        test::run_ok("pack-spheres", {"-q", "-m", mesh, "-o", (dir / "p.h5").string(), "--spheres",
                                      n, "--report", (dir / "r.json").string()});
        const auto count = static_cast<double>(packing::read_packing(dir / "p.h5").size());
        EXPECT_NEAR(count / std::stod(n), 1, 0.05) << n;
        EXPECT_NEAR(test::read_json(dir / "r.json")["radius_ratio"].get<double>(), 4, 1e-9);
    }
}

TEST(PackSpheresTool, SameSeedSamePackingWhateverTheThreads) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir).string();
    test::run_ok("pack-spheres",
                 {"-q", "-m", mesh, "-o", (dir / "a.h5").string(), "--threads", "1"});
    test::run_ok("pack-spheres",
                 {"-q", "-m", mesh, "-o", (dir / "b.h5").string(), "--threads", "2"});
    const auto a = packing::read_packing(dir / "a.h5");
    const auto b = packing::read_packing(dir / "b.h5");
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.radius, b.radius);
}

TEST(PackSpheresTool, RadiusRangeOptions) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir).string();
    test::run_ok("pack-spheres", {"-q", "-m", mesh, "-o", (dir / "p.h5").string(), "--rmin", "2e-4",
                                  "--rmax", "5e-4"});
    const auto p = packing::read_packing(dir / "p.h5");
    for (double r : p.radius) {
        EXPECT_GE(r, 2e-4 * (1 - 1e-9));
        EXPECT_LE(r, 5e-4);
    }
}

TEST(PackSpheresTool, AMonodisperseRangeWorksWithAWarning) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir).string();
    const auto r = test::run_tool(
        "pack-spheres", {"-q", "-m", mesh, "-o", (dir / "p.h5").string(), "--radius-ratio", "1"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("nearly monodisperse"), std::string::npos) << r.err;
    const auto p = packing::read_packing(dir / "p.h5");
    EXPECT_GT(p.size(), 100u);
    EXPECT_NEAR(*std::max_element(p.radius.begin(), p.radius.end()),
                *std::min_element(p.radius.begin(), p.radius.end()), 1e-12);
}

TEST(PackSpheresTool, BadInput) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir).string();
    const auto out = dir / "p.h5";
    test::expect_rejected("pack-spheres",
                          {"-m", mesh, "-o", out.string(), "--rmin", "5e-4", "--rmax", "2e-4"}, out,
                          "larger than --rmax");
    test::expect_rejected("pack-spheres", {"-m", mesh, "-o", out.string(), "--rmin", "5e-4"}, out,
                          "requires");
    test::expect_rejected("pack-spheres", {"-m", mesh, "-o", out.string(), "--radius-ratio", "0.5"},
                          out, "at least 1");
    test::expect_rejected("pack-spheres",
                          {"-m", mesh, "-o", out.string(), "--rmin", "1e-3", "--rmax", "6e-3"}, out,
                          "half the smallest box extent");
    test::expect_rejected("pack-spheres", {"-m", (dir / "absent.h5").string(), "-o", out.string()},
                          out, "does not exist");
    // A mesh with a flat tetrahedron, and a packing given as a mesh.
    auto flat = test::kuhn_cube(0.01);
    flat.nodes.push_back({0.005, 0.005, 0});
    flat.tetrahedra.push_back({0, 1, 2, 8});
    mesh::write_mesh(dir / "flat.h5", flat, "{}");
    test::expect_rejected("pack-spheres", {"-m", (dir / "flat.h5").string(), "-o", out.string()},
                          out, "tetrahedron 6 (nodes 0 1 2 8) has zero volume");
    packing::Packing p;
    p.box = {{0, 0, 0}, {1, 1, 1}};
    p.add({0.5, 0.5, 0.5}, 0.1);
    packing::write_packing(dir / "packing.h5", p, "{}");
    test::expect_rejected("pack-spheres", {"-m", (dir / "packing.h5").string(), "-o", out.string()},
                          out, "not a tomodem tetrahedral mesh");
}

TEST(PackSpheresTool, SignalsLeaveNoTemporaries) {
    const auto dir = test::scratch_dir();
    const auto mesh = small_mesh(dir);
    test::expect_signals_leave_no_temporaries(
        "pack-spheres", {"-m", mesh.string(), "-o", (dir / "p.h5").string(), "--threads", "1"},
        dir);
}
