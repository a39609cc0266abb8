// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/friction.hpp"

#include "calibrate/measure.hpp"
#include "calibrate/search.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace tomodem::calibrate {

namespace {

// The angles searched: beyond them q_lim no longer follows the angle, or the law degenerates.
constexpr double smallest_angle = 1 * pi / 180, largest_angle = 75 * pi / 180;

/// Equal angles, but for the round-off of a search's atan(tan(a)).
bool same(double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::abs(b);
}

} // namespace

FrictionCalibration calibrate_friction(const dem::Scene& scene, const packing::Packing& packing,
                                       const FrictionTargets& targets,
                                       const std::function<void(const std::string&)>& log) {
    const auto start = std::chrono::steady_clock::now();
    if (targets.tests.empty())
        throw InputError("the friction step needs at least one triaxial target");
    for (const auto& t : targets.tests)
        if (!(t.confining_pressure > 0) || !(t.limit_deviator > 0))
            throw InputError(fmt::format("a triaxial target needs a positive confining pressure "
                                         "and limit deviator, not {} and {} Pa",
                                         t.confining_pressure, t.limit_deviator));
    auto by_confinement = targets.tests;
    std::sort(by_confinement.begin(), by_confinement.end(), [](const auto& a, const auto& b) {
        return a.confining_pressure < b.confining_pressure;
    });
    const TriaxialTarget low = by_confinement.front(), high = by_confinement.back();
    const bool two_angles = high.confining_pressure > low.confining_pressure;

    const bool interface = targets.pair == dem::model::interface;
    if (targets.pair == dem::model::aggregate_aggregate)
        throw InputError("the friction step fits the mortar's angles or the interface's");
    auto material = scene.parameters.pair[targets.pair];
    FrictionCalibration out;
    auto evaluate = [&](const TriaxialTarget& t) {
        if (static_cast<int>(out.evaluations.size()) >= targets.max_runs)
            throw std::runtime_error(fmt::format(
                "the friction calibration did not match its targets in {} runs", targets.max_runs));
        dem::Scene s = scene;
        if (interface)
            s.parameters.pair[dem::model::interface] = material;
        else
            s = homogeneous(scene, material);
        s.loading.type = dem::loading::LoadingType::triaxial;
        s.loading.confining_pressure = t.confining_pressure;
        const auto m = measure_triaxial(s, packing, targets.ramp_steps, targets.steps_per_strain,
                                        targets.strain_cap, curves::LimitStateOptions{});
        TriaxialEvaluation e;
        e.link_friction_angle = material.link_friction_angle;
        e.contact_friction_angle = material.contact_friction_angle;
        e.confining_pressure = t.confining_pressure;
        e.limit_deviator = m.states.limit.q;
        e.limit_kind = curves::limit_kind_name(m.states.limit_kind);
        e.limit_axial_strain = m.states.limit.eps_a;
        e.wall_time_s = m.wall_time_s;
        e.guards = m.summary.guards;
        out.evaluations.push_back(e);
        if (log)
            log(fmt::format(
                "run {}: phi_i {:.3f} deg, phi_c {:.3f} deg at {:.4g} MPa: q {:.5g} MPa "
                "({}, {:+.2f} %) at eps_a {:.4g}, {:.1f} s",
                out.evaluations.size(), radians_to_degrees(e.link_friction_angle),
                radians_to_degrees(e.contact_friction_angle), t.confining_pressure / 1e6,
                e.limit_deviator / 1e6, e.limit_kind,
                100 * (e.limit_deviator / t.limit_deviator - 1), e.limit_axial_strain,
                e.wall_time_s));
        if (!curves::limit_reached(m.states.limit_kind) && e.limit_deviator < t.limit_deviator)
            throw std::runtime_error(fmt::format(
                "the triaxial run at {:.4g} MPa reached its strain cap {:.3g} at q {:.5g} MPa, "
                "below the target {:.5g} MPa, without a limit state (raise the cap)",
                t.confining_pressure / 1e6, targets.strain_cap, e.limit_deviator / 1e6,
                t.limit_deviator / 1e6));
        return e.limit_deviator;
    };
    auto within = [&](double q, const TriaxialTarget& t) {
        return std::abs(q / t.limit_deviator - 1) <= targets.tolerance;
    };

    // The latest limit deviator at a target's confinement, run if there is none: a
    // search's first evaluation is the state it starts from.
    auto latest = [&](const TriaxialTarget& t) {
        for (auto e = out.evaluations.rbegin(); e != out.evaluations.rend(); ++e)
            if (e->confining_pressure == t.confining_pressure &&
                same(e->link_friction_angle, material.link_friction_angle) &&
                same(e->contact_friction_angle, material.contact_friction_angle))
                return e->limit_deviator;
        return evaluate(t);
    };
    // One angle's bracketed search on its tangent: q_lim rises with it. False when the target is
    // beyond what the angle gives, with why in `beyond`.
    std::string beyond;
    auto match = [&](double dem::model::InteractionMaterial::*angle, const TriaxialTarget& t,
                     double q_now) {
        if (within(q_now, t))
            return true;
        const bool link = angle == &dem::model::InteractionMaterial::link_friction_angle;
        const char* name = link ? "phi_i" : "phi_c";
        const auto run_angle = link ? &TriaxialEvaluation::link_friction_angle
                                    : &TriaxialEvaluation::contact_friction_angle;
        const auto search = bracketed_match(
            [&](double tangent) {
                material.*angle = std::atan(tangent);
                return latest(t);
            },
            std::tan(material.*angle), {std::tan(smallest_angle), std::tan(largest_angle)},
            t.limit_deviator, targets.tolerance, targets.max_runs);
        material.*angle = std::atan(search.x);
        using Outcome = BracketedMatch::Outcome;
        if (search.outcome == Outcome::matched)
            return true;
        if (search.outcome == Outcome::too_many_runs)
            throw std::runtime_error(fmt::format(
                "the friction calibration did not match its targets in {} runs", targets.max_runs));
        if (search.outcome == Outcome::jump) {
            // The limit kinds on each side, from the runs at those angles.
            auto kind = [&](double tangent) {
                for (const auto& e : out.evaluations)
                    if (e.confining_pressure == t.confining_pressure &&
                        same(e.*run_angle, std::atan(tangent)))
                        return e.limit_kind;
                return std::string("?");
            };
            throw InputError(fmt::format(
                "the target limit deviator {:.5g} MPa at {:.4g} MPa confinement lies where q_lim "
                "jumps: {} {:.3f} deg gives {:.5g} MPa ({}) and {:.3f} deg {:.5g} MPa ({}), so no "
                "angle gives it within {:.3g} % (docs/calibration.md, Step 4)",
                t.limit_deviator / 1e6, t.confining_pressure / 1e6, name,
                radians_to_degrees(std::atan(search.below_x)), search.below_measure / 1e6,
                kind(search.below_x), radians_to_degrees(std::atan(search.above_x)),
                search.above_measure / 1e6, kind(search.above_x), 100 * targets.tolerance));
        }
        double q_lo = q_now, q_hi = q_now, a_lo = material.*angle, a_hi = material.*angle;
        for (const auto& [tangent, q] : search.runs) {
            q_lo = std::min(q_lo, q), q_hi = std::max(q_hi, q);
            a_lo = std::min(a_lo, std::atan(tangent)), a_hi = std::max(a_hi, std::atan(tangent));
        }
        beyond = fmt::format(
            "the target limit deviator {:.5g} MPa at {:.4g} MPa confinement is beyond what "
            "{} gives on this packing with its other micro-parameters: the runs gave {:.5g} "
            "to {:.5g} MPa for {} from {:.3g} to {:.3g} degrees",
            t.limit_deviator / 1e6, t.confining_pressure / 1e6, name, q_lo / 1e6, q_hi / 1e6, name,
            radians_to_degrees(a_lo), radians_to_degrees(a_hi));
        return false;
    };

    using dem::model::InteractionMaterial;
    for (;;) {
        const bool low_matched = match(&InteractionMaterial::link_friction_angle, low, latest(low));
        if (!two_angles && !low_matched)
            throw InputError(beyond);
        if (!two_angles)
            break;
        const double contact_before = material.contact_friction_angle;
        if (!match(&InteractionMaterial::contact_friction_angle, high, latest(high)))
            throw InputError(beyond);
        // φ_c moves the low confinement's limit too: check it, and search again if it moved. A
        // low target φ_i alone could not reach (φ_c holding that limit up or down, as a rolling
        // resistance that lifts every limit makes it) is searched again once φ_c has moved.
        if (within(latest(low), low))
            break;
        if (!low_matched && same(material.contact_friction_angle, contact_before))
            throw InputError(fmt::format("{}; phi_c, matched at {:.4g} MPa, did not move it",
                                         beyond, high.confining_pressure / 1e6));
    }
    out.link_friction_angle = material.link_friction_angle;
    out.contact_friction_angle = material.contact_friction_angle;
    for (const auto& t : targets.tests)
        out.limit_deviators.push_back(latest(t));
    out.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace tomodem::calibrate
