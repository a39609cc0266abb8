// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/loading/protocol.hpp"

#include "core/error.hpp"
#include "core/stop_reasons.hpp"
#include "dem/engine/state_io.hpp"
#include "dem/io/result_file.hpp"
#include "dem/loading/limit_state_watch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::dem::loading {

const char* loading_name(LoadingType t) {
    switch (t) {
    case LoadingType::uniaxial_compression:
        return "uniaxial_compression";
    case LoadingType::uniaxial_tension:
        return "uniaxial_tension";
    case LoadingType::hydrostatic:
        return "hydrostatic";
    case LoadingType::triaxial:
        return "triaxial";
    case LoadingType::path:
        return "path";
    }
    return "?";
}

const char* stage_kind_name(StageKind k) {
    switch (k) {
    case StageKind::hydrostatic:
        return "hydrostatic";
    case StageKind::uniaxial:
        return "uniaxial";
    case StageKind::triaxial_compression:
        return "triaxial_compression";
    case StageKind::triaxial_extension:
        return "triaxial_extension";
    case StageKind::oedometric:
        return "oedometric";
    case StageKind::proportional:
        return "proportional";
    }
    return "?";
}

int Stage::axial_direction() const {
    const int d = kind == StageKind::triaxial_extension ? -1 : 1;
    return unload ? -d : d;
}

std::vector<Stage> stages_of(const LoadingSpec& spec) {
    if (spec.type == LoadingType::path)
        return spec.stages;
    std::vector<Stage> out;
    if (spec.type == LoadingType::hydrostatic || spec.type == LoadingType::triaxial) {
        Stage h;
        h.mean_stress = spec.confining_pressure;
        h.stress_rate = spec.pressure_rate;
        out.push_back(h);
    }
    if (spec.type != LoadingType::hydrostatic) {
        Stage a;
        a.kind = spec.type == LoadingType::triaxial ? StageKind::triaxial_compression
                                                    : StageKind::uniaxial;
        a.unload = spec.type == LoadingType::uniaxial_tension;
        a.axial_strain_rate = spec.axial_strain_rate;
        a.stop_axial_strain = spec.stop_axial_strain;
        a.stop_post_peak_fraction = spec.stop_post_peak_fraction;
        a.post_peak_min_strain = spec.post_peak_min_strain;
        a.stop_at_limit_state = spec.stop_at_limit_state;
        out.push_back(a);
    }
    return out;
}

const char* phase_name(LoadingPhase p) {
    return p == LoadingPhase::hydrostatic ? "hydrostatic ramp" : "axial loading";
}

const char* status_name(RunStatus s) {
    return s == RunStatus::completed ? "completed" : "interrupted";
}

double next_rate_factor(double factor, double excess, double max_factor) {
    constexpr double growth = 1.1;
    if (!std::isfinite(excess))
        return 1;
    if (excess > 1)
        return std::clamp(factor / excess, 1.0, max_factor);
    if (excess < 0.5)
        return std::clamp(factor * growth, 1.0, max_factor);
    return std::clamp(factor, 1.0, max_factor);
}

std::vector<std::string> guard_warnings(const RunGuards& g) {
    std::vector<std::string> out;
    if (g.confinement_error > confinement_error_bound)
        out.push_back(fmt::format(
            "a stress-controlled wall left its goal by {:.2f} % (bound {:g} %): the confinement "
            "did not hold; lower the strain rate or numerics.servo_transits",
            100 * g.confinement_error, 100 * confinement_error_bound));
    if (g.energy_balance_error > energy_balance_error_bound)
        out.push_back(fmt::format(
            "the energy balance is off by {:.2f} % of the boundary work (bound {:g} %): the time "
            "step is too large for this run; lower numerics.time_step_safety",
            100 * g.energy_balance_error, 100 * energy_balance_error_bound));
    if (g.unbalanced_force_ratio > unbalanced_force_ratio_bound)
        out.push_back(fmt::format(
            "the unbalanced force ratio reached {:.3g} during the axial loading (bound {:g}): the "
            "loading is not quasi-static; lower loading.axial_strain_rate",
            g.unbalanced_force_ratio, unbalanced_force_ratio_bound));
    return out;
}

