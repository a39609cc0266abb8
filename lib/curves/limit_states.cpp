// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/limit_states.hpp"

#include "core/error.hpp"
#include "core/stop_reasons.hpp"
#include "curves/smoothing.hpp"
#include "curves/units.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::curves {

const char* limit_kind_name(LimitKind kind) {
    switch (kind) {
    case LimitKind::peak:
        return "peak";
    case LimitKind::plateau:
        return "plateau";
    case LimitKind::end_of_history:
        return "end_of_history";
    case LimitKind::maximum_pressure:
        return "maximum_pressure";
    }
    return "?";
}

FitRange parse_fit_range(const std::string& text) {
    const auto bad = [&] {
        return InputError("fit range '" + text +
                          "' is not FROM:TO with fractions (0.1:0.4) or stresses (5MPa:40MPa)");
    };
    const auto colon = text.find(':');
    if (colon == std::string::npos)
        throw bad();
    // A bound is a number, optionally followed by a stress unit.
    const auto bound = [&](std::string_view s, bool& absolute) {
        const auto v = parse_stress_text(s);
        if (!v)
            throw bad();
        absolute = v->has_unit;
        return v->value;
    };
    FitRange r;
    bool abs_from = false, abs_to = false;
    r.from = bound(std::string_view(text).substr(0, colon), abs_from);
    r.to = bound(std::string_view(text).substr(colon + 1), abs_to);
    if (abs_from != abs_to)
        throw InputError("fit range '" + text + "' mixes a fraction and a stress");
    r.absolute = abs_from;
    if (!(r.from >= 0 && r.to > r.from) || (!r.absolute && r.to > 1))
        throw InputError("fit range '" + text + "' must satisfy 0 <= FROM < TO" +
                         (r.absolute ? "" : " <= 1"));
    return r;
}

namespace {

std::size_t automatic_window(const std::vector<double>& y) {
    double scale = 0;
    for (double v : y)
        scale = std::max(scale, std::abs(v));
    // Below 0.1 % of the stress the noise moves a maximum less than smoothing would round it.
    if (noise_level(y) <= 1e-3 * scale)
        return 1;
    const std::size_t w = std::clamp<std::size_t>(y.size() / 50, 5, 201);
    return w | 1;
}

std::size_t argmax(const std::vector<double>& v, double sign) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < v.size(); ++k)
        if (sign * v[k] > sign * v[best])
            best = k;
    return best;
}

/// The curve from the start of the axial loading on, raw and smoothed with one window.
struct LoadingStage {
    std::size_t start = 0;
    Curve raw, smooth;

    std::size_t size() const { return raw.size(); }
    StatePoint point(std::size_t k) const {
        const Curve& s = smooth;
        return {start + k,    s.eps_a[k],   s.eps_t[k], s.eps_v[k],
                s.sigma_a[k], s.sigma_l[k], s.p[k],     s.q[k]};
    }
};

Curve smoothed(const Curve& c, std::size_t w) {
    return {savitzky_golay(c.eps_a, w),   savitzky_golay(c.eps_t, w),   savitzky_golay(c.eps_v, w),
            savitzky_golay(c.sigma_a, w), savitzky_golay(c.sigma_l, w), savitzky_golay(c.p, w),
            savitzky_golay(c.q, w)};
}

// The last `fraction` of n rows, at least 5.
std::vector<std::size_t> tail_rows(std::size_t n, double fraction) {
    const auto part = static_cast<std::size_t>(fraction * static_cast<double>(n));
    const std::size_t count = std::min(n, std::max<std::size_t>(5, part));
    std::vector<std::size_t> rows(count);
    for (std::size_t i = 0; i < count; ++i)
        rows[i] = n - count + i;
    return rows;
}

} // namespace

