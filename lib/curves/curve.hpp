// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Test curves in the geomechanics convention: compression positive, axial = the loading axis,
// transverse/lateral = the mean of the two other axes (a cube's lateral walls), and
//   eps_v = eps_a + 2 eps_t,   p = (sigma_a + 2 sigma_l) / 3,   q = sigma_a - sigma_l.
// SI inside (Pa, dimensionless strain); the CSV writer converts stresses to MPa.
#include "curves/history.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tomodem::curves {

struct Curve {
    std::vector<double> eps_a, eps_t, eps_v;
    std::vector<double> sigma_a, sigma_l, p, q; // Pa
    std::size_t size() const { return q.size(); }
};

/// Converts a tension-positive history to compression-positive curves, strains measured from
/// the first sample.
Curve to_compression_positive(const TestHistory& history);

/// The rows from `start` to `end` (excluded; the last row by default), strains shifted to
/// start at zero there (stresses unchanged).
Curve slice_from(const Curve& curve, std::size_t start, std::size_t end = SIZE_MAX);

/// Where the loading that defines the test begins: row 0 for uniaxial and hydrostatic tests
/// and paths (analysed stage by stage, path_stages.hpp);
/// for a triaxial test the last row before phase 1 when the result records /history/phase, else
/// the first row where the axial and lateral stresses both reach (1 - tolerance) x the
/// confining pressure, the end of the hydrostatic ramp. Throws InputError if there is none.
std::size_t axial_loading_start(const TestHistory& history, const Curve& curve, double tolerance);

/// Compression tests are +1, tension -1: the sign under which the test's stress grows.
inline double loading_sign(Loading loading) {
    return loading == Loading::uniaxial_tension ? -1.0 : 1.0;
}

} // namespace tomodem::curves
