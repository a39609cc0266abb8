// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Step 4 of the paper's identification (§3.3): the friction angles of one material, φ_i of its
// links and φ_c of its contacts, so that a homogeneous specimen of the packing has target limit
// deviators q_lim in triaxial tests at given confinements, its stiffnesses, strengths and
// compaction (steps 1-3) given. The limit deviator rises with either angle: φ_i sets how the
// links' shear strength C0 + σ_n tan φ_i grows with the confinement, φ_c the friction of the
// contacts that carry the load once links have broken, which dominates at high confinement. So
// φ_i is matched at the lowest confinement, φ_c at the highest, each by a bracketed root search
// (Boost.Math, TOMS 748) on its tangent, alternately until both hold. Each evaluation is a
// triaxial test to its limit state (the limit-state stop rule, found as extract-curves finds it).
// C1 is left as the scene gives it.
#include "dem/loading/protocol.hpp"
#include "dem/scene.hpp"
#include "packing/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

struct TriaxialTarget {
    double confining_pressure = 0; // σ_c, Pa
    double limit_deviator = 0;     // q at the limit state (peak or plateau), Pa
};

struct FrictionTargets {
    std::vector<TriaxialTarget> tests; // one: φ_i only; two or more: the lowest and highest
    double tolerance = 0.03;           // relative, on each matched q_lim
    int max_runs = 24;                 // triaxial runs before giving up, both angles together
    // Each run: its hydrostatic ramp lasts ramp_steps time steps, its axial loading runs at
    // steps_per_strain time steps per unit axial strain, up to strain_cap.
    std::int64_t ramp_steps = 5000;
    double steps_per_strain = 4e6;
    double strain_cap = 0.05;
    // Whose angles: the mortar's, on the scene made homogeneous, or the interface's, on the
    // concrete specimen as it is (paper §5.1).
    dem::model::PairType pair = dem::model::mortar_mortar;
};

struct TriaxialEvaluation {
    double link_friction_angle = 0, contact_friction_angle = 0; // rad
    double confining_pressure = 0, limit_deviator = 0;          // Pa
    std::string limit_kind; // peak or plateau; end_of_history: a lower bound (the cap)
    double limit_axial_strain = 0;
    double wall_time_s = 0;
    dem::loading::RunGuards guards;
};

struct FrictionCalibration {
    double link_friction_angle = 0, contact_friction_angle = 0; // found, rad
    std::vector<TriaxialEvaluation> evaluations;
    std::vector<double> limit_deviators; // of the last runs, per target in the order given
    double wall_time_s = 0;
};

/// `scene`'s mortar material, made homogeneous, or its interface on the concrete specimen
/// (targets.pair): φ_i (and φ_c with two targets or more) searched from the scene's. Throws
/// InputError for targets that are not positive or whose limit deviator no angle in [1°, 75°]
/// gives, and std::runtime_error if a run reaches its cap below the target or the search does not
/// match within max_runs.
FrictionCalibration calibrate_friction(const dem::Scene& scene, const packing::Packing& packing,
                                       const FrictionTargets& targets,
                                       const std::function<void(const std::string&)>& log = {});

} // namespace tomodem::calibrate
