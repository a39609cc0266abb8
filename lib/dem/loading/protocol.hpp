// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The loading protocol of the paper's tests on a cubic specimen (docs/model.md, "Loading"),
// run in the loading cell (cell.hpp) as a sequence of stages, each with its own controls and
// stop rules:
//   uniaxial compression  axial strain between walls or clamped platens, lateral faces free;
//   uniaxial tension      axial strain between clamped platens;
//   hydrostatic           a stress ramp on all six walls, then a hold;
//   triaxial              the hydrostatic ramp and hold to the confining pressure, then axial
//                         strain at constant lateral stress;
//   path                  the stages of the scene, in a cell of six walls: hydrostatic ramps,
//                         holds and unloads, triaxial compression and extension, oedometric
//                         compression, proportional paths, with unload-reload cycles as stages
//                         that run the axial strain backwards (the stress and strain paths of
//                         Gabet et al. 2008 on R30A7).
// Stresses and strains here are tension positive; goals and stop stresses are compressive.
#include "dem/engine/engine.hpp"
#include "dem/loading/cell.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tomodem::dem::loading {

enum class LoadingType { uniaxial_compression, uniaxial_tension, hydrostatic, triaxial, path };
enum class Platens { walls, clamped };

const char* loading_name(LoadingType t);

/// The kind of a history row's stage; the codes are those of /history/phase.
enum class LoadingPhase : std::uint8_t { hydrostatic = 0, axial = 1 };
const char* phase_name(LoadingPhase p);

enum class RunStatus { completed, interrupted };
const char* status_name(RunStatus s);

enum class StageKind {
    hydrostatic,          // every wall ramps to mean_stress, then holds until at rest
    uniaxial,             // axial strain, lateral faces free (the uniaxial loadings)
    triaxial_compression, // axial shortening, lateral walls hold their stress
    triaxial_extension,   // axial lengthening, lateral walls hold their stress
    oedometric,           // axial shortening, lateral walls fixed (zero lateral strain)
    proportional,         // axial shortening, lateral stress σ_l = σ_l0 + k (σ_a − σ_a0)
};
const char* stage_kind_name(StageKind k);
/// The kinds a path may hold (all but uniaxial), in document order.
inline constexpr StageKind path_stage_kinds[] = {
    StageKind::hydrostatic, StageKind::triaxial_compression, StageKind::triaxial_extension,
    StageKind::oedometric, StageKind::proportional};

/// An axial stage without an axial strain stop ends at this strain at the latest, so a stress
/// target the specimen cannot reach does not run forever.
inline constexpr double largest_stage_strain = 0.5;

/// One stage of a loading path. Stop stresses are crossings: the stage ends when the measured
/// value passes the target from the side it started on, so one rule serves loading and
/// unloading. An axial stage needs at least one stop.
struct Stage {
    StageKind kind = StageKind::hydrostatic;
    double mean_stress = 0;       // hydrostatic: the target of every wall, compressive, Pa
    double stress_rate = 0;       // hydrostatic: of the ramp, Pa/s
    double axial_strain_rate = 0; // axial stages: magnitude, 1/s of the initial length
    bool unload = false;          // axial stages: the axial strain runs the other way
    double stress_ratio = 0;      // proportional: k
    std::optional<double> stop_axial_strain;       // magnitude, counted from the stage's start
    std::optional<double> stop_axial_stress;       // compressive σ_a, Pa
    std::optional<double> stop_deviator;           // q = σ_a − σ_l, compression positive, Pa
    std::optional<double> stop_post_peak_fraction; // stop once |q| < fraction · its stage peak
    // The post-peak criterion applies beyond this axial strain of the stage, so the transients
    // of its first steps cannot pass for a peak; unset: stop_axial_strain / 10, else 1e-3.
    std::optional<double> post_peak_min_strain;
    // End the stage at its limit state (limit_state_watch.hpp): uniaxial and triaxial
    // compression, uniaxial tension; stop_axial_strain is then the cap.
    bool stop_at_limit_state = false;

    bool axial() const { return kind != StageKind::hydrostatic; }
    /// +1 when the stage shortens the loading axis, −1 when it lengthens it.
    int axial_direction() const;
};

