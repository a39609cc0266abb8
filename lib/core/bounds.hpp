// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A range of admissible values for a parameter, with the words a message or a document uses
// for it ("in [0, 1)", "> 0").
#include <cmath>
#include <string>

namespace tomodem {

struct Bounds {
    double low = -INFINITY, high = INFINITY;
    bool low_open = false, high_open = false;
    /// Whether +∞ is admissible (for strengths and strains, "never").
    bool infinite_allowed = false;

    static constexpr Bounds positive(bool infinite = false) {
        return {0, INFINITY, true, true, infinite};
    }
    static constexpr Bounds non_negative(bool infinite = false) {
        return {0, INFINITY, false, true, infinite};
    }
    static constexpr Bounds at_least(double x) { return {x, INFINITY, false, true, false}; }
    static constexpr Bounds between(double a, double b, bool a_open, bool b_open) {
        return {a, b, a_open, b_open, false};
    }

    bool contains(double x) const {
        if (std::isinf(x) && x > 0)
            return infinite_allowed;
        if (!std::isfinite(x))
            return false;
        return (low_open ? x > low : x >= low) && (high_open ? x < high : x <= high);
    }

    /// "in [0, 1)", "> 0", ">= 1", with `scale` dividing the limits (for units shown otherwise).
    std::string text(double scale = 1) const;
};

} // namespace tomodem