std::map<std::string, double> guard_figures(const RunGuards& g) {
    return {{"confinement_error_max", g.confinement_error},
            {"energy_balance_error_max", g.energy_balance_error},
            {"unbalanced_force_ratio_max", g.unbalanced_force_ratio},
            {"unbalanced_force_ratio_softening_max", g.unbalanced_force_ratio_softening}};
}

namespace {

bool all_walls(LoadingType t) {
    return t == LoadingType::hydrostatic || t == LoadingType::triaxial || t == LoadingType::path;
}

std::array<Face, 3> faces_of(const LoadingSpec& s) {
    const bool clamped =
        s.type == LoadingType::uniaxial_tension ||
        (s.type == LoadingType::uniaxial_compression && s.platens == Platens::clamped);
    std::array<Face, 3> f{};
    for (int a = 0; a < 3; ++a)
        f[static_cast<std::size_t>(a)] = all_walls(s.type) ? Face::wall
                                         : a == s.axis     ? (clamped ? Face::platen : Face::wall)
                                                           : Face::free;
    return f;
}

/// Whether `value` has reached `target` coming from `start`.
bool crossed(double start, double value, double target) {
    return start <= target ? value >= target : value <= target;
}

} // namespace

struct LoadingProtocol::Progress {
    std::vector<double> snapshots; // axial strains, sorted
    std::size_t next_snapshot = 0;
    double peak = 0; // of the current stage
    std::int64_t peak_step = -1;
    bool stopping = false, take_snapshot = false;
    double axial_strain = 0, stress = 0; // after the latest step
    HistoryRecord last;
    bool have_last = false;
    double largest_work = 0;       // max |boundary work| so far, J
    std::string pending_end;       // why the stage ends after the next (measured) step; empty: none
    double stage_start_stress = 0; // the current axial stage's first sampled loading stress
    // The current axial stage's samples: the change of its loading stress since its first
    // sample (Pa) and the unbalanced force ratio, folded into the guards at its end.
    std::vector<double> stage_stress_changes, stage_unbalanced_ratios;
    double rate_factor = 1; // of the current axial stage's strain rate (rate control)
};

LoadingProtocol::LoadingProtocol(engine::Engine& engine, const LoadingSpec& spec,
                                 double mean_radius)
    : engine_(engine), spec_(spec), stages_(stages_of(spec)),
      cell_(engine, faces_of(spec), spec.axis,
            spec.clamped_layer_thickness.value_or(2 * mean_radius),
            spec.gauge_margin * 2 * mean_radius, spec.servo_transits),
      progress_(std::make_unique<Progress>()) {
    if (stages_.empty())
        throw InputError("the loading has no stage");
    for (const auto& s : stages_)
        if (s.stop_at_limit_state && s.kind != StageKind::uniaxial &&
            !(s.kind == StageKind::triaxial_compression && !s.unload))
            throw InputError(fmt::format("a {} stage has no limit state to stop at (uniaxial "
                                         "loadings and triaxial compression have)",
                                         stage_kind_name(s.kind)));
}

LoadingProtocol::~LoadingProtocol() = default;

double LoadingProtocol::axial_strain_now() const {
    return cell_.length(spec_.axis, nullptr) / cell_.reference_length(spec_.axis) - 1;
}

double LoadingProtocol::axial_stress_now() const {
    return -cell_.normal_stress(spec_.axis, cell_.lengths(nullptr), nullptr);
}

double LoadingProtocol::lateral_stress_now() const {
    const auto l = cell_.lengths(nullptr);
    double sum = 0, count = 0;
    for (int a = 0; a < 3; ++a)
        if (a != spec_.axis && cell_.face(a) == Face::wall) {
            sum += cell_.normal_stress(a, l, nullptr);
            count += 1;
        }
    return count > 0 ? -sum / count : 0.0;
}

double LoadingProtocol::loading_stress_now() const {
    return all_walls(spec_.type) ? lateral_stress_now() - axial_stress_now() : -axial_stress_now();
}