struct LoadingSpec {
    LoadingType type = LoadingType::uniaxial_compression;
    Platens platens = Platens::walls;              // uniaxial compression only; tension: clamped
    int axis = 2;                                  // the loading axis (z)
    double axial_strain_rate = 0;                  // 1/s, magnitude
    double confining_pressure = 0;                 // Pa: triaxial confinement, hydrostatic target
    double pressure_rate = 0;                      // Pa/s, of the hydrostatic ramp
    std::optional<double> clamped_layer_thickness; // m; unset: two mean radii
    double gauge_margin = 2;                       // mean sphere diameters (see Cell)
    // Stop criteria.
    double stop_axial_strain = 0;                  // magnitude, of the axial phase (from its start)
    std::optional<double> stop_post_peak_fraction; // stop once |σ| < fraction · peak after it
    // The post-peak criterion applies beyond this axial strain of the axial phase, so the
    // transients of the first steps cannot pass for a peak; unset: stop_axial_strain / 10.
    std::optional<double> post_peak_min_strain;
    bool stop_at_limit_state = false; // the axial loading's (Stage::stop_at_limit_state)
    std::int64_t max_steps = 0;       // 0: no limit
    // Holds after a ramp end until every servoed wall is within stress_tolerance of its goal and
    // the unbalanced force ratio is below hold_tolerance, or for max_hold_fraction of the ramp
    // time.
    double hold_tolerance = 0.01;
    double stress_tolerance = 1e-3;
    double max_hold_fraction = 0.5;
    // Servo: a stress-controlled wall follows its goal within servo_transits wave transits
    // (proportional-integral control, cell.hpp).
    double servo_transits = 2;
    // Rate control (axial stages and hydrostatic ramps): the axial strain rate or the ramp's
    // stress rate may rise up to max_rate_factor times its stage's value while the unbalanced
    // force ratio stays under quasi_static_ratio (and the servoed walls within half their
    // bound); 1: a constant rate.
    double max_rate_factor = 1;
    double quasi_static_ratio = 0.01;
    /// The stages of a path (type path); the other types make theirs (stages_of).
    std::vector<Stage> stages;
};

/// The stages a loading runs: those of a path, or the one or two of the other types.
std::vector<Stage> stages_of(const LoadingSpec& spec);

/// One row of the history (docs/formats.md "DEM result"). Voigt order xx, yy, zz, yz, xz, xy.
/// Two strains: the gauges' (the specimen's middle, cell.hpp) and the platens' (from the
/// positions of the walls or layers, the fitted strain of all spheres on a free axis).
struct HistoryRecord {
    std::int64_t step = 0;
    double time = 0, time_step = 0;
    std::array<double, 6> strain_gauges{}, strain_platens{}, stress_walls{}, stress_internal{},
        wall_position{};
    double unbalanced_force_ratio = 0;
    double boundary_work = 0, elastic = 0, damping = 0, friction = 0, fracture = 0, compaction = 0,
           kinetic = 0;
    std::int64_t links_intact = 0, links_broken_tension = 0, links_broken_shear = 0, contacts = 0;
    LoadingPhase phase = LoadingPhase::hydrostatic;
    std::int32_t stage = 0; // index into the loading's stages
};

struct RunCallbacks {
    std::function<void(const HistoryRecord&)> history;
    /// Called at each requested snapshot strain, every snapshot_interval steps (and at the end
    /// when asked).
    std::function<void(const engine::Engine&, const HistoryRecord&)> snapshot;
    /// Phase name, fraction of the phase done, a one-line state.
    std::function<void(const std::string&, double, const std::string&)> progress;
    /// Polled every step; true stops the run cleanly (status "interrupted").
    std::function<bool()> interrupted;
    /// Called between two steps, where LoadingProtocol::save captures a state the run can be
    /// resumed from, unless the run is about to stop; `interrupted` when `interrupted()` has
    /// just said so (the run then stops after one more step).
    std::function<void(bool interrupted)> checkpoint;
};

struct OutputSpec {
    std::int64_t history_interval = 100;  // steps
    std::vector<double> snapshot_strains; // axial strain magnitudes
    std::int64_t snapshot_interval = 0;   // steps between snapshots, 0: none
    bool snapshot_at_end = false;
};

