// SPDX-License-Identifier: GPL-3.0-or-later
// A step whose runs broke one of dem-run's numerical guards says so (calibrate/measure.hpp):
// what it matched may depend on the loading rate.
#include "calibrate/measure.hpp"

#include <gtest/gtest.h>

namespace tomodem::calibrate {
namespace {

dem::loading::RunGuards guards(double confinement, double unbalanced) {
    dem::loading::RunGuards g;
    g.confinement_error = confinement;
    g.unbalanced_force_ratio = unbalanced;
    return g;
}

TEST(GuardsWarning, NamesHowManyRunsBrokeAGuardAndTheWorstOfEach) {
    EXPECT_FALSE(guards_warning("the friction angles", {guards(0.005, 0.02), guards(0, 0.049)},
                                "--triaxial-steps-per-strain"));
    const auto w = guards_warning("the friction angles",
                                  {guards(0.005, 0.02), guards(0.064, 0.03), guards(0.002, 0.084)},
                                  "--triaxial-steps-per-strain");
    ASSERT_TRUE(w);
    EXPECT_NE(w->find("2 of the 3 runs of the friction angles"), std::string::npos) << *w;
    EXPECT_NE(w->find("--triaxial-steps-per-strain"), std::string::npos) << *w;
    // The worst of each guard, from different runs.
    EXPECT_NE(w->find("by 6.40 %"), std::string::npos) << *w;
    EXPECT_NE(w->find("reached 0.084"), std::string::npos) << *w;
}

TEST(GuardsWarning, TheWorstOfTwoRunsIsEachGuardsLarger) {
    const auto w = worst_guards(guards(0.01, 0.2), guards(0.03, 0.1));
    EXPECT_EQ(w.confinement_error, 0.03);
    EXPECT_EQ(w.unbalanced_force_ratio, 0.2);
}

} // namespace
} // namespace tomodem::calibrate