void LoadingProtocol::begin_stage(std::size_t i, const Progress& run) {
    const bool first = i == 0, from_rest = first && !from_current_state_;
    // A stress-controlled axis starts from its latest goal (the measure would carry the servo's
    // ripple into the next goals), a strain-controlled one, and every axis of a run that starts
    // from another's end, from what its walls feel.
    const auto previous = controls(engine_.time() - stage_start_time_);
    const auto l = cell_.lengths(nullptr);
    for (int a = 0; a < 3; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        const auto& c = previous[sa];
        start_stress_[sa] = from_rest ? 0.0
                            : !first && c.mode == AxisControl::Mode::stress
                                ? c.goal_stress
                                : -cell_.normal_stress(a, l, nullptr);
    }
    start_axial_stress_ = from_rest ? 0.0 : axial_stress_now();
    start_deviator_ = from_rest ? 0.0 : -loading_stress_now();
    stage_ = i;
    stage_start_time_ = engine_.time();
    axial_strain_at_stage_start_ = from_rest ? 0.0 : first ? axial_strain_now() : run.axial_strain;
    limit_watch_.reset();
    if (stage().stop_at_limit_state && run.have_last)
        limit_watch_ =
            std::make_unique<LimitStateWatch>(stage().kind, stage().unload, spec_.axis, run.last);
    ramp_time_ = 0;
    ramp_end_time_ = -1;
    ramp_lead_ = 0;
    progress_->rate_factor = 1; // each stage starts at its own rate
    if (!stage().axial() && stage().stress_rate > 0) {
        double change = 0;
        for (double s0 : start_stress_)
            change = std::max(change, std::abs(stage().mean_stress - s0));
        ramp_time_ = change / stage().stress_rate;
    }
}

std::string LoadingProtocol::stage_label() const {
    if (spec_.type != LoadingType::path)
        return phase_name(stage().axial() ? LoadingPhase::axial : LoadingPhase::hydrostatic);
    return fmt::format("stage {}/{} {}{}", stage_ + 1, stages_.size(),
                       stage_kind_name(stage().kind), stage().unload ? " (unload)" : "");
}

void LoadingProtocol::end_stage(Progress& run, std::string_view reason, RunSummary& summary) {
    const Stage& s = stage();
    if (!s.axial())
        summary.guards.confinement_error =
            std::max(summary.guards.confinement_error, largest_wall_error() / hydrostatic_scale());
    summary.stage_ends.emplace_back(reason);
    summary.stop_reason = reason;
    if (stage_ + 1 == stages_.size()) {
        run.stopping = true; // its last row is yet to come: its guards close with the run
        return;
    }
    close_stage_guards(run, summary.guards);
    begin_stage(stage_ + 1, run);
    run.peak = 0;
    run.peak_step = -1;
}

std::array<AxisControl, 3> LoadingProtocol::controls(double t) const {
    std::array<AxisControl, 3> c{};
    const Stage& s = stage();
    if (!s.axial()) {
        const double clock = ramp_clock(t);
        for (int a = 0; a < 3; ++a) {
            const auto sa = static_cast<std::size_t>(a);
            const double s0 = start_stress_[sa];
            c[sa].goal_stress =
                clock < ramp_time_ ? s0 + (s.mean_stress - s0) * clock / ramp_time_ : s.mean_stress;
        }
        return c;
    }
    // In a cell of walls the axial rate rises over four integral times of the servo, as a press
    // accelerates, so the lateral walls follow the specimen's swelling from its start instead of
    // lagging a sudden one.
    const double rise =
        all_walls(spec_.type) ? std::min(1.0, t / (4 * cell_.servo_integral_time())) : 1.0;
    for (int a = 0; a < 3; ++a) {
        auto& x = c[static_cast<std::size_t>(a)];
        if (a == spec_.axis) {
            x.mode = AxisControl::Mode::strain_rate;
            x.strain_rate =
                rise * s.axial_direction() * s.axial_strain_rate * progress_->rate_factor;
        } else if (s.kind == StageKind::oedometric) {
            x.mode = AxisControl::Mode::strain_rate;
        } else if (s.kind == StageKind::proportional) {
            const auto sa = static_cast<std::size_t>(a);
            x.goal_stress =
                std::max(0.0, start_stress_[sa] +
                                  s.stress_ratio * (axial_stress_now() - start_axial_stress_));
        } else {
            x.goal_stress = start_stress_[static_cast<std::size_t>(a)];
        }
    }
    return c;
}

