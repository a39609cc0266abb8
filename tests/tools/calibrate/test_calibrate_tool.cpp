// SPDX-License-Identifier: GPL-3.0-or-later
// calibrate as a user runs it: a material file that a scene takes as its [materials.mortar]
// and that carries the targets, the measured values and its provenance; a report of every
// evaluation; unreachable targets (a Poisson's ratio, a strength ratio), a packing too small for
// the tolerance and bad scenes refused in one line with status 2 and no output.
#include "dem/io/scene_file.hpp"
#include "packing/packing.hpp"
#include "test_packings.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

fs::path write_scene(const fs::path& dir) {
    packing::write_packing(dir / "packing.h5", dem::test::random_packing(500, 0.008, 3), "{}");
    std::ofstream(dir / "scene.toml") << R"([packing]
file = "packing.h5"
[model]
cohesive_radius_factor = 1.5
[materials.mortar]
density = 2250
micro_young_modulus = 18e9
shear_normal_stiffness_ratio = 0.2
tensile_strength = 3.5e6
softening = 2
cohesion = 10e6
link_friction_angle = 30
contact_friction_angle = 20
[loading]
type = "uniaxial_compression"
axial_strain_rate = 1
[stop]
axial_strain = 0.01
)";
    return dir / "scene.toml";
}

/// What calibrate wrote, as a user takes it: the material file, pasted into a scene's
/// [materials.mortar], and the report.
struct Calibrated {
    int exit_code = -1;
    std::string err, material_text;
    dem::model::InteractionMaterial material;
    nlohmann::json report;
};

/// Runs calibrate on `scene` with `options`, writing dir/mortar.toml and dir/r.json.
Calibrated calibrate_and_paste(const fs::path& dir, const fs::path& scene,
                               const std::vector<std::string>& options) {
    std::vector<std::string> args{
        scene.string(), "-o", (dir / "mortar.toml").string(), "--report", (dir / "r.json").string(),
        "--threads",    "1"};
    args.insert(args.end(), options.begin(), options.end());
    const auto r = test::run_tool("calibrate", args);
    Calibrated c;
    c.exit_code = r.exit_code;
    c.err = r.err;
    if (r.exit_code != 0)
        return c;
    c.material_text = test::read_file(dir / "mortar.toml");
    c.material = dem::io::parse_scene("[materials.mortar]\n" + c.material_text +
                                          "[loading]\ntype = \"uniaxial_compression\"\n"
                                          "axial_strain_rate = 1\n[stop]\naxial_strain = 0.01\n",
                                      "pasted.toml", dir)
                     .scene.parameters.pair[0];
    std::ifstream in(dir / "r.json");
    c.report = nlohmann::json::parse(in);
    return c;
}

} // namespace

TEST(CalibrateTool, WritesAMaterialFileAScenePastesIn) {
    const auto dir = test::scratch_dir();
    const auto c = calibrate_and_paste(dir, write_scene(dir),
                                       {"--young-modulus", "25e9", "--poisson-ratio", "0.18",
                                        "--compressive-strength", "20e6", "--tensile-strength",
                                        "6e6", "--strength-tolerance", "0.05"});
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_NE(c.material_text.find("# provenance: {"), std::string::npos);
    EXPECT_NE(c.material_text.find("cohesive_radius_factor = 1.5"), std::string::npos)
        << c.material_text;
    const auto& m = c.material;
    const auto& j = c.report;
    const auto& e = j["elastic"];
    EXPECT_DOUBLE_EQ(m.micro_young_modulus, e["micro_young_modulus_pa"].get<double>());
    EXPECT_DOUBLE_EQ(m.shear_normal_stiffness_ratio,
                     e["shear_normal_stiffness_ratio"].get<double>());
    EXPECT_LE(std::abs(e["young_modulus_relative_error"].get<double>()), 0.01);
    EXPECT_LE(std::abs(e["poisson_ratio_error"].get<double>()), 0.01);
    // The two ends of the static range, then a static solve and a run per iteration.
    EXPECT_EQ(e["evaluations"].size(), 2 + 2 * e["runs"].get<std::size_t>());
    const auto& s = j["strength"];
    EXPECT_DOUBLE_EQ(m.tensile_strength, s["tensile_link_strength_pa"].get<double>());
    EXPECT_DOUBLE_EQ(m.cohesion, s["cohesion_pa"].get<double>());
    // 500 spheres: the compressive peak scatters by ±4 % between nearby C0/T.
    EXPECT_LE(std::abs(s["compressive_strength_relative_error"].get<double>()), 0.05);
    EXPECT_LE(std::abs(s["tensile_strength_relative_error"].get<double>()), 0.05);
    EXPECT_EQ(s["evaluations"].size(), s["run_pairs"].get<std::size_t>());
    // What was not calibrated is the scene's.
    EXPECT_DOUBLE_EQ(m.softening, 2);
    EXPECT_NEAR(m.link_friction_angle * 180 / 3.141592653589793, 30, 1e-12);
    EXPECT_EQ(j["calibrated"].size(), 4u);
}

