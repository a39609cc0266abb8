// calibrate as a user runs it: a material file that a scene takes as its [materials.mortar]
// and that carries the targets, the measured values and its provenance; a report of every
// evaluation; unreachable targets and bad scenes refused in one line with status 2 and no output.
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

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace

TEST(CalibrateTool, WritesAMaterialFileAScenePastesIn) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir);
    const auto r =
        test::run_tool("calibrate", {scene.string(), "-o", (dir / "mortar.toml").string(),
                                     "--young-modulus", "25e9", "--poisson-ratio", "0.18",
                                     "--report", (dir / "r.json").string(), "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string material = slurp(dir / "mortar.toml");
    EXPECT_NE(material.find("# provenance: {"), std::string::npos);
    EXPECT_NE(material.find("cohesive_radius_factor = 1.5"), std::string::npos) << material;
    const auto sf = dem::io::parse_scene("[materials.mortar]\n" + material +
                                             "[loading]\ntype = \"uniaxial_compression\"\n"
                                             "axial_strain_rate = 1\n[stop]\naxial_strain = 0.01\n",
                                         "pasted.toml", dir);
    const auto& m = sf.scene.parameters.pair[0];
    std::ifstream in(dir / "r.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_DOUBLE_EQ(m.micro_young_modulus, j["micro_young_modulus_pa"].get<double>());
    EXPECT_DOUBLE_EQ(m.shear_normal_stiffness_ratio,
                     j["shear_normal_stiffness_ratio"].get<double>());
    // What was not calibrated is the scene's.
    EXPECT_DOUBLE_EQ(m.tensile_strength, 3.5e6);
    EXPECT_DOUBLE_EQ(m.cohesion, 10e6);
    EXPECT_LE(std::abs(j["young_modulus_relative_error"].get<double>()), 0.01);
    EXPECT_LE(std::abs(j["poisson_ratio_error"].get<double>()), 0.01);
    EXPECT_GE(j["runs"].get<int>(), 1);
    // The two ends of the static range, then a static solve and a run per iteration.
    EXPECT_EQ(j["evaluations"].size(), 2 + 2 * j["runs"].get<std::size_t>());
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