void LoadingProtocol::request_end(Progress& run, std::string_view reason, bool measured,
                                  RunSummary& summary) {
    // A stage's last history row is the state it ended at: ended on a step that was not
    // measured, it runs one step more, measured.
    if (measured || stage_ + 1 == stages_.size())
        end_stage(run, reason, summary);
    else
        run.pending_end = reason;
}

double LoadingProtocol::hydrostatic_scale() const {
    double scale = stage().mean_stress;
    for (double s0 : start_stress_)
        scale = std::max(scale, s0);
    return scale;
}

bool LoadingProtocol::hydrostatic_settled(const engine::StepMeasures& m) const {
    // At rest: the ramp's motion unwound from the servo, not just its goal crossed.
    const bool settled = m.unbalanced_force_ratio < spec_.hold_tolerance &&
                         cell_.integral_share() <= spec_.stress_tolerance;
    return settled && largest_wall_error() <= spec_.stress_tolerance * hydrostatic_scale();
}

double LoadingProtocol::largest_wall_error() const {
    double error = 0;
    for (int w = 0; w < 6; ++w)
        error = std::max(error, std::abs(cell_.wall_stress(w) - stage().mean_stress));
    return error;
}

void LoadingProtocol::check_hydrostatic_stop(Progress& run, bool measured,
                                             const engine::StepMeasures& m, RunSummary& summary) {
    if (ramping(engine_.time() - stage_start_time_))
        return;
    if (ramp_end_time_ < 0)
        ramp_end_time_ = engine_.time();
    // A stage that starts at its target (a hold) has no ramp to scale its hold by: it may take
    // as long as fifty integral times of the servo, many times what the servo needs to settle.
    const double longest_hold =
        ramp_time_ > 0 ? spec_.max_hold_fraction * ramp_time_ : 50 * cell_.servo_integral_time();
    if (measured && hydrostatic_settled(m))
        end_stage(run, stop_reason::pressure_reached, summary);
    else if (engine_.time() - ramp_end_time_ >= longest_hold)
        request_end(run, stop_reason::pressure_reached_unsettled, measured, summary);
}

void LoadingProtocol::check_axial_stop(Progress& run, bool measured, RunSummary& summary) {
    const Stage& s = stage();
    const double strain = std::abs(run.axial_strain - axial_strain_at_stage_start_);
    const double min_strain =
        s.post_peak_min_strain.value_or(s.stop_axial_strain ? 0.1 * *s.stop_axial_strain : 1e-3);
    if (measured && limit_watch_ && limit_watch_->reached())
        end_stage(run, stop_reason::limit_state, summary);
    else if (strain >= s.stop_axial_strain.value_or(largest_stage_strain))
        request_end(
            run, s.stop_at_limit_state ? stop_reason::axial_strain_cap : stop_reason::axial_strain,
            measured, summary);
    else if (s.stop_axial_stress &&
             crossed(start_axial_stress_, axial_stress_now(), *s.stop_axial_stress))
        request_end(run, stop_reason::axial_stress, measured, summary);
    else if (s.stop_deviator && crossed(start_deviator_, -run.stress, *s.stop_deviator))
        request_end(run, stop_reason::deviator, measured, summary);
    else if (s.stop_post_peak_fraction && run.peak_step >= 0 && strain >= min_strain &&
             engine_.steps() > run.peak_step &&
             std::abs(run.stress) < *s.stop_post_peak_fraction * run.peak)
        request_end(run, stop_reason::post_peak_stress_fraction, measured, summary);
}