namespace {

/// A hydrostatic curve of three branches (K1, onset strain, K2, knee strain, K3; Pa) as a CSV in
/// MPa, compression positive, up to `last` volumetric strain.
fs::path write_hydrostatic_curve(const fs::path& path, double k1, double e1, double k2, double e2,
                                 double k3, double last) {
    std::ofstream f(path);
    f << "# a three-branch hydrostatic curve\neps_v,p_MPa\n";
    for (int i = 0; i <= 30; ++i) {
        const double e = last * i / 30;
        const double p = e <= e1   ? k1 * e
                         : e <= e2 ? k1 * e1 + k2 * (e - e1)
                                   : k1 * e1 + k2 * (e2 - e1) + k3 * (e - e2);
        f << e << "," << p / 1e6 << "\n";
    }
    return path;
}

} // namespace

TEST(CalibrateTool, AHydrostaticCurveSetsTheCompactionBranch) {
    const auto dir = test::scratch_dir();
    const auto curve =
        write_hydrostatic_curve(dir / "hydrostatic.csv", 12e9, 0.004, 3e9, 0.03, 10e9, 0.05);
    // A loose tolerance: the tool's plumbing, not the search (test_compaction.cpp), is tested.
    const auto run =
        calibrate_and_paste(dir, write_scene(dir),
                            {"--hydrostatic-curve", curve.string(), "--compaction-tolerance", "0.4",
                             "--hydrostatic-steps", "10000"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.material_text.find("# Measured: hydrostatic onset"), std::string::npos)
        << run.material_text;
    const auto& m = run.material;
    const auto& j = run.report;
    const auto& c = j["compaction"];
    EXPECT_DOUBLE_EQ(m.compaction_onset_strain,
                     c["result"]["compaction_onset_strain"].get<double>());
    EXPECT_DOUBLE_EQ(m.compaction_stiffness_ratio,
                     c["result"]["compaction_stiffness_ratio"].get<double>());
    EXPECT_DOUBLE_EQ(m.consolidation_strain, c["result"]["consolidation_strain"].get<double>());
    EXPECT_DOUBLE_EQ(m.consolidation_stiffness_ratio,
                     c["result"]["consolidation_stiffness_ratio"].get<double>());
    EXPECT_EQ(c["evaluations"].size(), c["runs"].get<std::size_t>());
    EXPECT_EQ(c["target_points"].get<int>(), 31);
    // The target's own fit recovers the branches it was written from.
    EXPECT_NEAR(c["target_fit"]["onset_pressure_pa"].get<double>(), 48e6, 0.5e6);
    for (const auto& [name, e] : c["feature_relative_errors"].items())
        EXPECT_LE(std::abs(e.get<double>()), 0.4) << name;
    EXPECT_EQ(j["calibrated"].size(), 4u);
    EXPECT_DOUBLE_EQ(m.micro_young_modulus, 18e9); // not calibrated: the scene's
}

TEST(CalibrateTool, AHydrostaticCurveTheLawCannotFollowIsOneLineWithStatus2) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir);
    const auto out = dir / "mortar.toml";
    const auto softening =
        write_hydrostatic_curve(dir / "softening.csv", 12e9, 0.004, -1e9, 0.03, 10e9, 0.05);
    const auto r = test::run_tool("calibrate", {scene.string(), "-o", out.string(),
                                                "--hydrostatic-curve", softening.string(), "-q"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("does not rise after its first knee"), std::string::npos) << r.err;
    std::ofstream(dir / "strain_only.csv") << "eps_v\n0\n0.01\n";
    const auto columns =
        test::run_tool("calibrate", {scene.string(), "-o", out.string(), "--hydrostatic-curve",
                                     (dir / "strain_only.csv").string(), "-q"});
    EXPECT_EQ(columns.exit_code, 2);
    EXPECT_EQ(std::count(columns.err.begin(), columns.err.end(), '\n'), 1) << columns.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST(CalibrateTool, ATriaxialLimitSetsTheLinkFrictionAngle) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir);
    // The tool's plumbing, not the search (test_friction.cpp), is tested: the scene's φ_i gives
    // about 99 MPa.
    const auto run = calibrate_and_paste(dir, scene,
                                         {"--triaxial-limit", "10MPa:95MPa", "--friction-tolerance",
                                          "0.1", "--triaxial-steps-per-strain", "2e6"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.material_text.find("# Measured: q_lim"), std::string::npos) << run.material_text;
    const auto& m = run.material;
    const auto& j = run.report;
    const auto& f = j["friction"];
    EXPECT_NEAR(m.link_friction_angle * 180 / 3.141592653589793,
                f["link_friction_angle_deg"].get<double>(), 1e-9);
    EXPECT_EQ(f["targets"][0]["confining_pressure_pa"].get<double>(), 10e6);
    EXPECT_EQ(f["targets"][0]["target_limit_deviator_pa"].get<double>(), 95e6);
    EXPECT_LE(std::abs(f["targets"][0]["relative_error"].get<double>()), 0.1);
    EXPECT_EQ(f["evaluations"].size(), f["runs"].get<std::size_t>());
    // One confinement: φ_c is the scene's.
    EXPECT_NEAR(m.contact_friction_angle * 180 / 3.141592653589793, 20, 1e-9);
    EXPECT_EQ(j["calibrated"], nlohmann::json::array({"link_friction_angle"}));
    const auto bad = test::run_tool("calibrate", {scene.string(), "-o", (dir / "x.toml").string(),
                                                  "--triaxial-limit", "10MPa-60MPa", "-q"});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_NE(bad.err.find("is not CONFINEMENT:DEVIATOR"), std::string::npos) << bad.err;
    // Below φ_i ≈ 20° this packing's limit deviator at 10 MPa stays near 83 MPa (φ_i no longer
    // sets it): 60 MPa is out of reach, said with the range the runs gave.
    const auto far = test::run_tool(
        "calibrate", {scene.string(), "-o", (dir / "x.toml").string(), "--triaxial-limit",
                      "10MPa:60MPa", "--triaxial-steps-per-strain", "2e6", "--threads", "1", "-q"});
    EXPECT_EQ(far.exit_code, 2);
    EXPECT_EQ(std::count(far.err.begin(), far.err.end(), '\n'), 1) << far.err;
    EXPECT_NE(far.err.find("is beyond what phi_i gives"), std::string::npos) << far.err;
    EXPECT_FALSE(fs::exists(dir / "x.toml"));
}