LimitStates find_limit_states(const TestHistory& h, const Curve& c, const LimitStateOptions& o) {
    LimitStates r;
    r.loading = h.loading;
    r.confining_pressure_pa = h.confining_pressure_pa;
    r.loading_start_row = axial_loading_start(h, c, o.confinement_tolerance);
    LoadingStage st{r.loading_start_row, slice_from(c, r.loading_start_row), {}};
    const std::size_t n = st.size();
    if (n < 5)
        throw InputError(fmt::format("'{}': the axial loading has only {} sample(s); at least 5 "
                                     "are needed{}",
                                     h.source, n,
                                     h.interrupted ? " (the run was interrupted)" : ""));
    const auto warn = [&](const std::string& what) {
        r.warnings.push_back(h.source + ": " + what);
    };

    const bool hydrostatic = h.loading == Loading::hydrostatic;
    const double sign = loading_sign(h.loading);
    const Curve& raw = st.raw;
    const std::vector<double>& y = hydrostatic ? raw.p : raw.q; // the test's stress measure
    const std::vector<double>& x = hydrostatic ? raw.eps_v : raw.eps_a;

    std::size_t w = o.smoothing_window ? o.smoothing_window : automatic_window(y);
    w |= 1;
    if (w > n)
        w = (n % 2 == 1) ? n : n - 1;
    r.smoothing_window = w;
    st.smooth = smoothed(raw, w);
    const Curve& sm = st.smooth;
    const std::vector<double>& ys = hydrostatic ? sm.p : sm.q;

    const std::size_t imax = argmax(ys, sign);
    const double ymax = sign * ys[imax];
    r.raw_maximum = y[argmax(y, sign)];
    if (!(ymax > 0))
        throw InputError(
            fmt::format("'{}': the {} never grows during the axial loading ({} "
                        "{:.4g} MPa at most): not a {} curve",
                        h.source, hydrostatic ? "mean stress p" : "deviatoric stress q",
                        sign > 0 ? "compression" : "tension", ymax / 1e6, loading_name(h.loading)));
    const bool has_peak =
        !hydrostatic && imax + 1 < n &&
        ymax - sign * ys[n - 1] >= o.peak_drop * std::max(ymax, std::abs(h.confining_pressure_pa));

    // Elastic constants over the fitting range of the loading branch (up to the maximum).
    const double lo = o.fit_range.absolute ? o.fit_range.from : o.fit_range.from * ymax;
    const double hi = o.fit_range.absolute ? o.fit_range.to : o.fit_range.to * ymax;
    if (hi > ymax)
        warn(fmt::format("the fitting range ends at {:.4g} MPa, above the largest stress "
                         "{:.4g} MPa of the curve",
                         hi / 1e6, ymax / 1e6));
    std::vector<std::size_t> rows;
    for (std::size_t k = 0; k <= imax && sign * ys[k] <= hi; ++k)
        if (sign * ys[k] >= lo)
            rows.push_back(k);
    if (rows.size() >= 3) {
        ElasticFit e;
        const LinearFit stress = fit_line(x, y, rows);
        e.r2_stress = stress.r2;
        e.points = rows.size();
        e.from_pa = lo;
        e.to_pa = hi;
        if (hydrostatic) {
            e.bulk_modulus_pa = stress.slope;
        } else {
            const LinearFit lateral = fit_line(raw.eps_a, raw.eps_t, rows);
            e.young_modulus_pa = stress.slope;
            e.poisson_ratio = -lateral.slope;
            e.r2_poisson = lateral.r2;
        }
        r.elastic = e;
    } else {
        warn(fmt::format("only {} sample(s) between {:.4g} and {:.4g} MPa on the loading branch: "
                         "no elastic constants (widen --fit-range or record more often)",
                         rows.size(), lo / 1e6, hi / 1e6));
    }

    if (hydrostatic) {
        r.limit_kind = LimitKind::maximum_pressure;
        r.limit = st.point(imax);
        return r;
    }

    // Stiffness the end-of-history slope is compared with: E, or the secant to the maximum.
    const double stiffness =
        r.elastic ? r.elastic->young_modulus_pa : ys[imax] / std::max(std::abs(x[imax]), 1e-300);
    // Whether q has stopped changing is judged against what drives the loading, its time,
    // where the history has it: once the specimen localises, the gauges in its middle may
    // unload while the platens advance, and q against their strain then looks flat or turns
    // back. The end's rate of q is compared with its rate on the elastic rows (there the time
    // and the gauges' strain are proportional), in the units of E.
    std::vector<double> t;
    if (h.time_s.size() >= r.loading_start_row + n)
        t.assign(h.time_s.begin() + static_cast<std::ptrdiff_t>(r.loading_start_row),
                 h.time_s.begin() + static_cast<std::ptrdiff_t>(r.loading_start_row + n));
    const bool timed = !t.empty() && rows.size() >= 3 && t.back() > t.front();
    const double elastic_rate = timed ? fit_line(t, y, rows).slope : 0;
    const auto tail_slope = [&](double fraction) {
        const auto tail = tail_rows(n, fraction);
        return timed && elastic_rate != 0 ? fit_line(t, y, tail).slope / elastic_rate * stiffness
                                          : fit_line(x, y, tail).slope;
    };
    if (has_peak) {
        r.limit_kind = LimitKind::peak;
        r.limit = st.point(imax);
        r.residual = st.point(n - 1);
        const double residual_slope = tail_slope(0.1);
        r.residual_stabilised = std::abs(residual_slope) <= o.plateau_slope * std::abs(stiffness);
        // A run its stop rule ended at (or capped after) its limit state stops short of the
        // residual by design: the report still says so, a warning would only be noise.
        if (!r.residual_stabilised && !stop_reason::past_limit_by_design(h.stop_reason))
            warn(fmt::format("the residual strength is not reached: q still changes by {:.3g} % "
                             "of E at the end of the history",
                             100 * residual_slope / stiffness));
    } else if (const double end_slope = tail_slope(o.plateau_tail);
               sign * end_slope <= o.plateau_slope * std::abs(stiffness)) {
        r.limit_kind = LimitKind::plateau;
        std::size_t onset = 0;
        while (sign * ys[onset] < (1 - o.plateau_level) * ymax)
            ++onset;
        r.limit = st.point(onset);
    } else {
        r.limit_kind = LimitKind::end_of_history;
        r.limit = st.point(n - 1);
        warn(fmt::format("no peak or plateau: q still rises at the end of the history (slope "
                         "{:.3g} % of E); the limit state is the last sample, so the strength "
                         "is at least {:.4g} MPa",
                         100 * end_slope / stiffness, ys[n - 1] / 1e6));
    }

    if (limit_reached(r.limit_kind)) {
        // First and last samples near the top, not the run of samples around the maximum: a
        // burst of link failures dips q below the band and back within a broad top.
        std::size_t first = n, last = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (sign * ys[k] >= (1 - o.limit_band) * ymax) {
                first = std::min(first, k);
                last = k;
            }
        r.limit_band_eps_a = {sm.eps_a[first], sm.eps_a[last]};
    }

    if (h.loading != Loading::uniaxial_tension) {
        const std::size_t jmax = argmax(sm.eps_v, 1.0);
        const double rise = sm.eps_v[jmax] - sm.eps_v[0];
        const double fall = sm.eps_v[jmax] - sm.eps_v[n - 1];
        if (rise > 0 && jmax + 1 < n && fall >= o.transition_drop * rise)
            r.transition = st.point(jmax);
        else if (rise <= 0)
            warn("the volumetric strain decreases from the start of the axial loading: no "
                 "contractant phase, no contractancy-dilatancy transition");
        else
            warn("no contractancy-dilatancy transition: the volumetric strain still increases "
                 "at the end of the history");
    }

    if (h.loading == Loading::triaxial) {
        // Over the deviatoric loading proper: the first rows may still be closing the ramp.
        const double sc = h.confining_pressure_pa;
        for (std::size_t k = 0; k < n; ++k)
            if (std::abs(sm.q[k]) > o.confinement_tolerance * sc)
                r.lateral_stress_deviation =
                    std::max(r.lateral_stress_deviation, std::abs(sm.sigma_l[k] - sc) / sc);
        if (r.lateral_stress_deviation > 0.05)
            warn(fmt::format("the lateral stress departs from the confining pressure by up to "
                             "{:.3g} % during the axial loading",
                             100 * r.lateral_stress_deviation));
    }
    return r;
}