double LoadingProtocol::stage_fraction(const Progress& run, double t) const {
    const Stage& s = stage();
    if (!s.axial())
        return ramp_time_ > 0 ? std::min(1.0, ramp_clock(t) / ramp_time_) : 1.0;
    if (s.stop_axial_strain)
        return std::min(1.0, std::abs(run.axial_strain - axial_strain_at_stage_start_) /
                                 *s.stop_axial_strain);
    const auto part = [](double start, double now, double target) {
        return target != start ? std::clamp((now - start) / (target - start), 0.0, 1.0) : 1.0;
    };
    if (s.stop_axial_stress)
        return part(start_axial_stress_, axial_stress_now(), *s.stop_axial_stress);
    if (s.stop_deviator)
        return part(start_deviator_, -run.stress, *s.stop_deviator);
    return 0.0;
}

void LoadingProtocol::control_rate(Progress& run) const {
    if (spec_.max_rate_factor <= 1)
        return;
    // How far from equilibrium the loading runs: the unbalanced force ratio against its bound
    // and, in a cell of walls, the servo's lag behind its goals (the confinement, or the
    // ramp's stress) against half of the confinement's bound.
    double excess = run.last.unbalanced_force_ratio / spec_.quasi_static_ratio;
    if (lateral_walls())
        excess = std::max(excess, cell_.goal_error() / (0.5 * confinement_error_bound));
    run.rate_factor = next_rate_factor(run.rate_factor, excess, spec_.max_rate_factor);
}

double LoadingProtocol::ramp_rate_factor(double t, const Progress& run) const {
    // Back to the scene's rate as the goal nears, over a few servo integral times (the factor
    // decays as e^(-t/braking)), so that the walls reach the goal as at a constant rate: an
    // overshoot would compact the specimen past its goal for good. Four integral times keep a
    // 300 MPa ramp's overshoot at the constant rate's (tests/dem/test_loading_paths.cpp).
    constexpr double braking_integral_times = 4;
    const double remaining = ramp_time_ - ramp_clock(t);
    return std::min(run.rate_factor,
                    1 + remaining / (braking_integral_times * cell_.servo_integral_time()));
}

void LoadingProtocol::watch_guards(Progress& run, RunGuards& guards) const {
    const auto& r = run.last;
    run.largest_work = std::max(run.largest_work, std::abs(r.boundary_work));
    const double stored = r.elastic + r.kinetic;
    const double dissipated = r.damping + r.friction + r.fracture + r.compaction;
    if (run.largest_work > 0)
        guards.energy_balance_error =
            std::max(guards.energy_balance_error,
                     std::abs(r.boundary_work - stored - dissipated) / run.largest_work);
    if (!stage().axial())
        return;
    const double stress = loading_stress_now();
    if (run.stage_stress_changes.empty())
        run.stage_start_stress = stress;
    run.stage_stress_changes.push_back(std::abs(stress - run.stage_start_stress));
    run.stage_unbalanced_ratios.push_back(r.unbalanced_force_ratio);
}

void LoadingProtocol::close_stage_guards(Progress& run, RunGuards& guards) {
    auto& changes = run.stage_stress_changes;
    auto& ratios = run.stage_unbalanced_ratios;
    if (changes.empty())
        return;
    const auto peak = static_cast<std::size_t>(std::max_element(changes.begin(), changes.end()) -
                                               changes.begin());
    const double largest_change = changes[peak];
    const bool softened = changes.back() < softening_fraction * largest_change;
    for (std::size_t i = 0; i < changes.size(); ++i) {
        if (softened && i > peak)
            guards.unbalanced_force_ratio_softening =
                std::max(guards.unbalanced_force_ratio_softening, ratios[i]);
        else if (changes[i] >= guarded_stress_fraction * largest_change)
            guards.unbalanced_force_ratio = std::max(guards.unbalanced_force_ratio, ratios[i]);
    }
    changes.clear();
    ratios.clear();
}

