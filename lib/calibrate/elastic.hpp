// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Step 1 of the paper's identification (§3.3): E_micro and K_S/K_N of one material, so that a
// homogeneous specimen of the packing has a target Young's modulus E and Poisson's ratio ν.
//  1. Start from the Hentz-type relations (hentz.hpp).
//  2. Solve on the packing's exact static response: ν of the link network depends on K_S/K_N
//     alone and E is proportional to E_micro, so a bracketed root search (TOMS 748, Boost.Math)
//     on K_S/K_N matches ν, each evaluation one sparse Cholesky solve of the network under
//     clamped compression (dem::static_uniaxial_response), and E_micro follows by proportion.
//  3. Correct on the test itself: a quasi-static uniaxial compression run (the scene's platens
//     and gauges, extract-curves' fit) measures E and ν. At a fixed number of steps E scales
//     exactly with E_micro, and ν's offset from the static response varies little with K_S/K_N,
//     so step 2 is solved again for targets shifted by the measured offsets, until a run
//     matches within the tolerances.
// The links are elastic and unbreakable in these runs (T = C0 = ∞, no compaction): the elastic
// constants of the model are those of its intact network.
#include "calibrate/hentz.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "packing/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

struct ElasticTargets {
    double young_modulus = 0; // Pa
    double poisson_ratio = 0;
    double young_tolerance = 0.01;   // relative
    double poisson_tolerance = 0.01; // absolute
    int max_runs = 5;                // quasi-static runs before giving up
    // Each run's ramp to `run_strain` lasts this many steps: about 400 wave transits on a
    // 1500-sphere specimen, where the run is within 1 % of the static solution.
    std::int64_t run_steps = 5000;
    double run_strain = 2e-4;
};

struct ElasticEvaluation {
    enum class Kind { static_solve, run } kind = Kind::static_solve;
    ElasticMicro micro;
    double young_modulus = 0, poisson_ratio = 0; // Pa, –
    double wall_time_s = 0;
};

struct ElasticCalibration {
    ElasticMicro start, result;
    double young_modulus = 0, poisson_ratio = 0; // measured by the last run
    double largest_poisson_ratio = 0;            // the static network's, at K_S/K_N = 0
    double smallest_poisson_ratio = 0;           // at K_S/K_N = largest_shear_ratio
    std::size_t static_solves = 0, runs = 0;
    std::vector<ElasticEvaluation> evaluations;
    double cohesive_radius_factor = 0, links_per_sphere = 0;
    double wall_time_s = 0;
};

/// The range of K_S/K_N searched: from normal springs alone to shear springs as stiff.
inline constexpr double largest_shear_ratio = 1.0;

/// `scene` gives the model (λ_coh), the numerics, the platens and the gauges; its mortar
/// material, made homogeneous, is the one calibrated (the result is a material for any phase).
/// Throws InputError for targets the packing cannot give (naming the range it gives), and
/// std::runtime_error if the runs do not match within max_runs. `log` gets one line per
/// evaluation.
ElasticCalibration calibrate_elastic(const dem::Scene& scene, const packing::Packing& packing,
                                     const ElasticTargets& targets,
                                     const std::function<void(const std::string&)>& log = {});

/// E (Pa) and ν of the exact static response of the packing's link network with the scene's
/// mortar stiffnesses, made homogeneous: an estimate of the specimen's elastic constants.
dem::ElasticConstants static_elastic_constants(const dem::Scene& scene,
                                               const packing::Packing& packing);

/// The material elastic and unbreakable, with `micro`'s stiffnesses.
dem::model::InteractionMaterial elastic_material(dem::model::InteractionMaterial m,
                                                 const ElasticMicro& micro);

} // namespace tomodem::calibrate
