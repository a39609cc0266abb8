// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Step 2 of the paper's identification (§3.3): the link strengths T and C0 of one material, so
// that a homogeneous specimen of the packing has a target uniaxial compressive strength σ_c and
// tensile strength σ_t, its stiffnesses (step 1) and the other micro-parameters (ζ, φ_i, φ_c,
// C1, compaction) given.
// At fixed stiffnesses, scaling T and C0 together scales every link's failure force and so,
// nearly, the whole response to the peak: the ratio σ_c/σ_t depends on C0/T alone, and σ_t is
// proportional to T. So a bracketed root search on C0/T (Boost.Math bracket_and_solve_root,
// TOMS 748 once bracketed) matches σ_c/σ_t, each evaluation a uniaxial compression and a
// uniaxial tension run to their peaks with T rescaled to the latest σ_t, and a last rescaling of
// both strengths matches σ_t itself; runs confirm both within the tolerance. The strengths are
// the peaks extract-curves finds (smoothed, the walls' stress).
// A ratio no C0/T gives is refused, unless the compressive strength has priority: then, as the
// paper did for its rock (§4.2, a tensile strength of 40 MPa against the Brazilian test's 23),
// C0/T stays the scene's and T and C0 are scaled together to σ_c alone, σ_t being what follows.
#include "dem/loading/protocol.hpp"
#include "dem/scene.hpp"
#include "packing/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

enum class StrengthPriority { both, compressive };

struct StrengthTargets {
    double compressive_strength = 0; // σ_c, Pa
    double tensile_strength = 0;     // σ_t, Pa
    double tolerance = 0.02;         // relative, on each strength
    StrengthPriority priority = StrengthPriority::both;
    int max_evaluations = 10; // pairs of runs before giving up
    // Time steps per unit axial strain of the runs: 2000 per 2e-4 (the elastic runs take 5000;
    // the peaks move by less than the tolerance at half this rate, test_strength.cpp).
    double steps_per_strain = 1e7;
};

struct StrengthEvaluation {
    double tensile_link_strength = 0, cohesion = 0; // T, C0, Pa
    double compressive_strength = 0, tensile_strength = 0;
    bool compressive_peak_found = true; // else compressive_strength is a lower bound
    double wall_time_s = 0;
    dem::loading::RunGuards guards; // the worse of the pair's
};

struct StrengthCalibration {
    double tensile_link_strength = 0, cohesion = 0;        // found, Pa
    double compressive_strength = 0, tensile_strength = 0; // of the last pair of runs
    std::vector<StrengthEvaluation> evaluations;
    double wall_time_s = 0;
    // With the compressive strength's priority and σ_c/σ_t out of reach: σ_t is left over, and
    // these are the least and largest ratios the runs gave.
    bool tensile_left_over = false;
    double reachable_ratio_low = 0, reachable_ratio_high = 0;
};

/// The values of --strength-priority and of a targets file's strength_priority, both ways.
StrengthPriority strength_priority_from_name(const std::string& name);
const char* strength_priority_name(StrengthPriority priority);

/// One evaluation: a uniaxial compression and a uniaxial tension run to their peaks of `scene`'s
/// mortar material, made homogeneous, as it is (the two runs in parallel with two threads or
/// more). `young_modulus` (Pa) and the target strengths (the tension runs' `expected_tension`)
/// set how far the runs go. Throws std::runtime_error if a run shows no peak.
StrengthEvaluation measure_strengths(const dem::Scene& scene, const packing::Packing& packing,
                                     double young_modulus, const StrengthTargets& targets,
                                     double expected_tension);

/// Whether `e` meets the targets within their tolerance: σ_c, with its peak found, and σ_t
/// unless it is left over.
bool strengths_hold(const StrengthEvaluation& e, const StrengthTargets& targets,
                    bool tensile_left_over);

/// `scene`'s mortar material, made homogeneous, with its stiffnesses as they are: T and C0 are
/// searched, starting from the scene's. `young_modulus` (Pa), the specimen's, sets how far the
/// runs go (three times the strain of the target strength). Throws InputError for inconsistent
/// targets (σ_c ≤ σ_t) or, without the compressive strength's priority, a ratio σ_c/σ_t the
/// packing does not give for any C0/T, and
/// std::runtime_error if a run shows no peak or the search does not converge.
StrengthCalibration calibrate_strength(const dem::Scene& scene, const packing::Packing& packing,
                                       double young_modulus, const StrengthTargets& targets,
                                       const std::function<void(const std::string&)>& log = {});

} // namespace tomodem::calibrate
