// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Small numerical tools for noisy test curves: least-squares lines, a quadratic
// Savitzky-Golay smoother and a noise estimate. Samples are assumed equally spaced in time,
// which dem-run's fixed recording interval guarantees.
#include <cstddef>
#include <vector>

namespace tomodem::curves {

struct LinearFit {
    double slope = 0, intercept = 0;
    double r2 = 0; // coefficient of determination, 1 for collinear points
    std::size_t points = 0;
};

/// Least-squares line y = slope x + intercept through the points at `rows`; throws
/// std::invalid_argument for fewer than two distinct x.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<std::size_t>& rows);

/// Quadratic Savitzky-Golay smoothing over `window` samples (odd, >= 3; 1 returns y). Near the
/// ends the quadratic fitted to the first or last `window` samples is evaluated, so the curve
/// is not flattened there. Requires y.size() >= window.
std::vector<double> savitzky_golay(const std::vector<double>& y, std::size_t window);

/// Standard deviation of white noise on a smooth signal, from the median absolute second
/// difference (robust to curvature, peaks and a few jumps).
double noise_level(const std::vector<double>& y);

} // namespace tomodem::curves