TEST(CalibrateTool, TheStrengthsAreCheckedAgainAtTheFrictionAnglesFound) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir);
    const std::vector<std::string> args{scene.string(),
                                        "-o",
                                        (dir / "mortar.toml").string(),
                                        "--report",
                                        (dir / "r.json").string(),
                                        "--threads",
                                        "1",
                                        "--compressive-strength",
                                        "20e6",
                                        "--tensile-strength",
                                        "6e6",
                                        "--strength-tolerance",
                                        "0.05",
                                        "--triaxial-limit",
                                        "10MPa:95MPa",
                                        "--friction-tolerance",
                                        "0.1",
                                        "--triaxial-steps-per-strain",
                                        "2e6"};
    const auto r = test::run_tool("calibrate", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto lines = [&](const std::string& what) {
        std::size_t n = 0;
        for (auto at = r.err.find(what); at != std::string::npos; at = r.err.find(what, at + 1))
            ++n;
        return n;
    };
    // Step 2, step 4, then a pair of runs at the angles step 4 found.
    EXPECT_EQ(lines("the strengths at these angles: sigma_c"), 1u) << r.err;
    EXPECT_LT(r.err.find("phi_i"), r.err.find("the strengths at these angles")) << r.err;
    std::ifstream in(dir / "r.json");
    const auto j = nlohmann::json::parse(in);
    const auto& s = j["strength"];
    const auto& evaluations = s["evaluations"];
    ASSERT_GE(evaluations.size(), 2u);
    const auto& check = evaluations.back();
    EXPECT_EQ(s["run_pairs_in_all_rounds"].get<std::size_t>(), evaluations.size());
    EXPECT_EQ(check["compressive_strength_pa"], s["compressive_strength_pa"]);
    EXPECT_EQ(check["cohesion_pa"], s["cohesion_pa"]);
    // The scene's φ_i already met the limit, so the check ran the material the strength step
    // ended with and gave its strengths to the last bit.
    EXPECT_EQ(j["friction"]["runs"].get<int>(), 1) << j["friction"].dump();
    EXPECT_EQ(check["compressive_strength_pa"],
              evaluations[evaluations.size() - 2]["compressive_strength_pa"]);
}

