// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/interface.hpp"

#include "calibrate/measure.hpp"
#include "core/error.hpp"
#include "core/phase.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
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
    std::vector<double> seen;
    struct OutOfRange {};
    auto error_of = [&](const InterfaceEvaluation& e) {
        const double error = e.compressive_strength / target - 1;
        return std::abs(error) <= targets.tolerance ? 0.0 : std::log1p(error);
    };
    auto evaluate = [&](double f) {
        if (f < smallest_factor || f > largest_factor)
            throw OutOfRange{};
        // The search starts where the first run was made.
        for (const auto& e : out.evaluations)
            if (e.degradation_factor == f)
                return error_of(e);
        const auto run_start = std::chrono::steady_clock::now();
        if (static_cast<int>(out.evaluations.size()) >= targets.max_runs)
            throw std::runtime_error(fmt::format(
                "the ITZ factor did not match its target in {} runs", targets.max_runs));
        dem::Scene s = scene;
        itz.tensile_strength = mortar.tensile_strength / f;
        itz.cohesion = mortar.cohesion / f;
        s.parameters.pair[dem::model::interface] = itz;
        const auto peak = uniaxial_peak(s, packing, dem::loading::LoadingType::uniaxial_compression,
                                        3 * target / young_modulus, targets.steps_per_strain);
        InterfaceEvaluation e{f, peak.stress, peak.found, 0};
        e.wall_time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        out.evaluations.push_back(e);
        seen.push_back(e.compressive_strength);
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
        // The mortar or the aggregates set σ_c, no longer the interface.
        if (stalled_on_one_side(seen, target, targets.tolerance))
            throw OutOfRange{};
        return error_of(e);
    };
    try {
        const double f0 = std::clamp(f_t, smallest_factor, largest_factor);
        if (evaluate(f0) != 0) {
            std::uintmax_t iterations = static_cast<std::uintmax_t>(targets.max_runs);
            const auto bracket = boost::math::tools::bracket_and_solve_root(
                evaluate, f0, 1.5, false,
                [&](double a, double b) { return b - a < 0.1 * targets.tolerance * a; },
                iterations);
            if (std::abs(out.evaluations.back().compressive_strength / target - 1) >
                targets.tolerance)
                evaluate(0.5 * (bracket.first + bracket.second));
        }
    } catch (const OutOfRange&) {
        const auto [lo, hi] = std::minmax_element(seen.begin(), seen.end());
        throw InputError(fmt::format(
            "the concrete's target compressive strength {:.4g} MPa is beyond what an ITZ factor "
            "from {} to {} gives on this specimen: the runs gave {:.4g} to {:.4g} MPa",
            target / 1e6, smallest_factor, largest_factor, *lo / 1e6, *hi / 1e6));
    }
    out.degradation_factor = out.evaluations.back().degradation_factor;
    out.compressive_strength = out.evaluations.back().compressive_strength;
    out.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace tomodem::calibrate