HistoryRecord LoadingProtocol::record(const engine::StepMeasures& m) const {
    HistoryRecord r;
    r.step = m.step;
    r.time = m.time;
    r.time_step = m.time_step;
    r.phase = stage().axial() ? LoadingPhase::axial : LoadingPhase::hydrostatic;
    r.stage = static_cast<std::int32_t>(stage_);
    const auto length = cell_.lengths(&m);
    for (int a = 0; a < 3; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        r.strain_platens[sa] = cell_.face(a) == Face::free
                                   ? m.fitted_strain(a, a)
                                   : length[sa] / cell_.reference_length(a) - 1;
        r.stress_walls[sa] = cell_.normal_stress(a, length, &m);
    }
    r.strain_platens[3] = m.fitted_strain(1, 2);
    r.strain_platens[4] = m.fitted_strain(0, 2);
    r.strain_platens[5] = m.fitted_strain(0, 1);
    const auto& g = m.gauge_strain;
    r.strain_gauges = {g(0, 0), g(1, 1), g(2, 2), g(1, 2), g(0, 2), g(0, 1)};
    // With clamped platens the external forces act at the layers' centres, so the internal
    // average is over the volume between them (the gauge length).
    const Eigen::Matrix3d s = m.stress_moment / (length[0] * length[1] * length[2]);
    r.stress_internal = {s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(0, 2), s(0, 1)};
    r.wall_position = m.wall_position;
    r.unbalanced_force_ratio = m.unbalanced_force_ratio;
    r.boundary_work = m.boundary_work;
    r.elastic = m.interactions.elastic + m.wall_elastic;
    r.damping = m.damping;
    r.friction = m.interactions.friction;
    r.fracture = m.interactions.fracture;
    r.compaction = m.interactions.compaction;
    r.kinetic = m.kinetic;
    r.links_intact = m.counts.links_intact;
    r.links_broken_tension = m.counts.links_broken_tension;
    r.links_broken_shear = m.counts.links_broken_shear;
    r.contacts = m.counts.contacts;
    return r;
}

RunSummary LoadingProtocol::run(const OutputSpec& output, const RunCallbacks& cb) {
    RunSummary& summary = summary_;
    Progress& run = *progress_;
    if (!resumed_) {
        engine_.prepare();
        cell_.update_modulus();
        run = Progress{};
        summary = RunSummary{};
    }
    run.snapshots = output.snapshot_strains;
    std::sort(run.snapshots.begin(), run.snapshots.end());
    if (!resumed_)
        begin_stage(0, run);
    resumed_ = false; // a later run() starts afresh

    for (;;) {
        const double t = engine_.time() - stage_start_time_, dt = engine_.time_step();
        cell_.drive(controls(t), dt);
        const bool ramping_step = ramping(t);

        const bool measure = run.stopping || run.take_snapshot || !run.pending_end.empty() ||
                             engine_.steps() % output.history_interval == 0;
        const auto m = engine_.step(measure);
        if (ramping_step)
            ramp_lead_ += (ramp_rate_factor(t, run) - 1) * dt;
        if (stage().axial() && lateral_walls())
            summary.guards.confinement_error =
                std::max(summary.guards.confinement_error, cell_.goal_error());
        if (measure) {
            cell_.observe(m);
            cell_.update_modulus();
            run.last = record(m);
            run.have_last = true;
            watch_guards(run, summary.guards);
            if (stage().axial() || ramping(engine_.time() - stage_start_time_))
                control_rate(run);
            if (stage().stop_at_limit_state) {
                if (limit_watch_)
                    limit_watch_->add(run.last);
                else
                    limit_watch_ = std::make_unique<LimitStateWatch>(stage().kind, stage().unload,
                                                                     spec_.axis, run.last);
            }
            if (cb.history)
                cb.history(run.last);
            if (run.take_snapshot && cb.snapshot)
                cb.snapshot(engine_, run.last);
            run.take_snapshot = false;
        }
        if (run.stopping)
            break;
        const std::size_t stage_before = stage_;
        if (!run.pending_end.empty()) {
            end_stage(run, run.pending_end, summary);
            run.pending_end.clear();
        }

        run.axial_strain = axial_strain_now();
        run.stress = loading_stress_now();
        if (stage().axial() && std::abs(run.stress) > run.peak) {
            run.peak = std::abs(run.stress);
            run.peak_step = engine_.steps();
            summary.peak_stress = std::max(summary.peak_stress, run.peak);
        }
        if (stage().axial() && measure && std::abs(run.stress) > summary.peak_row_stress) {
            summary.peak_row_stress = std::abs(run.stress);
            summary.strain_at_peak = -run.last.strain_gauges[static_cast<std::size_t>(spec_.axis)];
        }
        if (run.next_snapshot < run.snapshots.size() &&
            std::abs(run.axial_strain) >= run.snapshots[run.next_snapshot]) {
            run.take_snapshot = true;
            ++run.next_snapshot;
        }
        if (output.snapshot_interval > 0 && engine_.steps() % output.snapshot_interval == 0)
            run.take_snapshot = true;

        // A stage runs at least one step of its own, so each has a row in the history.
        if (stage_ == stage_before) {
            if (stage().axial())
                check_axial_stop(run, measure, summary);
            else
                check_hydrostatic_stop(run, measure, m, summary);
        }
        if (!run.stopping && spec_.max_steps > 0 && engine_.steps() >= spec_.max_steps) {
            summary.stop_reason = stop_reason::max_steps;
            run.stopping = true;
        }
        const bool interrupted = !run.stopping && cb.interrupted && cb.interrupted();
        // Between two steps, before a signal stops the run: resumed, it runs on as if none came.
        if (!run.stopping && cb.checkpoint)
            cb.checkpoint(interrupted);
        if (interrupted) {
            summary.status = RunStatus::interrupted;
            summary.stop_reason = stop_reason::interrupted;
            run.stopping = true;
        }
        if (cb.progress) {
            const double fraction = stage_ == stage_before ? stage_fraction(run, t) : 0.0;
            const std::int64_t broken =
                run.have_last ? run.last.links_broken_tension + run.last.links_broken_shear : 0;
            const bool walls = all_walls(spec_.type);
            // What a laboratory reads: the gauges' strain (of the last history row) and the
            // stress, compression positive as in every report.
            const double gauges =
                run.have_last ? -run.last.strain_gauges[static_cast<std::size_t>(spec_.axis)] : 0.0;
            cb.progress(stage_label(), fraction,
                        fmt::format("step {}, axial strain {:+.4f} % (gauges), {} {:+.3f} MPa "
                                    "(compression +), {} broken links",
                                    engine_.steps(), 100 * gauges,
                                    walls ? "deviator" : "axial stress", -1e-6 * run.stress,
                                    broken));
        }
        if (run.stopping && output.snapshot_at_end)
            run.take_snapshot = true;
    }
    close_stage_guards(run, summary.guards);
    summary.steps = engine_.steps();
    summary.time = engine_.time();
    summary.last = run.last;
    return summary;
}