/// The run's numerical guards (docs/model.md, "Numerical guards"), each a fraction.
struct RunGuards {
    /// Largest |σ − σ_goal| / σ_goal of a stress-controlled wall: over the axial stage of a
    /// triaxial test, at the end of a hydrostatic one.
    double confinement_error = 0;
    /// Largest |W − E − K − D| / max |W| over the samples: boundary work W against stored
    /// elastic E, kinetic K and dissipated D energies.
    double energy_balance_error = 0;
    /// Largest unbalanced force ratio over the samples of the axial stages from which a figure
    /// is read: once the stage's stress change passed guarded_stress_fraction of its largest,
    /// and, in a stage that softened (it ends below softening_fraction of its largest change),
    /// up to its peak.
    double unbalanced_force_ratio = 0;
    /// The same after the peak of a stage that softened: not a guard, since a brittle failure
    /// under strain control is dynamic in the laboratory too (the ratio passes 0.05 within 1 %
    /// of stress loss after the peak whatever the loading rate, test_loading.cpp); the strength
    /// was read before it.
    double unbalanced_force_ratio_softening = 0;
};

/// Below this fraction of its largest stress change an axial stage is in its start transient,
/// where the forces are too small for their ratio to mean anything; E is fitted from 10 % of the
/// peak (extract-curves' default), so no reported figure comes from there.
inline constexpr double guarded_stress_fraction = 0.05;
/// An axial stage that ends below this fraction of its largest stress change softened.
inline constexpr double softening_fraction = 0.95;

/// The bounds beyond which a guard says the run is not to be trusted (docs/model.md).
inline constexpr double confinement_error_bound = 0.01;
inline constexpr double energy_balance_error_bound = 0.01;
inline constexpr double unbalanced_force_ratio_bound = 0.05;

/// Rate control (numerics.max_rate_factor): the factor on an axial stage's strain rate after a
/// measured row whose distance from equilibrium is `excess` (the unbalanced force ratio over
/// its target or the lateral servo's lag over half its bound, the larger): × 1.1 while excess
/// is under 1/2, ÷ excess once it passes 1 (a burst of failures slows the loading at once),
/// kept in between; always within 1 and `max_factor`, and 1 for a non-finite excess.
double next_rate_factor(double factor, double excess, double max_factor);

/// One line per guard beyond its bound.
std::vector<std::string> guard_warnings(const RunGuards& guards);

/// The guards by the names every report gives them (dem-run's result and report, calibrate's
/// evaluations): each the largest over the run, hence `_max`.
std::map<std::string, double> guard_figures(const RunGuards& guards);

struct RunSummary {
    RunStatus status = RunStatus::completed;
    std::string stop_reason;
    std::int64_t steps = 0;
    double time = 0;
    double peak_stress = 0; // the largest |axial stress| (|q| in a cell of walls), Pa
    // The gauges' axial strain (compression positive, from the start of the run) at the history
    // row of the largest loading stress, and that stress: the platens' strain would carry the
    // walls' compliance.
    double strain_at_peak = 0;
    double peak_row_stress = 0; // Pa
    /// Why each stage ended, in order (the stages run so far).
    std::vector<std::string> stage_ends;
    HistoryRecord last;
    RunGuards guards;
};

class LimitStateWatch;

class LoadingProtocol {
public:
    /// Sets up the cell on the engine's spheres; `mean_radius` sizes the default clamped layer.
    LoadingProtocol(engine::Engine& engine, const LoadingSpec& spec, double mean_radius);
    ~LoadingProtocol();

    /// Runs the stages from the start, or on from the state restore() set.
    RunSummary run(const OutputSpec& output, const RunCallbacks& callbacks);

    /// Everything the run changes (the engine's, the cell's and the protocol's own state: stage,
    /// its start values, the limit-state watch, the stop and peak bookkeeping, the summary so far),
    /// for a checkpoint taken in the `checkpoint` callback. restore() takes the state saved by
    /// a run of the same scene on the same packing, on a protocol whose engine is prepared; run()
    /// then continues from it.
    void save(const engine::StateWriter& out) const;
    void restore(const engine::StateReader& in);

    /// Makes run() start its first stage from the engine's current state, another run's end
    /// (io::read_final_state), rather than from rest: from the stresses its walls or platens
    /// feel and the current axial strain.
    void start_from_current_state() { from_current_state_ = true; }

    /// Macroscopic state from the measures of a step.
    HistoryRecord record(const engine::StepMeasures& m) const;

