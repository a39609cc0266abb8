// SPDX-License-Identifier: GPL-3.0-or-later
// Targets files (calibrate/targets_file.hpp): the shipped R30A7 mortar file names a source for
// every target and its hydrostatic curve is one the compaction step can follow; bad files are
// refused naming their line.
#include "calibrate/compaction.hpp"
#include "calibrate/targets_file.hpp"
#include "core/error.hpp"
#include "curves/curve_csv.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

std::string refusal(const std::string& text) {
    const auto path = test::scratch_dir() / "t.toml";
    std::ofstream(path) << text;
    try {
        calibrate::read_targets_file(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "accepted";
}

} // namespace

TEST(TargetsFile, TheShippedMortarTargetsAreSourcedAndTheirCurveIsFollowable) {
    const auto path = test::source_dir() / "pipelines" / "targets" / "r30a7-mortar.toml";
    const auto f = calibrate::read_targets_file(path);
    EXPECT_EQ(f.material, "R30A7 mortar");
    for (const auto* v :
         {&f.young_modulus, &f.poisson_ratio, &f.compressive_strength, &f.tensile_strength}) {
        ASSERT_TRUE(v->has_value());
        EXPECT_FALSE((*v)->source.empty());
    }
    EXPECT_TRUE(calibrate::is_assumption(f.young_modulus->source));
    ASSERT_EQ(f.triaxial_limits.size(), 2u);
    EXPECT_EQ(f.strength_priority, "compressive");
    EXPECT_FALSE(f.strength_priority_source.empty());
    ASSERT_TRUE(f.hydrostatic_curve.has_value());
    EXPECT_EQ(f.hydrostatic_curve->parent_path(), path.parent_path()); // relative to the file
    const auto curve = curves::read_reference_csv(*f.hydrostatic_curve);
    const auto fit = calibrate::fit_three_branches(curve.eps_v, curve.p);
    EXPECT_GT(fit.compaction_modulus, 0);
    EXPECT_GT(fit.consolidated_modulus, fit.compaction_modulus);
    EXPECT_NEAR(fit.onset_pressure, 54.6e6, 1e6);
}

TEST(TargetsFile, ABadFileIsRefusedNamingItsLine) {
    EXPECT_NE(refusal("[young_modulus]\nvalue = 25e9\n")
                  .find(":1: 'young_modulus' needs a "
                        "'source'"),
              std::string::npos);
    EXPECT_NE(refusal("[young_modulus]\nvalue = 25e9\nsource = \"x\"\nunit = \"Pa\"\n")
                  .find(":4: unknown key 'young_modulus.unit'"),
              std::string::npos);
    EXPECT_NE(refusal("material = \"m\"\nyoungs_modulus = 3\n").find(":2: unknown key"),
              std::string::npos);
    EXPECT_NE(refusal("[poisson_ratio]\nvalue = 0.7\nsource = \"x\"\n")
                  .find(":2: 'poisson_ratio.value' must be a number from 0 to 0.5"),
              std::string::npos);
    EXPECT_NE(refusal("[[triaxial_limit]]\nconfining_pressure = 5e7\nlimit_deviator = 1e8\n"
                      "source = \"\"\n")
                  .find("'triaxial_limit[1].source' must be a non-empty string"),
              std::string::npos);
    EXPECT_NE(refusal("[young_modulus\n").find("t.toml:1:"), std::string::npos);
    EXPECT_NE(refusal("[strength_priority]\nvalue = \"tensile\"\nsource = \"x\"\n")
                  .find(":1: 'strength_priority.value' must be \"both\" or \"compressive\""),
              std::string::npos);
}
