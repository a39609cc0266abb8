// SPDX-License-Identifier: GPL-3.0-or-later
// extract-curves on a loading path that dem-run ran on a small packing: a hydrostatic ramp past
// the onset of compaction and an unload, a triaxial compression, its unload and a reload past
// the peak. The curves carry the stage index and the stages' kinds and ends, the limit states
// analyse each stage (the hydrostatic unload is stiffer than the loading's secant and leaves a
// residual volumetric strain; the reload has a peak), the stages table and the figures take the
// path, and the summary refuses it in one line.
#include "packing/packing.hpp"
#include "test_packings.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

const char* scene = R"([packing]
file = "packing.h5"
[materials.mortar]
density = 2250
micro_young_modulus = 18e9
shear_normal_stiffness_ratio = 0.2
compaction_onset_strain = 2e-4
consolidation_strain = 0.03
compaction_stiffness_ratio = 0.2
consolidation_stiffness_ratio = 4
tensile_strength = 3.5e6
softening = 2
cohesion = 10e6
link_friction_angle = 30
contact_friction_angle = 20
[loading]
type = "path"
[[loading.stage]]
kind = "hydrostatic"
mean_stress = 30e6
stress_rate = 5e10
[[loading.stage]]
kind = "hydrostatic"
mean_stress = 1e6
stress_rate = 5e10
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = 20.0
stop_deviator = 20e6
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = 20.0
unload = true
stop_deviator = 0.5e6
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = 20.0
stop_axial_strain = 1e-2
stop_post_peak_stress_fraction = 0.8
[output]
history_interval = 10
)";

/// The path's result, run once for every test of this file.
const fs::path& path_result() {
    static const fs::path result = [] {
        const auto dir = test::scratch_dir();
        packing::write_packing(dir / "packing.h5", dem::test::jittered_fcc(3, 1e-3, 0.2, 0.25, 1),
                               "{}");
        std::ofstream(dir / "scene.toml") << scene;
        const auto r = test::run_tool("dem-run", {(dir / "scene.toml").string(), "-o",
                                                  (dir / "result.h5").string(), "--threads", "1"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return dir / "result.h5";
    }();
    return result;
}

std::string header_of(const std::string& csv) {
    std::istringstream in(csv);
    std::string line;
    while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    }
    return line;
}

} // namespace

