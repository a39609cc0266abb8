// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Step 3 of the paper's identification (§3.3): the compaction branch of one material's links,
// ε_el, K_N2/K_N, ε_cons and K_N3/K_N (eqs. 2-4), so that a homogeneous specimen of the packing
// follows a target hydrostatic curve, mean stress p against volumetric strain ε_v.
// Both curves, the target's and each run's, are summarised by the same continuous fit of three
// straight branches through the origin: elastic (slope K1), compaction (K2) from the onset
// pressure p1, consolidated (K3) from the consolidation strain ε_v2. Under an isotropic
// deformation every link's strain is ε_v/3 and the bulk modulus is proportional to K_N, so each
// micro-parameter governs one feature: ε_el the onset p1, K_N2/K_N the slope K2, ε_cons the
// knee ε_v2, K_N3/K_N the slope K3. The search starts from those affine relations and corrects
// each parameter by the ratio of its feature's target to the run's, one run per correction,
// until every feature is within the tolerance. The elastic slope K1 is step 1's (E and ν); the
// report gives its mismatch with the target's, which no compaction parameter can change.
#include "dem/loading/protocol.hpp"
#include "dem/scene.hpp"
#include "packing/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

/// The continuous three-branch fit of a hydrostatic curve (compression positive, SI).
struct ThreeBranchFit {
    double bulk_modulus = 0;                                     // K1, Pa
    double onset_strain = 0, onset_pressure = 0;                 // first knee: ε_v1, p1 (Pa)
    double compaction_modulus = 0;                               // K2, Pa
    double consolidation_strain = 0, consolidation_pressure = 0; // second knee: ε_v2, p2 (Pa)
    double consolidated_modulus = 0;                             // K3, Pa
    double rms_misfit_pa = 0;                                    // of the fit to the points
};

/// Least-squares fit of p = K1 min(ε, ε1) + K2 clamp(ε − ε1, 0, ε2 − ε1) + K3 max(ε − ε2, 0)
/// to the points, with the knees ε1 < ε2 searched on a grid and every branch holding at least
/// two points. Throws InputError when there are fewer than six points or the strains do not
/// increase.
ThreeBranchFit fit_three_branches(const std::vector<double>& volumetric_strain,
                                  const std::vector<double>& mean_stress_pa);

struct CompactionTargets {
    // The loading branch of the target curve, compression positive: ε_v and p (Pa), from the
    // origin up to the largest pressure.
    std::vector<double> volumetric_strain, mean_stress;
    double tolerance = 0.03; // relative, on each of p1, K2, ε_v2, K3
    int max_runs = 8;
    // Time steps of the ramp to the largest target pressure (a target curve made at twice as
    // many is matched with parameters within 4 % of those that made it, test_compaction.cpp).
    std::int64_t ramp_steps = 20000;
};

struct CompactionParameters {
    double compaction_onset_strain = 0;       // ε_el
    double compaction_stiffness_ratio = 0;    // K_N2/K_N
    double consolidation_strain = 0;          // ε_cons
    double consolidation_stiffness_ratio = 0; // K_N3/K_N
};

struct CompactionEvaluation {
    CompactionParameters micro;
    ThreeBranchFit fit;
    double curve_strain_error = 0; // RMS of ε_v at the target pressures, over the target's largest
    std::int64_t links_broken = 0;
    double wall_time_s = 0;
    dem::loading::RunGuards guards;
};

struct CompactionCalibration {
    CompactionParameters start, result;
    ThreeBranchFit target, achieved;
    double curve_strain_error = 0; // of the last run
    std::vector<CompactionEvaluation> evaluations;
    double wall_time_s = 0;
};

/// The relative errors of `achieved` against `target` on the four matched features (p1, K2,
/// ε_v2, K3), in that order.
std::vector<double> compaction_feature_errors(const ThreeBranchFit& target,
                                              const ThreeBranchFit& achieved);

/// A line saying that the calibrated K_N3/K_N is below 1, against the paper's K_N3 > K_N (eq. 4),
/// because the target's consolidated slope is below its elastic one; empty otherwise. It matters
/// beyond the hydrostatic test: the consolidated stiffness sets the limit deviator at high
/// confinement (docs/calibration.md, "What sets the limit at high confinement").
std::string consolidation_below_elastic(const CompactionCalibration& c);

/// `scene`'s mortar material, made homogeneous, with its stiffnesses and strengths as they are.
/// Throws InputError for a target curve that is not three branches the law can follow (a knee
/// that softens, K2 < 0, or no stiffening, K3 ≤ K2), and std::runtime_error if the runs do not
/// match within max_runs. `log` gets one line per run.
CompactionCalibration calibrate_compaction(const dem::Scene& scene, const packing::Packing& packing,
                                           const CompactionTargets& targets,
                                           const std::function<void(const std::string&)>& log = {});

} // namespace tomodem::calibrate
