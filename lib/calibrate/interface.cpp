// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/interface.hpp"

#include "calibrate/measure.hpp"
#include "calibrate/search.hpp"
#include "core/error.hpp"
#include "core/phase.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::calibrate {

namespace {

// An interface weaker than the mortar, up to one that hardly holds.
constexpr double smallest_factor = 1, largest_factor = 100;

} // namespace

InterfaceCalibration calibrate_interface(const dem::Scene& scene, const packing::Packing& packing,
                                         double young_modulus, const InterfaceTargets& targets,
                                         const std::function<void(const std::string&)>& log) {
    const auto start = std::chrono::steady_clock::now();
    const double target = targets.compressive_strength;
    if (!(target > 0))
        throw InputError("the concrete's target compressive strength must be positive");
    if (std::none_of(packing.phase.begin(), packing.phase.end(),
                     [](std::uint8_t p) { return p == Phase::aggregate; }))
        throw InputError("the packing has no aggregate spheres, so no interface: the ITZ factor "
                         "needs a tagged concrete specimen (tag-phases)");
    const auto& mortar = scene.parameters.pair[dem::model::mortar_mortar];
    auto itz = scene.parameters.pair[dem::model::interface];
    const double f_t = mortar.tensile_strength / itz.tensile_strength,
                 f_c = mortar.cohesion / itz.cohesion;
    if (!std::isfinite(f_t) || !std::isfinite(f_c) || std::abs(f_t - f_c) > 1e-9 * f_t)
        throw InputError("the scene's [interface] sets its own tensile_strength or cohesion, or "
                         "the mortar's are not finite: the degradation factor does not set them");

    InterfaceCalibration out;
    auto run = [&](double f) {
        const auto run_start = std::chrono::steady_clock::now();
        if (static_cast<int>(out.evaluations.size()) >= targets.max_runs)
            throw std::runtime_error(fmt::format(
                "the ITZ factor did not match its target in {} runs", targets.max_runs));
        dem::Scene s = scene;
        dem::model::apply_degradation_factor(itz, mortar, f);
        s.parameters.pair[dem::model::interface] = itz;
        const auto peak = uniaxial_peak(s, packing, dem::loading::LoadingType::uniaxial_compression,
                                        3 * target / young_modulus, targets.steps_per_strain);
        InterfaceEvaluation e{f, peak.stress, peak.found, 0, peak.guards};
        e.wall_time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        out.evaluations.push_back(e);
        if (log)
            log(fmt::format("run {}: ITZ factor {:.4g}: sigma_c {:.4g} MPa ({:+.2f} %{}), {:.1f} s",
                            out.evaluations.size(), f, e.compressive_strength / 1e6,
                            100 * (e.compressive_strength / target - 1),
                            e.peak_found ? "" : ", no peak: a lower bound", e.wall_time_s));
        if (!e.peak_found && e.compressive_strength < target)
            throw std::runtime_error(fmt::format(
                "the concrete's compression run at ITZ factor {:.4g} reached no peak within {:.3g} "
                "axial strain, below the target",
                f, 3 * target / young_modulus));
        return e.compressive_strength;
    };
    // σ_c falls as the factor rises; when it stalls, the mortar or the aggregates set it, no
    // longer the interface.
    const auto search = bracketed_match(run, std::clamp(f_t, smallest_factor, largest_factor),
                                        {smallest_factor, largest_factor, false, 1.5}, target,
                                        targets.tolerance, targets.max_runs);
    using Outcome = BracketedMatch::Outcome;
    if (search.outcome == Outcome::too_many_runs)
        throw std::runtime_error(
            fmt::format("the ITZ factor did not match its target in {} runs", targets.max_runs));
    if (search.outcome == Outcome::jump)
        throw InputError(fmt::format(
            "the concrete's target compressive strength {:.4g} MPa lies where sigma_c jumps: an "
            "ITZ factor of {:.4g} gives {:.4g} MPa and {:.4g} gives {:.4g} MPa, so no factor gives "
            "it within {:.3g} %",
            target / 1e6, search.above_x, search.above_measure / 1e6, search.below_x,
            search.below_measure / 1e6, 100 * targets.tolerance));
    if (search.outcome == Outcome::out_of_reach) {
        const auto [lo, hi] = std::minmax_element(
            out.evaluations.begin(), out.evaluations.end(), [](const auto& a, const auto& b) {
                return a.compressive_strength < b.compressive_strength;
            });
        throw InputError(fmt::format(
            "the concrete's target compressive strength {:.4g} MPa is beyond what an ITZ factor "
            "from {} to {} gives on this specimen: the runs gave {:.4g} to {:.4g} MPa",
            target / 1e6, smallest_factor, largest_factor, lo->compressive_strength / 1e6,
            hi->compressive_strength / 1e6));
    }
    const auto found =
        std::find_if(out.evaluations.begin(), out.evaluations.end(),
                     [&](const auto& e) { return e.degradation_factor == search.x; });
    out.degradation_factor = found->degradation_factor;
    out.compressive_strength = found->compressive_strength;
    out.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace tomodem::calibrate
