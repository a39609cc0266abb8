// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One evaluation of a calibration: a scene run in process on a packing (dem::prepare and its
// loading protocol) and its history analysed as extract-curves analyses a result (curves/), so
// a calibration matches what a user of the pipeline measures: the walls' stress against the
// gauges' strain.
#include "curves/limit_states.hpp"
#include "dem/scene.hpp"
#include "packing/packing.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

struct Measurement {
    curves::TestHistory history;
    curves::LimitStates states;
    dem::loading::RunSummary summary;
    double time_step_s = 0;
    double wall_time_s = 0;
};

/// `scene` with `m` for every interaction type: the homogeneous specimen a calibration runs.
dem::Scene homogeneous(dem::Scene scene, const dem::model::InteractionMaterial& m);

/// Runs a uniaxial loading of `scene` whose axial strain rate makes its stop strain last
/// `steps_to_stop` time steps (quasi-static when they are many wave transits), and finds its
/// limit states with `options`. Throws InputError for a scene whose loading is not uniaxial.
Measurement measure_uniaxial(dem::Scene scene, const packing::Packing& packing,
                             std::int64_t steps_to_stop, const curves::LimitStateOptions& options);

struct UniaxialPeak {
    double stress = 0; // Pa: the peak, or the largest stress of a run without one
    bool found = false;
    dem::loading::RunGuards guards;
};

/// The strength of `scene` in a uniaxial loading of `type` to `stop_strain` at
/// `steps_per_strain` time steps per unit strain, stopped 10 % past its peak (tension between
/// clamped platens): the peak extract-curves finds.
UniaxialPeak uniaxial_peak(dem::Scene scene, const packing::Packing& packing,
                           dem::loading::LoadingType type, double stop_strain,
                           double steps_per_strain);

/// Runs a hydrostatic ramp of `scene` to its confining pressure in `steps_to_target` time steps
/// and finds its states (bulk modulus, maximum pressure) with `options`. Throws InputError for a
/// scene whose loading is not hydrostatic.
Measurement measure_hydrostatic(dem::Scene scene, const packing::Packing& packing,
                                std::int64_t steps_to_target,
                                const curves::LimitStateOptions& options);

/// Runs a triaxial test of `scene` at its confining pressure: the hydrostatic ramp in
/// `ramp_steps` time steps, then the axial loading at `steps_per_strain` time steps per unit
/// strain until its limit state or `strain_cap` (the limit-state stop rule), sampled about 1000
/// times to the cap, and finds its limit states with `options`.
Measurement measure_triaxial(dem::Scene scene, const packing::Packing& packing,
                             std::int64_t ramp_steps, double steps_per_strain, double strain_cap,
                             const curves::LimitStateOptions& options);

/// Each of dem-run's numerical guards at the worse of `a` and `b`.
dem::loading::RunGuards worst_guards(const dem::loading::RunGuards& a,
                                     const dem::loading::RunGuards& b);

/// A warning if any of a step's runs broke one of dem-run's numerical guards (docs/model.md,
/// "Numerical guards"): a figure the step matched may then depend on the loading rate. Says how
/// many runs did, the worst of each guard, and the option that slows the runs down.
std::optional<std::string> guards_warning(const std::string& step,
                                          const std::vector<dem::loading::RunGuards>& runs,
                                          const std::string& slower_option);

template <class Evaluation>
std::optional<std::string> guards_warning(const std::string& step,
                                          const std::vector<Evaluation>& evaluations,
                                          const std::string& slower_option) {
    std::vector<dem::loading::RunGuards> runs;
    for (const auto& e : evaluations)
        runs.push_back(e.guards);
    return guards_warning(step, runs, slower_option);
}

} // namespace tomodem::calibrate
