// SPDX-License-Identifier: GPL-3.0-or-later
// extract-curves on stress-strain CSVs from other codes or a press: the same limit states as
// for the dem-run result they came from.
#include "synthetic_result.hpp"
#include "test_support.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace tomodem;
using tomodem::test::SyntheticTest;
namespace fs = std::filesystem;

namespace {

nlohmann::json limits_of(const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in)["tests"][0];
}

} // namespace

TEST(ExtractCurvesCsvHistory, ItsOwnCurveCsvGivesBackTheLimitStatesOfTheResult) {
    const auto dir = test::scratch_dir();
    SyntheticTest triaxial;
    triaxial.write_phase = true;
    triaxial.loading_samples = 400;
    for (const auto& spec : {test::uniaxial_compression(), triaxial}) {
        test::write_synthetic_result(dir / "r.h5", spec);
        auto r = test::run_tool("extract-curves",
                                {(dir / "r.h5").string(), "-o", (dir / "curves.csv").string(),
                                 "--limits", (dir / "from_result.json").string(), "-q"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        r = test::run_tool("extract-curves",
                           {(dir / "curves.csv").string(), "--limits",
                            (dir / "from_csv.json").string(), "--input-format", "csv", "-q"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto a = limits_of(dir / "from_result.json");
        const auto b = limits_of(dir / "from_csv.json");
        EXPECT_EQ(b["loading"], a["loading"]);
        EXPECT_EQ(b["loading_start_row"], a["loading_start_row"]);
        EXPECT_EQ(b["limit"]["kind"], a["limit"]["kind"]);
        EXPECT_EQ(b["limit"]["row"], a["limit"]["row"]);
        // The curve CSV keeps 9 significant digits.
        for (const char* key : {"q_MPa", "eps_a", "eps_v"})
            EXPECT_NEAR(b["limit"][key].get<double>(), a["limit"][key].get<double>(),
                        1e-6 * std::abs(a["limit"][key].get<double>()))
                << key;
        EXPECT_NEAR(b["elastic"]["young_modulus_GPa"].get<double>(),
                    a["elastic"]["young_modulus_GPa"].get<double>(),
                    1e-6 * a["elastic"]["young_modulus_GPa"].get<double>());
    }
}

TEST(ExtractCurvesCsvHistory, BadCsvAndInternalStressAreClearErrors) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "press.csv") << "eps_a,eps_t,sigma_a_MPa,sigma_l_MPa\n0,0,0,0\n";
    auto r = test::run_tool("extract-curves",
                            {(dir / "press.csv").string(), "--limits", (dir / "l.json").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("no '# loading: ...' line"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "l.json"));
    std::ofstream(dir / "press.csv") << "# loading: uniaxial_compression\n"
                                        "eps_a,eps_t,sigma_a_MPa,sigma_l_MPa\n0,0,0,0\n";
    r = test::run_tool("extract-curves", {(dir / "press.csv").string(), "--limits",
                                          (dir / "l.json").string(), "--stress", "internal"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("a CSV history has one stress"), std::string::npos) << r.err;
}