void LoadingProtocol::save(const engine::StateWriter& out) const {
    engine_.save(out.group("engine"));
    cell_.save(out.group("cell"));

    auto stage = out.group("stage");
    stage.put("index", stage_);
    stage.put("start_time", stage_start_time_);
    stage.put("axial_strain_at_start", axial_strain_at_stage_start_);
    stage.put("start_stress", start_stress_);
    stage.put("start_axial_stress", start_axial_stress_);
    stage.put("start_deviator", start_deviator_);
    stage.put("ramp_time", ramp_time_);
    stage.put("ramp_end_time", ramp_end_time_);
    stage.put("ramp_lead", ramp_lead_);
    if (limit_watch_)
        limit_watch_->save(stage.group("limit_state_watch"));

    const Progress& run = *progress_;
    auto progress = out.group("progress");
    progress.put("next_snapshot", run.next_snapshot);
    progress.put("peak", run.peak);
    progress.put("peak_step", run.peak_step);
    progress.put("take_snapshot", run.take_snapshot);
    progress.put("axial_strain", run.axial_strain);
    progress.put("stress", run.stress);
    progress.put("have_last", run.have_last);
    if (run.have_last)
        io::write_history(out.file(), progress.path("last"), {run.last});
    progress.put("largest_work", run.largest_work);
    progress.put("pending_end", run.pending_end);
    progress.put("stage_start_stress", run.stage_start_stress);
    progress.put("stage_stress_changes", run.stage_stress_changes);
    progress.put("stage_unbalanced_ratios", run.stage_unbalanced_ratios);
    progress.put("rate_factor", run.rate_factor);

    auto summary = out.group("summary");
    summary.put("stop_reason", summary_.stop_reason);
    summary.put("peak_stress", summary_.peak_stress);
    summary.put("strain_at_peak", summary_.strain_at_peak);
    summary.put("peak_row_stress", summary_.peak_row_stress);
    std::string ends;
    for (const auto& e : summary_.stage_ends)
        ends += e + '\n';
    summary.put("stage_ends", ends);
    summary.put("confinement_error", summary_.guards.confinement_error);
    summary.put("energy_balance_error", summary_.guards.energy_balance_error);
    summary.put("unbalanced_force_ratio", summary_.guards.unbalanced_force_ratio);
    summary.put("unbalanced_force_ratio_softening",
                summary_.guards.unbalanced_force_ratio_softening);
}