TEST(CalibrateTool, ATargetsFileGivesTheTargetsAndTheirSources) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "targets.toml") << R"(material = "test mortar"
[young_modulus]
value = 25e9
source = "assumption: a round value"
[poisson_ratio]
value = 0.18
source = "a handbook, p. 12"
)";
    const auto c =
        calibrate_and_paste(dir, write_scene(dir), {"--targets", (dir / "targets.toml").string()});
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const auto& t = c.report["targets"];
    EXPECT_EQ(t["material"], "test mortar");
    ASSERT_EQ(t["used"].size(), 2u);
    EXPECT_EQ(t["used"][1]["source"], "a handbook, p. 12");
    EXPECT_EQ(t["assumptions"].get<int>(), 1);
    EXPECT_LE(std::abs(c.report["elastic"]["poisson_ratio_error"].get<double>()), 0.01);
    EXPECT_NE(c.material_text.find("# Targets: "), std::string::npos) << c.material_text;
    EXPECT_NE(c.material_text.find("1 of those assumptions"), std::string::npos);

    std::ofstream(dir / "half.toml") << "[young_modulus]\nvalue = 25e9\nsource = \"x\"\n";
    const auto half =
        test::run_tool("calibrate", {write_scene(dir).string(), "-o", (dir / "x.toml").string(),
                                     "--targets", (dir / "half.toml").string(), "-q"});
    EXPECT_EQ(half.exit_code, 2);
    EXPECT_EQ(std::count(half.err.begin(), half.err.end(), '\n'), 1) << half.err;
    EXPECT_NE(half.err.find("need both young_modulus and poisson_ratio"), std::string::npos)
        << half.err;
    EXPECT_FALSE(fs::exists(dir / "x.toml"));
}

