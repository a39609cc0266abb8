// SPDX-License-Identifier: GPL-3.0-or-later
// The Hentz-type start (calibrate/hentz.hpp): its two relations read back to the E and ν they
// came from, K_S/K_N falls from 1 at ν = 0, and a ν that needs negative shear springs is refused.
#include "calibrate/hentz.hpp"
#include "core/error.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace tomodem;

TEST(HentzStart, ItsRelationsInvertToTheTargets) {
    const double alpha = 2.5, beta = 2.0, gamma = 2.65;
    double previous = 2;
    for (double nu : {0.0, 0.1, 0.2, 0.3, 0.39}) {
        const auto s = calibrate::hentz_start(30e9, nu);
        // K_S/K_N = (1 − α ν)/(1 + ν) read backwards.
        const double r = s.shear_normal_stiffness_ratio;
        EXPECT_NEAR((1 - r) / (alpha + r), nu, 1e-12);
        EXPECT_NEAR(s.micro_young_modulus * (beta * (1 + nu) + gamma * (1 - alpha * nu)) /
                        (1 + alpha),
                    30e9, 1e-3);
        EXPECT_LT(r, previous);
        previous = r;
    }
    EXPECT_DOUBLE_EQ(calibrate::hentz_start(30e9, 0).shear_normal_stiffness_ratio, 1.0);
}

TEST(HentzStart, RefusesWhatNoLinkNetworkGives) {
    EXPECT_THROW(calibrate::hentz_start(30e9, 0.4), InputError);
    EXPECT_THROW(calibrate::hentz_start(30e9, -0.1), InputError);
    EXPECT_THROW(calibrate::hentz_start(0, 0.2), InputError);
    EXPECT_THROW(calibrate::hentz_start(std::nan(""), 0.2), InputError);
}