void LoadingProtocol::restore(const engine::StateReader& in) {
    engine_.restore(in.group("engine"));
    cell_.restore(in.group("cell"));

    const auto stage = in.group("stage");
    stage.get("index", stage_);
    if (stage_ >= stages_.size())
        throw InputError(
            fmt::format("checkpoint: stage {} of a loading of {} stages", stage_, stages_.size()));
    stage.get("start_time", stage_start_time_);
    stage.get("axial_strain_at_start", axial_strain_at_stage_start_);
    stage.get("start_stress", start_stress_);
    stage.get("start_axial_stress", start_axial_stress_);
    stage.get("start_deviator", start_deviator_);
    stage.get("ramp_time", ramp_time_);
    stage.get("ramp_end_time", ramp_end_time_);
    stage.get("ramp_lead", ramp_lead_);
    limit_watch_.reset();
    if (stage.has("limit_state_watch")) {
        limit_watch_ = std::make_unique<LimitStateWatch>(this->stage().kind, this->stage().unload,
                                                         spec_.axis, HistoryRecord{});
        limit_watch_->restore(stage.group("limit_state_watch"));
    }

    Progress& run = *progress_;
    const auto progress = in.group("progress");
    progress.get("next_snapshot", run.next_snapshot);
    progress.get("peak", run.peak);
    progress.get("peak_step", run.peak_step);
    progress.get("take_snapshot", run.take_snapshot);
    progress.get("axial_strain", run.axial_strain);
    progress.get("stress", run.stress);
    progress.get("have_last", run.have_last);
    if (run.have_last) {
        const auto last = io::read_history(in.file(), progress.path("last"));
        if (last.size() != 1)
            throw InputError(in.file().path() + ": " + progress.path("last") +
                             " does not hold one row");
        run.last = last[0];
    }
    progress.get("largest_work", run.largest_work);
    progress.get("pending_end", run.pending_end);
    progress.get("stage_start_stress", run.stage_start_stress);
    progress.get("stage_stress_changes", run.stage_stress_changes);
    progress.get("stage_unbalanced_ratios", run.stage_unbalanced_ratios,
                 run.stage_stress_changes.size());
    progress.get("rate_factor", run.rate_factor);
    if (!(run.rate_factor >= 1 && run.rate_factor <= std::max(1.0, spec_.max_rate_factor)))
        throw InputError(fmt::format("{}: {} is {}, outside 1 to numerics.max_rate_factor",
                                     in.file().path(), progress.path("rate_factor"),
                                     run.rate_factor));

    const auto summary = in.group("summary");
    summary.get("stop_reason", summary_.stop_reason);
    summary.get("peak_stress", summary_.peak_stress);
    summary.get("strain_at_peak", summary_.strain_at_peak);
    summary.get("peak_row_stress", summary_.peak_row_stress);
    std::string ends;
    summary.get("stage_ends", ends);
    summary_.stage_ends.clear();
    for (std::size_t at = 0, next; (next = ends.find('\n', at)) != std::string::npos; at = next + 1)
        summary_.stage_ends.push_back(ends.substr(at, next - at));
    summary.get("confinement_error", summary_.guards.confinement_error);
    summary.get("energy_balance_error", summary_.guards.energy_balance_error);
    summary.get("unbalanced_force_ratio", summary_.guards.unbalanced_force_ratio);
    summary.get("unbalanced_force_ratio_softening",
                summary_.guards.unbalanced_force_ratio_softening);
    resumed_ = true;
}

} // namespace tomodem::dem::loading
