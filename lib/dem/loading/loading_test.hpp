#pragma once
// Loading tests on a cubic specimen (physics.md §7): six rigid frictionless walls under servo
// control, or clamped platen layers (as YADE's UniaxialStrainer), driven through the scenes of the
// paper — uniaxial compression (free lateral faces), uniaxial tension (clamped layers),
// hydrostatic compression (a stress ramp on all walls) and triaxial compression (hydrostatic ramp
// to the confining pressure, then axial strain at constant lateral stress) — until a stop
// criterion holds. Stresses and strains here are tension positive.
#include "dem/engine/engine.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::dem::loading {

enum class LoadingType { uniaxial_compression, uniaxial_tension, hydrostatic, triaxial };
enum class Platens { walls, clamped };

const char* loading_name(LoadingType t);

struct LoadingSpec {
    LoadingType type = LoadingType::uniaxial_compression;
    Platens platens = Platens::walls;   // uniaxial compression only; tension is always clamped
    int axis = 2;                       // the loading axis (z)
    double axial_strain_rate = 0;       // 1/s, magnitude
    double confining_pressure = 0;      // Pa: triaxial confinement, or hydrostatic target
    double pressure_rate = 0;           // Pa/s, of the hydrostatic ramp
    double clamped_layer_thickness = 0; // m, 0: two mean radii
    // Stop criteria.
    double stop_axial_strain = 0;                  // magnitude, of the axial phase (from its start)
    std::optional<double> stop_post_peak_fraction; // stop once |σ| < fraction · peak after it
    // The post-peak criterion applies beyond this axial strain of the axial phase, so the
    // transients of the first steps cannot pass for a peak.
    double post_peak_min_strain = 0;
    std::int64_t max_steps = 0; // 0: no limit
    // Holds after a ramp end when every servoed wall is within hold_tolerance of its goal and the
    // unbalanced force ratio is below hold_tolerance, or after max_hold_fraction of the ramp time.
    double hold_tolerance = 0.01;
    double max_hold_fraction = 0.5;
    // Servo: a stress-controlled wall moves at (σ − σ_goal) / (2 n ρ c), the speed whose stress
    // wave is 1/(2n) of the error (ρ c: the specimen's acoustic impedance from its current Voigt
    // modulus and density), so it follows its goal within a few wave transits without shocks.
    double servo_transits = 4;
};

/// One row of the history (docs/formats.md "DEM result"). Voigt order xx, yy, zz, yz, xz, xy.
struct HistoryRecord {
    std::int64_t step = 0;
    double time = 0, time_step = 0;
    std::array<double, 6> strain{}, stress_walls{}, stress_internal{}, wall_position{};
    double unbalanced_force_ratio = 0;
    double boundary_work = 0, elastic = 0, damping = 0, friction = 0, fracture = 0, compaction = 0,
           kinetic = 0;
    std::int64_t links_intact = 0, links_broken_tension = 0, links_broken_shear = 0, contacts = 0;
    int phase = 0; // 0 hydrostatic ramp and hold, 1 axial loading
};

struct RunCallbacks {
    std::function<void(const HistoryRecord&)> history;
    /// Called at each requested snapshot strain (and at the end when asked).
    std::function<void(const engine::Engine&, const HistoryRecord&)> snapshot;
    /// Phase name, fraction of the phase done, a one-line state.
    std::function<void(const std::string&, double, const std::string&)> progress;
    /// Polled every step; true stops the run cleanly (status "interrupted").
    std::function<bool()> interrupted;
};

struct OutputSpec {
    std::int64_t history_interval = 100;  // steps
    std::vector<double> snapshot_strains; // axial strain magnitudes
    bool snapshot_at_end = false;
};

struct RunSummary {
    std::string status = "completed"; // or "interrupted"
    std::string stop_reason;
    std::int64_t steps = 0;
    double time = 0;
    double peak_stress = 0;    // the largest |axial stress| (|q| for triaxial), Pa
    double strain_at_peak = 0; // axial strain there
    HistoryRecord last;
};

class LoadingTest {
public:
    /// Sets walls or clamps on the engine's spheres; `mean_radius` sizes the default clamped
    /// layer.
    LoadingTest(engine::Engine& engine, const LoadingSpec& spec, double mean_radius);

    RunSummary run(const OutputSpec& output, const RunCallbacks& callbacks);

    /// Macroscopic state from the measures of a step.
    HistoryRecord record(const engine::StepMeasures& m) const;

    double initial_length(int axis) const { return length0_[static_cast<std::size_t>(axis)]; }

private:
    enum class Face { free, wall, platen };
    void set_wall_velocities();
    /// Current length along `a`, from `m` (a measured step) or the engine's current state.
    double current_length(int a, const engine::StepMeasures* m) const;
    std::array<double, 3> lengths(const engine::StepMeasures* m) const;
    /// L_a0: the initial length, or the initial distance between the clamped layers' centroids.
    double reference_length(int a) const;
    /// σ_aa from the walls or platens, tension positive (0 on a free face).
    double normal_stress(int a, const std::array<double, 3>& length,
                         const engine::StepMeasures* m) const;
    double axial_strain_now() const;
    double axial_stress_now() const;
    double lateral_stress_now() const;
    double face_area(int axis) const;

    engine::Engine& engine_;
    LoadingSpec spec_;
    std::array<Face, 3> face_{};
    std::array<double, 3> length0_{};       // m
    std::array<double, 3> fitted_strain_{}; // latest fitted normal strains of free axes
    double platen_gauge0_ = 0;              // distance between the clamped layers' centroids, m
    int phase_ = 0;
    double phase_start_time_ = 0, ramp_end_time_ = -1;
    double axial_strain_at_phase_start_ = 0;
    double goal_stress_ = 0; // compressive magnitude on servoed walls, Pa
    double impedance_ = 0;   // ρ c of the specimen, Pa·s/m
    double wave_speed_ = 0;  // c, m/s
    void update_impedance();
};

} // namespace tomodem::dem::loading
