// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The interface step of the identification (paper §5): the ITZ degradation factor f, which divides
// the mortar's T and C0 at interfaces (mortar–aggregate, and two different aggregates), so that
// the concrete specimen — its mortar and aggregate materials as calibrated, the interface's
// stiffnesses by eq. 5 — has a target uniaxial compressive strength. σ_c falls as f rises, so
// a bracketed root search on f (Boost.Math, TOMS 748) matches it, each evaluation a uniaxial
// compression to its peak, as extract-curves finds it.
#include "dem/loading/protocol.hpp"
#include "dem/scene.hpp"
#include "packing/packing.hpp"

#include <functional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

struct InterfaceTargets {
    double compressive_strength = 0; // the concrete's σ_c, Pa
    double tolerance = 0.02;         // relative
    int max_runs = 12;
    double steps_per_strain = 1e7; // time steps per unit axial strain, as the strength step's
};

struct InterfaceEvaluation {
    double degradation_factor = 0, compressive_strength = 0; // –, Pa
    bool peak_found = true; // else compressive_strength is a lower bound
    double wall_time_s = 0;
    dem::loading::RunGuards guards;
};

struct InterfaceCalibration {
    double degradation_factor = 0, compressive_strength = 0; // found, and its run's σ_c
    std::vector<InterfaceEvaluation> evaluations;
    double wall_time_s = 0;
};

/// `scene`'s materials as they are, its interface's T and C0 those of the mortar divided by the
/// factor searched from the scene's; `young_modulus` (Pa) sets how far the runs go (three times
/// the strain of the target). Throws InputError for a packing without interfaces, a scene that
/// sets the interface's T or C0 itself, or a strength no factor from 1 to 100 gives, and
/// std::runtime_error if the search does not match within max_runs.
InterfaceCalibration calibrate_interface(const dem::Scene& scene, const packing::Packing& packing,
                                         double young_modulus, const InterfaceTargets& targets,
                                         const std::function<void(const std::string&)>& log = {});

} // namespace tomodem::calibrate
