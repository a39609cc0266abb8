// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/path_stages.hpp"

#include "core/error.hpp"
#include "core/stop_reasons.hpp"
#include "curves/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::curves {

const char* ramp_name(Ramp ramp) {
    switch (ramp) {
    case Ramp::loading:
        return "loading";
    case Ramp::unloading:
        return "unloading";
    case Ramp::hold:
        return "hold";
    }
    return "?";
}

const char* modulus_name(StageKind kind) {
    switch (kind) {
    case StageKind::hydrostatic:
        return "bulk_modulus_GPa";
    case StageKind::triaxial_compression:
    case StageKind::triaxial_extension:
        return "young_modulus_GPa";
    case StageKind::oedometric:
        return "constrained_modulus_GPa";
    case StageKind::proportional:
        return "deviatoric_stiffness_GPa";
    }
    return "?";
}

namespace {

StatePoint point_at(const Curve& c, std::size_t i) {
    return {i, c.eps_a[i], c.eps_t[i], c.eps_v[i], c.sigma_a[i], c.sigma_l[i], c.p[i], c.q[i]};
}

/// A point of a stage's slice (which starts at row `start`, strains zero there) in the test's
/// rows and strains.
StatePoint in_test(StatePoint s, const Curve& c, std::size_t start) {
    s.row += start;
    s.eps_a += c.eps_a[start];
    s.eps_t += c.eps_t[start];
    s.eps_v += c.eps_v[start];
    return s;
}

const std::vector<double>& stress_of(const Curve& c, StageKind kind) {
    return kind == StageKind::hydrostatic ? c.p : kind == StageKind::oedometric ? c.sigma_a : c.q;
}

const std::vector<double>& strain_of(const Curve& c, StageKind kind) {
    return kind == StageKind::hydrostatic ? c.eps_v : c.eps_a;
}

/// The stage's modulus over rows start..last (inclusive) of the test's curve.
std::optional<StageModulus> fit_stage(const Curve& c, std::size_t start, std::size_t last,
                                      StageKind kind, const FitRange& range) {
    const auto& y = stress_of(c, kind);
    const auto& x = strain_of(c, kind);
    const auto change = [&](std::size_t k) { return std::abs(y[k] - y[start]); };
    std::size_t top = start;
    for (std::size_t k = start + 1; k <= last; ++k)
        if (change(k) > change(top))
            top = k;
    const double lo = range.absolute ? range.from : range.from * change(top);
    const double hi = range.absolute ? range.to : range.to * change(top);
    std::vector<std::size_t> rows;
    for (std::size_t k = start; k <= top; ++k)
        if (change(k) >= lo && change(k) <= hi)
            rows.push_back(k);
    if (rows.size() < 3)
        return std::nullopt;
    const auto [xmin, xmax] = std::minmax_element(
        rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    if (!(x[*xmax] > x[*xmin]))
        return std::nullopt;
    const LinearFit stress = fit_line(x, y, rows);
    StageModulus m;
    m.modulus_pa = stress.slope;
    m.r2 = stress.r2;
    m.from_pa = lo;
    m.to_pa = hi;
    m.points = rows.size();
    if (kind == StageKind::triaxial_compression || kind == StageKind::triaxial_extension) {
        const LinearFit lateral = fit_line(c.eps_a, c.eps_t, rows);
        m.poisson_ratio = -lateral.slope;
        m.r2_poisson = lateral.r2;
    }
    return m;
}

/// find_limit_states on an axial loading stage (rows start..last), as the fixed test its
/// controls make of it: triaxial at the lateral stress it starts from, extension with q
/// falling (the tension sign), oedometric and proportional stages as compression.
std::optional<LimitStates> stage_limit_states(const TestHistory& h, const Curve& c,
                                              const StageAnalysis& s, std::size_t start,
                                              const LimitStateOptions& o,
                                              std::vector<std::string>& warnings) {
    const std::size_t n = s.last_row + 1 - start;
    const bool post_peak = s.stage.end == stop_reason::post_peak_stress_fraction;
    TestHistory stage;
    stage.source = fmt::format("{} stage {}", h.source, s.index);
    stage.interrupted = h.interrupted && s.index + 1 == h.stages.size();
    stage.loading = s.stage.kind == StageKind::triaxial_extension ? Loading::uniaxial_tension
                    : s.stage.kind == StageKind::triaxial_compression && s.start.sigma_l > 0
                        ? Loading::triaxial
                        : Loading::uniaxial_compression;
    stage.confining_pressure_pa = stage.loading == Loading::triaxial ? s.start.sigma_l : 0;
    stage.phase.assign(n, 1); // the axial loading starts on the stage's first row
    if (h.time_s.size() > s.last_row)
        stage.time_s.assign(h.time_s.begin() + static_cast<std::ptrdiff_t>(start),
                            h.time_s.begin() + static_cast<std::ptrdiff_t>(s.last_row + 1));
    try {
        LimitStates r = find_limit_states(stage, slice_from(c, start, s.last_row + 1), o);
        if (!limit_reached(r.limit_kind) && !post_peak)
            return std::nullopt;
        r.loading_start_row = start;
        r.limit = in_test(r.limit, c, start);
        for (auto* point : {&r.transition, &r.residual})
            if (*point)
                **point = in_test(**point, c, start);
        warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
        return r;
    } catch (const InputError& e) {
        // Not a loading curve (too short, q never grows): a limit only matters past a peak.
        if (post_peak)
            warnings.push_back(fmt::format(
                "stage {} ended past its peak but has no limit state: {}", s.index, e.what()));
        return std::nullopt;
    }
}

} // namespace

PathAnalysis analyse_path(const TestHistory& h, const Curve& c, const FitRange& range,
                          const LimitStateOptions& o) {
    PathAnalysis r;
    std::size_t row = 0;
    for (std::size_t i = 0; i < h.stages.size(); ++i) {
        StageAnalysis s;
        s.index = i;
        s.stage = h.stages[i];
        s.first_row = row;
        while (row < h.size() && h.stage[row] == static_cast<std::int64_t>(i))
            ++row;
        s.last_row = row - 1;
        const std::size_t start = s.first_row > 0 ? s.first_row - 1 : 0;
        s.start = point_at(c, start);
        s.end = point_at(c, s.last_row);
        if (s.stage.kind == StageKind::hydrostatic) {
            const double change = s.end.p - s.start.p;
            const double scale = std::max(std::abs(s.start.p), std::abs(s.end.p));
            s.ramp = std::abs(change) <= o.confinement_tolerance * scale ? Ramp::hold
                     : change > 0                                        ? Ramp::loading
                                                                         : Ramp::unloading;
        } else {
            s.ramp = s.stage.unload ? Ramp::unloading : Ramp::loading;
        }
        if (s.ramp != Ramp::hold) {
            s.modulus = fit_stage(c, start, s.last_row, s.stage.kind, range);
            if (!s.modulus)
                r.warnings.push_back(fmt::format(
                    "{}: stage {} ({}) has fewer than 3 samples in its fitting range: no {}",
                    h.source, i, stage_kind_name(s.stage.kind), modulus_name(s.stage.kind)));
        }
        if (s.stage.kind != StageKind::hydrostatic && s.ramp == Ramp::loading)
            s.limit_states = stage_limit_states(h, c, s, start, o, r.warnings);
        r.stages.push_back(std::move(s));
    }
    return r;
}

nlohmann::json to_json(const PathAnalysis& a, const FitRange& range) {
    nlohmann::json stages = nlohmann::json::array();
    for (const auto& s : a.stages) {
        nlohmann::json j = {{"index", s.index},          {"kind", stage_kind_name(s.stage.kind)},
                            {"unload", s.stage.unload},  {"ramp", ramp_name(s.ramp)},
                            {"end_reason", s.stage.end}, {"first_row", s.first_row},
                            {"last_row", s.last_row},    {"start", to_json(s.start)},
                            {"end", to_json(s.end)}};
        if (s.modulus) {
            const StageModulus& m = *s.modulus;
            nlohmann::json fit = {
                {"from_MPa", m.from_pa / 1e6}, {"to_MPa", m.to_pa / 1e6}, {"points", m.points}};
            if (!range.absolute) {
                fit["from_fraction"] = range.from;
                fit["to_fraction"] = range.to;
                fit["fraction_of"] = "largest stress change of the stage";
            }
            nlohmann::json el = {{modulus_name(s.stage.kind), m.modulus_pa / 1e9}, {"r2", m.r2}};
            if (m.poisson_ratio) {
                el["poisson_ratio"] = *m.poisson_ratio;
                el["r2_poisson"] = m.r2_poisson;
            }
            el["fit_range"] = fit;
            j["elastic"] = el;
        } else {
            j["elastic"] = nullptr;
        }
        // The compaction a hydrostatic unload leaves, at the pressure it ended at.
        const bool hydrostatic_unload =
            s.stage.kind == StageKind::hydrostatic && s.ramp == Ramp::unloading;
        j["residual_eps_v"] = hydrostatic_unload ? nlohmann::json(s.end.eps_v) : nlohmann::json();
        j["residual_eps_v_at_p_MPa"] =
            hydrostatic_unload ? nlohmann::json(s.end.p / 1e6) : nlohmann::json();
        j["limit"] = j["transition"] = j["residual"] = nullptr;
        if (s.limit_states) {
            // The fixed tests' fields (to_json of LimitStates) the stage's limit states fill.
            const nlohmann::json l = to_json(*s.limit_states, range);
            for (const char* key : {"limit", "transition", "residual"})
                j[key] = l[key];
            j["limit"]["smoothing_window_samples"] = l["smoothing_window_samples"];
        }
        stages.push_back(j);
    }
    return {{"loading", loading_name(Loading::path)},
            {"confining_pressure_MPa", nullptr},
            {"strain_origin", "first row of the test"},
            {"loading_start_row", 0},
            {"smoothing_window_samples", nullptr},
            {"elastic", nullptr},
            {"limit", nullptr},
            {"transition", nullptr},
            {"residual", nullptr},
            {"stages", stages}};
}

} // namespace tomodem::curves