    const Cell& cell() const { return cell_; }
    const engine::Engine& engine() const { return engine_; }

private:
    struct Progress; // the run's bookkeeping (peak, snapshots, stopping)

    const Stage& stage() const { return stages_[stage_]; }
    /// Starts stage `i` at the current state.
    void begin_stage(std::size_t i, const Progress& run);
    /// Ends the current stage for `reason`: moves on to the next, or stops the run.
    void end_stage(Progress& run, std::string_view reason, RunSummary& summary);

    /// Ends the current stage for `reason` now if its last row is in the history (the step was
    /// `measured`, or this is the last stage, whose end is always measured), else after one step.
    void request_end(Progress& run, std::string_view reason, bool measured, RunSummary& summary);
    /// The axis controls of the current stage at time t of it (s).
    std::array<AxisControl, 3> controls(double t) const;
    /// Hydrostatic stage: whether every wall holds the target and the forces balance.
    bool hydrostatic_settled(const engine::StepMeasures& m) const;
    /// The largest |σ_w − mean_stress| over the six walls, Pa.
    double largest_wall_error() const;
    /// The stress a hydrostatic stage's tolerances are fractions of, Pa.
    double hydrostatic_scale() const;
    /// Hydrostatic stage: ends it once the hold settled or ran out.
    void check_hydrostatic_stop(Progress& run, bool measured, const engine::StepMeasures& m,
                                RunSummary& summary);
    /// Axial stage: the stop rules of the axial strain, the stresses and the post-peak stress.
    void check_axial_stop(Progress& run, bool measured, RunSummary& summary);
    /// "hydrostatic ramp" or "axial loading"; in a path, the stage's number and kind.
    std::string stage_label() const;
    /// The fraction of the current stage done, for the progress line.
    double stage_fraction(const Progress& run, double t) const;

    /// Whether the faces beside the loading axis are stress-controlled walls (a cell of walls).
    bool lateral_walls() const { return cell_.face((spec_.axis + 1) % 3) == Face::wall; }
    /// Where a hydrostatic ramp's goal stands at time t into the stage, s of its scene rate.
    double ramp_clock(double t) const { return t + ramp_lead_; }
    /// Whether the stage is a hydrostatic ramp that has not reached its goal yet.
    bool ramping(double t) const { return !stage().axial() && ramp_clock(t) < ramp_time_; }
    /// The factor on the ramp's rate over the next step, at time t into the stage.
    double ramp_rate_factor(double t, const Progress& run) const;
    /// Rate control: the factor on the axial rate or the ramp's rate from the latest sample.
    void control_rate(Progress& run) const;
    /// Updates the guards from the latest sample.
    void watch_guards(Progress& run, RunGuards& guards) const;
    /// Adds the unbalanced force ratios of the axial stage that ends to the guards.
    static void close_stage_guards(Progress& run, RunGuards& guards);

    double axial_strain_now() const;
    /// Compressive axial stress and mean lateral stress from the walls or platens, Pa.
    double axial_stress_now() const;
    double lateral_stress_now() const;
    /// The axial stress, or the deviator in a cell of walls (tension positive), Pa.
    double loading_stress_now() const;

    engine::Engine& engine_;
    LoadingSpec spec_;
    std::vector<Stage> stages_;
    Cell cell_;
    std::size_t stage_ = 0;
    // The state at the stage's start: its time and axial strain, each axis' compressive stress
    // (its goal if stress controlled, else the measured stress), the axial stress and deviator.
    double stage_start_time_ = 0, axial_strain_at_stage_start_ = 0;
    std::array<double, 3> start_stress_{};
    double start_axial_stress_ = 0, start_deviator_ = 0;
    double ramp_time_ = 0, ramp_end_time_ = -1;
    // How far the ramp's goal runs ahead of the stage's time, s: the rate control's factor
    // above 1 over the steps of the ramp so far (0 at a constant rate).
    double ramp_lead_ = 0;
    // The current stage's limit-state rule, when it has one (made at its first row).
    std::unique_ptr<LimitStateWatch> limit_watch_;
    std::unique_ptr<Progress> progress_;
    RunSummary summary_;
    bool resumed_ = false;            // restore() set the state run() starts from
    bool from_current_state_ = false; // start_from_current_state()
};

} // namespace tomodem::dem::loading
