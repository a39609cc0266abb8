// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/hentz.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>

namespace tomodem::calibrate {

ElasticMicro hentz_start(double young_modulus, double poisson_ratio) {
    constexpr double alpha = 2.5, beta = 2.0, gamma = 2.65;
    if (!(young_modulus > 0) || !std::isfinite(young_modulus))
        throw InputError(
            fmt::format("the target Young's modulus must be positive (got {} Pa)", young_modulus));
    if (!(poisson_ratio >= 0 && poisson_ratio < 1 / alpha))
        throw InputError(fmt::format(
            "the target Poisson's ratio {} is outside what a packing of cohesive links can give "
            "(0 to below {}: beyond, the shear stiffness would be negative)",
            poisson_ratio, 1 / alpha));
    const double nu = poisson_ratio;
    return {young_modulus * (1 + alpha) / (beta * (1 + nu) + gamma * (1 - alpha * nu)),
            (1 - alpha * nu) / (1 + nu)};
}

} // namespace tomodem::calibrate
