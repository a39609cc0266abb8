// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Synthetic dem-run results (docs/formats.md, "DEM result") whose curves have known elastic
// constants, peak, plateau, contractancy-dilatancy transition and residual strength, optionally
// with Gaussian noise, other units or an interrupted run.
//
// Deviatoric curve, x = axial strain from the start of the axial loading (compression
// positive), E the Young's modulus, Q the peak:
//   with a peak:  q = E x up to Q/2 at x1 = Q/2E, then a parabola reaching Q with zero slope at
//                 xp = 3Q/2E, then q = Q - (Q - Qres)(1 - exp(-((x - xp)/xs)^2));
//   plateau:      q = E x up to Q/2, then Q - Q/2 exp(-2E(x - x1)/Q);
//   hardening:    q = E x up to Q/2, then slope 0.3 E (no peak, no plateau).
// Transverse strain eps_t = -nu x - c (x - xd)^2 for x > xd, so eps_v = eps_a + 2 eps_t has its
// maximum (the transition) at xd + (1 - 2 nu)/(4c). A tension test flips every sign.
// Hydrostatic loading: p = K eps_v up to 60 MPa, then K/4 (pore collapse), then 2K above
// 200 MPa; a triaxial test first ramps to sigma_c this way.
#include "curves/history.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace tomodem::test {

enum class CurveShape { peak, plateau, hardening };

struct SyntheticTest {
    curves::Loading loading = curves::Loading::triaxial;
    double confining_pressure_pa = 50e6;
    double young_modulus_pa = 30e9;
    double poisson_ratio = 0.2;
    double bulk_modulus_pa = 15e9;
    double peak_q_pa = 150e6;
    CurveShape shape = CurveShape::peak;
    double residual_fraction = 0.5; // Qres / Q
    double dilatancy_onset = 0.5;   // xd / xp
    double transition = 0.9;        // x_transition / xp
    double final_strain = 3.0;      // last axial strain / xp
    /// A burst of link failures: q lowered by this fraction of the peak between dip_from and
    /// dip_to (/ xp), then back on the curve.
    double dip_depth = 0, dip_from = 0, dip_to = 0;
    double hydrostatic_max_pa = 400e6; // hydrostatic tests
    int axial_axis = 2;
    std::size_t ramp_samples = 60, loading_samples = 1200;
    double stress_noise_pa = 0, strain_noise = 0;
    std::uint64_t seed = 1;
    std::string status = "completed", stop_reason = "target axial strain reached";
    /// Units written for stress_walls and strain (values converted accordingly).
    std::string stress_unit = "Pa", strain_unit = "1", internal_stress_unit = "Pa";
    /// stress_internal = internal_scale x stress_walls.
    double internal_scale = 1.0;
    /// Version 2 writes the curve as /history/strain_gauges and platen_scale times it as
    /// /history/strain_platens (the platens also measure the wall penetration); version 1 writes
    /// it as /history/strain.
    int format_version = 2;
    double platen_scale = 1.0;
    /// Also write /history/phase (0 ramp, 1 axial loading), as dem-run does.
    bool write_phase = false;
    /// Stop after this fraction of the samples (an interrupted run), 1 = all.
    double keep_fraction = 1.0;
};

/// A uniaxial compression test of a 30 MPa concrete.
inline SyntheticTest uniaxial_compression() {
    SyntheticTest s;
    s.loading = curves::Loading::uniaxial_compression;
    s.confining_pressure_pa = 0;
    s.peak_q_pa = 30e6;
    return s;
}

/// What the curve should give, strains from the start of the axial loading.
struct SyntheticTruth {
    double peak_eps_a = 0, peak_q = 0;
    double transition_eps_a = 0, transition_eps_v = 0;
    double residual_q = 0;
    double plateau_onset_eps_a = 0, plateau_q = 0;
    std::size_t loading_start_row = 0;
};

SyntheticTruth expected(const SyntheticTest& spec);

/// Writes the result file; returns the same as expected(spec).
SyntheticTruth write_synthetic_result(const std::filesystem::path& path, const SyntheticTest& spec);

} // namespace tomodem::test
