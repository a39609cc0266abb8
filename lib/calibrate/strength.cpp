// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/strength.hpp"

#include "calibrate/measure.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <future>
#include <omp.h>
#include <vector>

namespace tomodem::calibrate {

namespace {

using dem::loading::LoadingType;

// The search range of C0/T: beyond it the compressive strength no longer follows C0 (links
// fail in tension or friction first).
constexpr double smallest_cohesion_ratio = 0.25, largest_cohesion_ratio = 64;

/// The search ran out of evaluations. When two of them closer than twice the tolerance in C0/T
/// straddle the target ratio, σ_c/σ_t jumps there (a few links' failure order changes): the
/// packing is too small for the tolerance.
[[noreturn]] void throw_not_converged(std::vector<StrengthEvaluation> e,
                                      const StrengthTargets& targets) {
    auto k = [](const StrengthEvaluation& v) { return v.cohesion / v.tensile_link_strength; };
    auto r = [](const StrengthEvaluation& v) {
        return v.compressive_strength / v.tensile_strength;
    };
    std::sort(e.begin(), e.end(), [&](const auto& a, const auto& b) { return k(a) < k(b); });
    const double target = targets.compressive_strength / targets.tensile_strength;
    for (std::size_t i = 1; i < e.size(); ++i)
        if (k(e[i]) < (1 + 2 * targets.tolerance) * k(e[i - 1]) &&
            (r(e[i - 1]) - target) * (r(e[i]) - target) < 0)
            throw InputError(fmt::format(
                "the packing is too small for a strength tolerance of {:.3g} %: sigma_c/sigma_t "
                "jumps from {:.4g} to {:.4g} between C0/T = {:.4g} and {:.4g}, across the target "
                "{:.4g} (use more spheres or a looser tolerance)",
                100 * targets.tolerance, r(e[i - 1]), r(e[i]), k(e[i - 1]), k(e[i]), target));
    throw std::runtime_error(
        fmt::format("the strength calibration did not match its targets in {} pairs of runs",
                    targets.max_evaluations));
}

} // namespace

StrengthPriority strength_priority_from_name(const std::string& name) {
    if (name == "both")
        return StrengthPriority::both;
    if (name == "compressive")
        return StrengthPriority::compressive;
    throw InputError("strength priority '" + name + "' is not 'both' or 'compressive'");
}

const char* strength_priority_name(StrengthPriority priority) {
    return priority == StrengthPriority::both ? "both" : "compressive";
}

namespace {

// The runs end at this multiple of the strain of the target strength at the specimen's E.
constexpr double strain_cap = 3;

} // namespace

StrengthEvaluation measure_strengths(const dem::Scene& scene, const packing::Packing& packing,
                                     double young_modulus, const StrengthTargets& targets,
                                     double expected_tension) {
    using dem::loading::LoadingType;
    const auto& material = scene.parameters.pair[dem::model::mortar_mortar];
    const double t = material.tensile_strength, c0 = material.cohesion;
    const double sc = targets.compressive_strength, st = targets.tensile_strength;
    const dem::Scene s = homogeneous(scene, material);
    StrengthEvaluation e;
    e.tensile_link_strength = t;
    e.cohesion = c0;
    const auto pair_start = std::chrono::steady_clock::now();
    const auto run = [&](LoadingType type, double strength, int threads) {
        omp_set_num_threads(threads);
        try {
            return uniaxial_peak(s, packing, type, strain_cap * strength / young_modulus,
                                 targets.steps_per_strain);
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& x) {
            throw std::runtime_error(
                fmt::format("the {} run of T {:.4g} MPa, C0 {:.4g} MPa: {}",
                            type == LoadingType::uniaxial_tension ? "tension" : "compression",
                            t / 1e6, c0 / 1e6, x.what()));
        }
    };
    // The two runs are independent: with two threads or more each takes half of them, so on two
    // cores the pair costs one run and gives what the runs give one after the other on one
    // thread.
    const int threads = omp_get_max_threads();
    struct RestoreThreads {
        int count;
        ~RestoreThreads() { omp_set_num_threads(count); }
    } restore{threads};
    UniaxialPeak compression, tension;
    if (threads >= 2) {
        auto pulled = std::async(std::launch::async, run, LoadingType::uniaxial_tension,
                                 expected_tension, threads / 2);
        compression = run(LoadingType::uniaxial_compression, sc, threads - threads / 2);
        tension = pulled.get();
    } else {
        compression = run(LoadingType::uniaxial_compression, sc, threads);
        tension = run(LoadingType::uniaxial_tension, expected_tension, threads);
    }
    e.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - pair_start).count();
    if (!tension.found)
        throw std::runtime_error(fmt::format("the tension run of T {:.4g} MPa, C0 {:.4g} MPa "
                                             "reached no peak within {:.3g} axial strain",
                                             t / 1e6, c0 / 1e6,
                                             strain_cap * expected_tension / young_modulus));
    e.compressive_strength = compression.stress;
    e.tensile_strength = tension.stress;
    // Without a peak the compressive strength is a lower bound: it still tells the search the
    // ratio is too high once that bound is.
    if (!compression.found && compression.stress / tension.stress < sc / st)
        throw std::runtime_error(fmt::format(
            "the compression run of T {:.4g} MPa, C0 {:.4g} MPa reached no peak within {:.3g} "
            "axial strain, below the target ratio{}",
            t / 1e6, c0 / 1e6, strain_cap * sc / young_modulus,
            std::isfinite(material.compaction_onset_strain)
                ? fmt::format(" (the compaction branch from {:.3g} strain may cap it)",
                              material.compaction_onset_strain)
                : ""));
    e.compressive_peak_found = compression.found;
    e.guards = worst_guards(compression.guards, tension.guards);
    return e;
}