TEST(ExtractCurvesPath, EachStageIsAnalysed) {
    const auto dir = test::scratch_dir();
    const auto r = test::run_tool(
        "extract-curves", {path_result().string(), "-o", (dir / "c.csv").string(), "--limits",
                           (dir / "l.json").string(), "--stages", (dir / "s.csv").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;

    const auto limits = nlohmann::json::parse(test::read_file(dir / "l.json"));
    const auto& t = limits["tests"][0];
    EXPECT_EQ(t["loading"], "path");
    EXPECT_TRUE(t["elastic"].is_null());
    const auto& s = t["stages"];
    ASSERT_EQ(s.size(), 5u) << s.dump(1);
    const char* kinds[] = {"hydrostatic", "hydrostatic", "triaxial_compression",
                           "triaxial_compression", "triaxial_compression"};
    const char* ramps[] = {"loading", "unloading", "loading", "unloading", "loading"};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(s[i]["index"], i);
        EXPECT_EQ(s[i]["kind"], kinds[i]) << i;
        EXPECT_EQ(s[i]["ramp"], ramps[i]) << i;
        EXPECT_EQ(s[i]["unload"], i == 3) << i;
        EXPECT_FALSE(s[i]["elastic"].is_null()) << s[i].dump(1);
        if (i > 0) {
            EXPECT_EQ(s[i]["first_row"].get<std::size_t>(),
                      s[i - 1]["last_row"].get<std::size_t>() + 1);
        }
    }
    for (std::size_t i : {0, 1})
        EXPECT_EQ(s[i]["end_reason"].get<std::string>().rfind("pressure_reached", 0), 0u) << i;
    for (std::size_t i : {2, 3})
        EXPECT_EQ(s[i]["end_reason"], "deviator") << i;
    EXPECT_EQ(s[4]["end_reason"], "post_peak_stress_fraction");
    EXPECT_NEAR(s[0]["end"]["p_MPa"].get<double>(), 30, 0.3);
    EXPECT_NEAR(s[1]["end"]["p_MPa"].get<double>(), 1, 0.05);
    // Compaction is irreversible: the unload is stiffer than the loading's secant from rest to
    // the top of the ramp, and leaves a good part of the volumetric strain.
    const auto& top = s[0]["end"];
    const double secant_gpa = top["p_MPa"].get<double>() / top["eps_v"].get<double>() / 1e3;
    const double unload_gpa = s[1]["elastic"]["bulk_modulus_GPa"].get<double>();
    EXPECT_GT(unload_gpa, 2 * secant_gpa) << unload_gpa << " against " << secant_gpa;
    EXPECT_GT(s[1]["residual_eps_v"].get<double>(), 0.25 * top["eps_v"].get<double>())
        << s[1].dump(1);
    EXPECT_NEAR(s[1]["residual_eps_v_at_p_MPa"].get<double>(), 1, 0.05);
    for (std::size_t i : {2, 3, 4}) {
        const double nu = s[i]["elastic"]["poisson_ratio"].get<double>();
        EXPECT_GT(s[i]["elastic"]["young_modulus_GPa"].get<double>(), 0) << i;
        EXPECT_TRUE(nu > 0 && nu < 0.5) << i << ": " << nu;
    }
    // The reload ended past its peak: its limit state is a peak within the stage.
    ASSERT_FALSE(s[4]["limit"].is_null()) << s[4].dump(1);
    EXPECT_EQ(s[4]["limit"]["kind"], "peak");
    EXPECT_GT(s[4]["limit"]["row"].get<std::size_t>(), s[4]["first_row"].get<std::size_t>());
    EXPECT_LT(s[4]["limit"]["row"].get<std::size_t>(), s[4]["last_row"].get<std::size_t>());
    for (std::size_t i : {0, 1, 2, 3})
        EXPECT_TRUE(s[i]["limit"].is_null()) << i;

    // The curves: the stage index of every row, the kinds and ends of the result.
    const std::string csv = test::read_file(dir / "c.csv");
    EXPECT_NE(csv.find("\n# stage_kinds: hydrostatic; hydrostatic; triaxial_compression; "
                       "triaxial_compression (unload); triaxial_compression\n"),
              std::string::npos)
        << csv.substr(0, 2000);
    EXPECT_NE(csv.find("\n# stage_ends: pressure_reached"), std::string::npos);
    std::istringstream in(csv);
    std::string line;
    std::vector<std::size_t> rows_of(5, 0);
    while (std::getline(in, line))
        if (!line.empty() && line[0] != '#' && line.rfind("step", 0) != 0) {
            const auto first = line.find(','), second = line.find(',', first + 1);
            rows_of.at(std::stoul(line.substr(second + 1))) += 1;
        }
    for (std::size_t i = 0; i < 5; ++i)
        EXPECT_EQ(rows_of[i],
                  s[i]["last_row"].get<std::size_t>() + 1 - s[i]["first_row"].get<std::size_t>())
            << i;

    // The stages table: one row per stage, the columns docs/formats.md names.
    const std::string stages = test::read_file(dir / "s.csv");
    const std::string doc = test::read_file(test::source_dir() / "docs" / "formats.md");
    const auto lead = doc.find("**Stages**");
    ASSERT_NE(lead, std::string::npos);
    const std::string para = doc.substr(lead, doc.find("\n\n", lead) - lead);
    std::string documented;
    for (auto p = para.find('`'); p != std::string::npos; p = para.find('`', p + 1)) {
        const auto q = para.find('`', p + 1);
        const std::string name = para.substr(p + 1, q - p - 1);
        if (name != "--stages FILE" && name != "nan")
            documented += (documented.empty() ? "" : ",") + name;
        p = q;
    }
    EXPECT_EQ(header_of(stages), documented);
    // So is every key of a stage in the limit states.
    for (const auto& stage : {s[1], s[4]})
        for (const auto& item : stage.items())
            EXPECT_NE(doc.find("`" + item.key() + "`"), std::string::npos) << item.key();
    EXPECT_NE(stages.find(",3,triaxial_compression,yes,unloading,deviator,"), std::string::npos)
        << stages;
}

TEST(ExtractCurvesPath, FiguresTakeThePathAndTheSummaryRefusesIt) {
    const auto dir = test::scratch_dir();
    const auto r = test::run_tool("extract-curves",
                                  {path_result().string(), "--stress-paths", (dir / "qp").string(),
                                   "--plot", (dir / "fig").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(test::read_file(dir / "qp.png").substr(1, 3), "PNG");
    EXPECT_EQ(test::read_file(dir / "fig.png").substr(1, 3), "PNG");
    // The q-p figure marks the peak of the reload.
    EXPECT_NE(test::read_file(dir / "qp.gnu").find("$limits"), std::string::npos);

    const auto e = test::run_tool("extract-curves",
                                  {path_result().string(), "--summary", (dir / "sum.csv").string(),
                                   "--limits", (dir / "l.json").string()});
    EXPECT_EQ(e.exit_code, 2);
    EXPECT_NE(e.err.find("is a loading path: --summary"), std::string::npos) << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
    EXPECT_FALSE(fs::exists(dir / "sum.csv"));
    EXPECT_FALSE(fs::exists(dir / "l.json"));
}
