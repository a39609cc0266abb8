// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/findings.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace tomodem::curves {

const char* verdict_name(Verdict v) {
    switch (v) {
    case Verdict::holds:
        return "holds";
    case Verdict::fails:
        return "does not hold";
    case Verdict::undecided:
        return "undecided";
    }
    return "?";
}

namespace {

std::string confinement(const LimitStates& s) {
    return fmt::format("{:.4g} MPa", s.confining_pressure_pa / 1e6);
}

/// A quantity of the limit state rises with the confinement: each step up is confirmed when the
/// lower test reached its limit state (a lower bound may hide a larger value), each step down
/// when the higher one did.
Verdict rises(const std::vector<const LimitStates*>& tests, double StatePoint::*field) {
    Verdict v = Verdict::holds;
    for (std::size_t i = 0; i + 1 < tests.size(); ++i) {
        const auto &a = *tests[i], &b = *tests[i + 1];
        if (b.limit.*field > a.limit.*field) {
            if (!limit_reached(a.limit_kind))
                v = Verdict::undecided;
        } else if (limit_reached(b.limit_kind)) {
            return Verdict::fails;
        } else {
            v = Verdict::undecided;
        }
    }
    return v;
}

std::string listing(const std::vector<const LimitStates*>& tests, double StatePoint::*field,
                    double scale, const char* unit) {
    std::string s;
    for (const auto* t : tests)
        s += fmt::format("{}{:.4g}{} at {}{}", s.empty() ? "" : ", ", t->limit.*field / scale, unit,
                         confinement(*t), limit_reached(t->limit_kind) ? "" : " (lower bound)");
    return s;
}

} // namespace

std::vector<Finding> confinement_findings(const std::vector<const LimitStates*>& all) {
    std::vector<const LimitStates*> tests;
    for (const auto* s : all)
        if (s->loading == Loading::uniaxial_compression || s->loading == Loading::triaxial)
            tests.push_back(s);
    std::stable_sort(tests.begin(), tests.end(), [](const auto* a, const auto* b) {
        return a->confining_pressure_pa < b->confining_pressure_pa;
    });
    if (tests.size() < 2 ||
        tests.front()->confining_pressure_pa == tests.back()->confining_pressure_pa)
        return {};
    std::vector<Finding> out;
    const auto add = [&](std::string id, Verdict v, std::string what) {
        out.push_back({std::move(id), v, fmt::format("{}: {}", std::move(what), verdict_name(v))});
    };

    add("strength_rises", rises(tests, &StatePoint::q),
        "the strength rises with the confinement (q at the limit state " +
            listing(tests, &StatePoint::q, 1e6, " MPa") + ")");

    // A softening peak at the lowest confinements, a plateau from some confinement on.
    std::string kinds;
    bool any_bound = false, ordered = true, seen_plateau = false, any_peak = false;
    for (const auto* t : tests) {
        kinds += fmt::format("{}{} at {}", kinds.empty() ? "" : ", ",
                             limit_kind_name(t->limit_kind), confinement(*t));
        any_bound = any_bound || !limit_reached(t->limit_kind);
        if (t->limit_kind == LimitKind::plateau)
            seen_plateau = true;
        else if (t->limit_kind == LimitKind::peak) {
            any_peak = true;
            ordered = ordered && !seen_plateau;
        }
    }
    add("peak_then_plateau",
        !ordered                   ? Verdict::fails
        : any_bound                ? Verdict::undecided
        : any_peak && seen_plateau ? Verdict::holds
                                   : Verdict::fails,
        "a softening peak at low confinement gives way to a plateau at high confinement (" + kinds +
            ")");

    std::string with, without;
    for (const auto* t : tests) {
        auto& list = t->transition ? with : without;
        list += (list.empty() ? "" : ", ") + confinement(*t);
    }
    const auto* highest = tests.back();
    add("transition_persists",
        highest->transition                  ? Verdict::holds
        : limit_reached(highest->limit_kind) ? Verdict::fails
                                             : Verdict::undecided,
        fmt::format("the contractancy-dilatancy transition persists up to the highest confinement "
                    "(found at {}{})",
                    with.empty() ? "none" : with, without.empty() ? "" : "; not at " + without));

    add("ductility_rises", rises(tests, &StatePoint::eps_a),
        "the ductility rises with the confinement (axial strain at the limit state " +
            listing(tests, &StatePoint::eps_a, 1, "") + ")");
    return out;
}

std::vector<Finding> mortar_strength_finding(const std::vector<const LimitStates*>& tests,
                                             const std::vector<const LimitStates*>& weakened) {
    const auto find = [](const std::vector<const LimitStates*>& set, Loading loading,
                         double pressure) -> const LimitStates* {
        for (const auto* s : set)
            if (s->loading == loading &&
                (loading == Loading::uniaxial_compression || s->confining_pressure_pa == pressure))
                return s;
        return nullptr;
    };
    const LimitStates *uc = find(tests, Loading::uniaxial_compression, 0),
                      *uc_weak = find(weakened, Loading::uniaxial_compression, 0);
    const LimitStates *high = nullptr, *high_weak = nullptr;
    for (const auto* s : tests)
        if (s->loading == Loading::triaxial &&
            (!high || s->confining_pressure_pa > high->confining_pressure_pa))
            if (const auto* w = find(weakened, Loading::triaxial, s->confining_pressure_pa)) {
                high = s;
                high_weak = w;
            }
    if (!uc || !uc_weak || !high)
        return {};
    const double uniaxial_change = uc_weak->limit.sigma_a / uc->limit.sigma_a - 1;
    const double confined_change = high_weak->limit.q / high->limit.q - 1;
    const bool bounded = limit_reached(uc->limit_kind) && limit_reached(uc_weak->limit_kind) &&
                         limit_reached(high->limit_kind) && limit_reached(high_weak->limit_kind);
    const Verdict v = !bounded ? Verdict::undecided
                      : std::abs(confined_change) < 0.25 * std::abs(uniaxial_change)
                          ? Verdict::holds
                          : Verdict::fails;
    return {{"mortar_strength", v,
             fmt::format("at high confinement the limit state depends little on the mortar's "
                         "strength (mortar weakened: sigma_c {:.4g} -> {:.4g} MPa, {:+.1f} %; q at "
                         "{} {:.5g} -> {:.5g} MPa, {:+.2f} %): {}",
                         std::abs(uc->limit.sigma_a) / 1e6, std::abs(uc_weak->limit.sigma_a) / 1e6,
                         100 * uniaxial_change, confinement(*high), high->limit.q / 1e6,
                         high_weak->limit.q / 1e6, 100 * confined_change, verdict_name(v))}};
}

} // namespace tomodem::curves