nlohmann::json to_json(const StatePoint& s) {
    return {{"row", s.row},
            {"eps_a", s.eps_a},
            {"eps_t", s.eps_t},
            {"eps_v", s.eps_v},
            {"sigma_a_MPa", s.sigma_a / 1e6},
            {"sigma_l_MPa", s.sigma_l / 1e6},
            {"p_MPa", s.p / 1e6},
            {"q_MPa", s.q / 1e6}};
}

nlohmann::json to_json(const LimitStates& r, const FitRange& range) {
    nlohmann::json j;
    j["loading"] = loading_name(r.loading);
    j["confining_pressure_MPa"] = r.confining_pressure_pa / 1e6;
    j["strain_origin"] = "start of the axial loading";
    j["loading_start_row"] = r.loading_start_row;
    j["smoothing_window_samples"] = r.smoothing_window;
    if (r.elastic) {
        const ElasticFit& e = *r.elastic;
        nlohmann::json fit = {
            {"from_MPa", e.from_pa / 1e6}, {"to_MPa", e.to_pa / 1e6}, {"points", e.points}};
        if (!range.absolute) {
            fit["from_fraction"] = range.from;
            fit["to_fraction"] = range.to;
            fit["fraction_of"] = r.loading == Loading::hydrostatic ? "maximum p" : "limit |q|";
        }
        nlohmann::json el;
        if (r.loading == Loading::hydrostatic) {
            el["bulk_modulus_GPa"] = e.bulk_modulus_pa / 1e9;
            el["r2_bulk"] = e.r2_stress;
        } else {
            el["young_modulus_GPa"] = e.young_modulus_pa / 1e9;
            el["poisson_ratio"] = e.poisson_ratio;
            el["r2_young"] = e.r2_stress;
            el["r2_poisson"] = e.r2_poisson;
        }
        el["fit_range"] = fit;
        j["elastic"] = el;
    } else {
        j["elastic"] = nullptr;
    }
    j["limit"] = to_json(r.limit);
    j["limit"]["kind"] = limit_kind_name(r.limit_kind);
    j["limit"][r.loading == Loading::hydrostatic ? "p_raw_max_MPa" : "q_raw_max_MPa"] =
        r.raw_maximum / 1e6;
    j["limit"]["eps_a_from"] =
        r.limit_band_eps_a ? nlohmann::json(r.limit_band_eps_a->first) : nlohmann::json();
    j["limit"]["eps_a_to"] =
        r.limit_band_eps_a ? nlohmann::json(r.limit_band_eps_a->second) : nlohmann::json();
    j["transition"] = r.transition ? to_json(*r.transition) : nlohmann::json();
    if (r.residual) {
        j["residual"] = to_json(*r.residual);
        j["residual"]["stabilised"] = r.residual_stabilised;
    } else {
        j["residual"] = nullptr;
    }
    if (r.loading == Loading::triaxial)
        j["lateral_stress_deviation"] = r.lateral_stress_deviation;
    return j;
}

} // namespace tomodem::curves
