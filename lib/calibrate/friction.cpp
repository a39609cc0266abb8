// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/friction.hpp"

#include "calibrate/measure.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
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

    auto material = scene.parameters.pair[dem::model::mortar_mortar];
    FrictionCalibration out;
    auto evaluate = [&](const TriaxialTarget& t) {
        if (static_cast<int>(out.evaluations.size()) >= targets.max_runs)
            throw std::runtime_error(fmt::format(
                "the friction calibration did not match its targets in {} runs", targets.max_runs));
        dem::Scene s = homogeneous(scene, material);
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
    // One angle's bracketed search on its tangent: q_lim rises with it.
    struct OutOfRange {};
    auto match = [&](double dem::model::InteractionMaterial::*angle, const TriaxialTarget& t,
                     double q_now) {
        if (within(q_now, t))
            return;
        std::vector<double> seen{q_now};
        auto error = [&](double tangent) {
            const double a = std::atan(tangent);
            if (a < smallest_angle || a > largest_angle)
                throw OutOfRange{};
            material.*angle = a;
            const double q = latest(t);
            seen.push_back(q);
            if (stalled_on_one_side(seen, t.limit_deviator, targets.tolerance))
                throw OutOfRange{};
            return within(q, t) ? 0.0 : std::log(q / t.limit_deviator);
        };
        const double start_angle = material.*angle;
        std::uintmax_t iterations = static_cast<std::uintmax_t>(targets.max_runs);
        try {
            const auto bracket = boost::math::tools::bracket_and_solve_root(
                error, std::tan(material.*angle), 1.3, true,
                [&](double a, double b) { return b - a < 0.1 * targets.tolerance * a; },
                iterations);
            // The search ends on a root evaluation, or on a bracket narrower than a tenth of the
            // tolerance across which q_lim jumps: its middle is then the answer.
            if (!within(out.evaluations.back().limit_deviator, t))
                error(0.5 * (bracket.first + bracket.second));
        } catch (const OutOfRange&) {
            const auto [lo, hi] = std::minmax_element(seen.begin(), seen.end());
            throw InputError(fmt::format(
                "the target limit deviator {:.5g} MPa at {:.4g} MPa confinement is beyond what "
                "{} gives on this packing with its other micro-parameters: the runs gave {:.5g} "
                "to {:.5g} MPa for {} from {:.3g} to {:.3g} degrees",
                t.limit_deviator / 1e6, t.confining_pressure / 1e6,
                angle == &dem::model::InteractionMaterial::link_friction_angle ? "phi_i" : "phi_c",
                *lo / 1e6, *hi / 1e6,
                angle == &dem::model::InteractionMaterial::link_friction_angle ? "phi_i" : "phi_c",
                radians_to_degrees(std::min(material.*angle, start_angle)),
                radians_to_degrees(std::max(material.*angle, start_angle))));
        }
    };

    for (;;) {
        match(&dem::model::InteractionMaterial::link_friction_angle, low, latest(low));
        if (!two_angles)
            break;
        match(&dem::model::InteractionMaterial::contact_friction_angle, high, latest(high));
        // φ_c moves the low confinement's limit too: check it, and search again if it moved.
        if (within(latest(low), low))
            break;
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