bool strengths_hold(const StrengthEvaluation& e, const StrengthTargets& targets,
                    bool tensile_left_over) {
    return e.compressive_peak_found &&
           std::abs(e.compressive_strength / targets.compressive_strength - 1) <=
               targets.tolerance &&
           (tensile_left_over ||
            std::abs(e.tensile_strength / targets.tensile_strength - 1) <= targets.tolerance);
}

StrengthCalibration calibrate_strength(const dem::Scene& scene, const packing::Packing& packing,
                                       double young_modulus, const StrengthTargets& targets,
                                       const std::function<void(const std::string&)>& log) {
    const auto start = std::chrono::steady_clock::now();
    const double sc = targets.compressive_strength, st = targets.tensile_strength;
    if (!(st > 0) || !(sc > st))
        throw InputError(fmt::format("the target compressive strength ({} Pa) must exceed the "
                                     "tensile strength ({} Pa), both positive",
                                     sc, st));
    const auto& base = scene.parameters.pair[dem::model::mortar_mortar];
    if (!std::isfinite(base.tensile_strength) || !std::isfinite(base.cohesion))
        throw InputError("the scene's mortar needs finite tensile_strength and cohesion to start "
                         "the strength search from");
    StrengthCalibration out;
    // The tensile strength the tension runs expect: the target's, or what σ_c leaves over.
    double expected_tension = st;
    auto evaluate = [&](double t, double c0) {
        dem::Scene s = scene;
        s.parameters.pair[dem::model::mortar_mortar].tensile_strength = t;
        s.parameters.pair[dem::model::mortar_mortar].cohesion = c0;
        const auto e = measure_strengths(s, packing, young_modulus, targets, expected_tension);
        out.evaluations.push_back(e);
        if (log)
            log(fmt::format("evaluation {}: T {:.4g} MPa, C0 {:.4g} MPa: sigma_c {:.4g} MPa "
                            "({:+.2f} %), sigma_t {:.4g} MPa ({:+.2f} %), {:.1f} s",
                            out.evaluations.size(), t / 1e6, c0 / 1e6, e.compressive_strength / 1e6,
                            100 * (e.compressive_strength / sc - 1), e.tensile_strength / 1e6,
                            100 * (e.tensile_strength / st - 1), e.wall_time_s));
        if (static_cast<int>(out.evaluations.size()) > targets.max_evaluations)
            throw_not_converged(out.evaluations, targets);
        return e;
    };
    auto within = [&](const StrengthEvaluation& e) { return strengths_hold(e, targets, false); };

    auto finish = [&](const StrengthEvaluation& last) {
        out.tensile_link_strength = last.tensile_link_strength;
        out.cohesion = last.cohesion;
        out.compressive_strength = last.compressive_strength;
        out.tensile_strength = last.tensile_strength;
        out.wall_time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return out;
    };

    // T follows σ_t from the latest run, so each evaluation of the ratio starts near the target.
    double t = base.tensile_strength;
    struct OutOfRange {};
    auto ratio_error = [&](double c_over_t) {
        if (c_over_t < smallest_cohesion_ratio || c_over_t > largest_cohesion_ratio)
            throw OutOfRange{};
        const auto e = evaluate(t, t * c_over_t);
        t *= st / e.tensile_strength;
        // Within the tolerance counts as the root: the search ends there.
        if (within(e))
            return 0.0;
        return std::log(e.compressive_strength / e.tensile_strength / (sc / st));
    };
    const double start_ratio = base.cohesion / base.tensile_strength;
    if (ratio_error(start_ratio) == 0)
        return finish(out.evaluations.back());
    std::uintmax_t iterations = static_cast<std::uintmax_t>(targets.max_evaluations);
    std::pair<double, double> bracket;
    try {
        // C0/T is positive and σ_c/σ_t rises with it: the bracket grows by factors of 2.
        bracket = boost::math::tools::bracket_and_solve_root(
            ratio_error, start_ratio, 2.0, true,
            [&](double a, double b) { return b - a < 0.5 * targets.tolerance * a; }, iterations);
    } catch (const OutOfRange&) {
        double r_min = INFINITY, r_max = 0;
        for (const auto& e : out.evaluations) {
            r_min = std::min(r_min, e.compressive_strength / e.tensile_strength);
            r_max = std::max(r_max, e.compressive_strength / e.tensile_strength);
        }
        if (targets.priority == StrengthPriority::both)
            throw InputError(fmt::format(
                "the target ratio sigma_c/sigma_t = {:.3g} is beyond what this packing and its "
                "other micro-parameters give for C0/T from {} to {}: the runs gave {:.3g} to "
                "{:.3g} (K_S/K_N, set by nu, moves the reachable range most; or give the "
                "compressive strength priority, as the paper did for its rock)",
                sc / st, smallest_cohesion_ratio, largest_cohesion_ratio, r_min, r_max));
        out.tensile_left_over = true;
        out.reachable_ratio_low = r_min;
        out.reachable_ratio_high = r_max;
        expected_tension = sc / r_min;
        // C0/T hardly moves the ratio here, so it stays the scene's rather than an end of the
        // range, which would make the links' shear strength extreme under confinement.
        auto matched = [&](const StrengthEvaluation& e) {
            return strengths_hold(e, targets, true);
        };
        StrengthEvaluation last = out.evaluations.front();
        while (!matched(last)) {
            const double scaled = last.tensile_link_strength * sc / last.compressive_strength;
            last = evaluate(scaled, scaled * start_ratio);
        }
        return finish(last);
    }
    const double c_over_t = 0.5 * (bracket.first + bracket.second);
    // The last evaluation may be the root itself; else confirm the ratio found with T rescaled.
    StrengthEvaluation last = out.evaluations.back();
    while (!within(last)) {
        last = evaluate(t, t * c_over_t);
        t *= st / last.tensile_strength;
    }
    return finish(last);
}

} // namespace tomodem::calibrate