TEST(CalibrateTool, TheConcreteStrengthSetsTheItzFactorOfAnInterfaceTable) {
    const auto dir = test::scratch_dir();
    const auto plain = write_scene(dir);
    auto pk = dem::test::random_packing(500, 0.008, 3);
    dem::test::tag_aggregates(pk, 10, 0.0016, 11);
    packing::write_packing(dir / "concrete.h5", pk, "{}");
    std::string text = test::read_file(plain);
    text.replace(text.find("packing.h5"), 10, "concrete.h5");
    text.replace(text.find("[loading]"), 0,
                 "[materials.aggregate]\ndensity = 2650\nmicro_young_modulus = 36e9\n"
                 "shear_normal_stiffness_ratio = 0.2\ntensile_strength = 7e6\nsoftening = 2\n"
                 "cohesion = 20e6\nlink_friction_angle = 30\ncontact_friction_angle = 20\n"
                 "[interface]\ndegradation_factor = 1.5\n");
    std::ofstream(dir / "concrete.toml") << text;
    const auto out = dir / "interface.toml";
    const auto r = test::run_tool("calibrate", {(dir / "concrete.toml").string(), "-o",
                                                out.string(), "--concrete-compressive-strength",
                                                "22e6", "--strength-tolerance", "0.05", "--report",
                                                (dir / "r.json").string(), "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(dir / "r.json");
    const auto j = nlohmann::json::parse(in);
    const double f = j["interface"]["degradation_factor"].get<double>();
    EXPECT_LE(std::abs(j["interface"]["compressive_strength_relative_error"].get<double>()), 0.05);
    // The body pasted as the scene's [interface] gives the interface the mortar's T over f.
    std::string pasted = text;
    pasted.replace(pasted.find("degradation_factor = 1.5\n"), 25, test::read_file(out));
    const auto sf = dem::io::parse_scene(pasted, "pasted.toml", dir);
    EXPECT_NEAR(sf.scene.parameters.pair[2].tensile_strength, 3.5e6 / f, 1e-6);
    EXPECT_NE(f, 1.5);

    // With a triaxial limit, the interface's angles too, as lines of the body (a tolerance that
    // any limit meets: the search's first run at the mortar's angles matches).
    const auto angles = dir / "angles.toml";
    const auto fit = test::run_tool(
        "calibrate",
        {(dir / "concrete.toml").string(), "-o", angles.string(), "--concrete-compressive-strength",
         "22e6", "--strength-tolerance", "0.05", "--triaxial-limit", "10MPa:90MPa",
         "--friction-tolerance", "0.5", "--triaxial-strain-cap", "0.01", "--threads", "1", "-q"});
    ASSERT_EQ(fit.exit_code, 0) << fit.err;
    const std::string body = test::read_file(angles);
    EXPECT_NE(body.find("link_friction_angle = 30 "), std::string::npos) << body;
    EXPECT_NE(body.find("# Measured: q_lim "), std::string::npos) << body;
    std::string with_angles = text;
    with_angles.replace(with_angles.find("degradation_factor = 1.5\n"), 25, body);
    const auto sa = dem::io::parse_scene(with_angles, "pasted.toml", dir);
    EXPECT_NEAR(sa.scene.parameters.pair[2].link_friction_angle, 30 * 3.14159265358979 / 180, 1e-9);

    for (const auto& args : std::vector<std::vector<std::string>>{
             {(dir / "concrete.toml").string(), "--concrete-compressive-strength", "22e6",
              "--young-modulus", "25e9", "--poisson-ratio", "0.2"},
             {plain.string(), "--concrete-compressive-strength", "22e6"}}) {
        auto a = args;
        a.insert(a.end(), {"-o", (dir / "x.toml").string(), "-q"});
        const auto bad = test::run_tool("calibrate", a);
        EXPECT_EQ(bad.exit_code, 2) << bad.err;
        EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    }
    EXPECT_FALSE(fs::exists(dir / "x.toml"));
}

TEST(CalibrateTool, UnreachableTargetsAndBadScenesAreOneLineWithStatus2AndNoOutput) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir);
    const auto out = dir / "mortar.toml";
    const auto high =
        test::run_tool("calibrate", {scene.string(), "-o", out.string(), "--young-modulus", "25e9",
                                     "--poisson-ratio", "0.39", "-q"});
    EXPECT_EQ(high.exit_code, 2);
    EXPECT_EQ(std::count(high.err.begin(), high.err.end(), '\n'), 1) << high.err;
    EXPECT_NE(high.err.find("above what cohesive links give"), std::string::npos) << high.err;
    // With K_S/K_N about 0.12 (ν 0.18) the compressive strength of this packing stops
    // following C0 near 4 σ_t: a ratio of 6 is out of reach, whatever C0/T.
    const auto ratio =
        test::run_tool("calibrate", {scene.string(), "-o", out.string(), "--young-modulus", "25e9",
                                     "--poisson-ratio", "0.18", "--compressive-strength", "30e6",
                                     "--tensile-strength", "5e6", "--threads", "1", "-q"});
    EXPECT_EQ(ratio.exit_code, 2);
    EXPECT_EQ(std::count(ratio.err.begin(), ratio.err.end(), '\n'), 1) << ratio.err;
    EXPECT_NE(ratio.err.find("is beyond what this packing"), std::string::npos) << ratio.err;
    // On 500 spheres σ_c/σ_t jumps by 2-8 % near C0/T 0.86 as a few links change their failure
    // order; a tolerance of 0.5 % pins the target ratio between two C0/T closer than 1 %: a
    // packing too small for the tolerance. (Where the jumps fall moves with round-off: at the
    // default 2 % one engine change made the search land within tolerance.)
    const auto small =
        test::run_tool("calibrate", {scene.string(), "-o", out.string(), "--young-modulus", "25e9",
                                     "--poisson-ratio", "0.18", "--compressive-strength", "20e6",
                                     "--tensile-strength", "6e6", "--strength-tolerance", "0.005",
                                     "--threads", "1", "-q"});
    EXPECT_EQ(small.exit_code, 2);
    EXPECT_EQ(std::count(small.err.begin(), small.err.end(), '\n'), 1) << small.err;
    EXPECT_NE(small.err.find("too small for a strength tolerance"), std::string::npos) << small.err;
    std::ofstream(dir / "bad.toml") << "[packing]\nfile = \"packing.h5\"\n";
    const auto bad =
        test::run_tool("calibrate", {(dir / "bad.toml").string(), "-o", out.string(),
                                     "--young-modulus", "25e9", "--poisson-ratio", "0.2", "-q"});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}
