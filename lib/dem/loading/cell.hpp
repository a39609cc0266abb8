// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The loading cell around a cubic specimen (docs/model.md, "Loading"): on each axis the faces
// carry rigid frictionless walls, clamped platen layers (as YADE's UniaxialStrainer) or nothing.
// The cell measures what the apparatus measures — lengths between walls or layers, forces over
// current face areas, and the strain of the specimen's middle, as strain gauges on a real
// specimen do (the spheres farther than a margin from every face: their least-squares
// homogeneous strain does not depend on how stiff the walls are nor on how the platens hold the
// ends) — and drives its walls and platens: an axis is either strain controlled
// (its walls or platens move at a strain rate of the initial length) or stress controlled (its
// walls follow a goal stress under servo control). Stresses here are tension positive;
// compressive goals are magnitudes.
//
// The servo is proportional-integral. Two walls closing an axis at 2v change the stress they
// feel at 2 G v, G = 1 / (L/M + A (1/k_lo + 1/k_hi)) the stiffness of the specimen (modulus M,
// length L) in series with the walls' contacts (k_lo, k_hi: their summed contact stiffnesses,
// A the face area), so a wall is an integrator. The proportional term, v = e / (2 G τ) for an
// error e, follows a goal within τ = n L / c (n wave transits) but lags a goal that moves, or a
// specimen that swells under the axial loading, by τ times its rate. The integral term, I/T_i
// with I = ∫e dt and T_i = 4τ (critical damping of the loop), removes that lag; it stops
// integrating while the speed is at its bound (1 % of c), so it does not wind up in a shock.
#include "dem/engine/engine.hpp"

#include <array>

namespace tomodem::dem::loading {

enum class Face { free, wall, platen };

/// What the cell does on one axis during a step.
struct AxisControl {
    enum class Mode { stress, strain_rate } mode = Mode::stress;
    double goal_stress = 0; // compressive magnitude, Pa (stress mode)
    double strain_rate = 0; // 1/s of the initial length, compression positive (strain mode)
};

class Cell {
public:
    /// Sets walls (or clamps) on the engine's spheres: `faces[a]` for axis a, with clamped
    /// layers of `clamped_layer_thickness` (m) on a platen axis, and the gauges on the spheres
    /// whose centres lie `gauge_margin` (m) inside every face, or a quarter of the axis if that
    /// is less, and outside the clamped layers. Throws InputError if a layer holds no sphere or the
    /// gauges too few. `servo_transits` is n of the servo (see LoadingSpec).
    Cell(engine::Engine& engine, const std::array<Face, 3>& faces, int axis,
         double clamped_layer_thickness, double gauge_margin, double servo_transits);

    /// Spheres carrying the gauges, and whether they are every free sphere because the middle
    /// held fewer than min_gauge_spheres.
    std::size_t gauge_count() const { return gauge_count_; }
    bool gauges_cover_whole_specimen() const { return gauges_whole_; }
    static constexpr std::size_t min_gauge_spheres = 20;

    Face face(int a) const { return face_[static_cast<std::size_t>(a)]; }
    int axis() const { return axis_; } // the loading axis
    /// Current length along `a`, from `m` (a measured step) or the engine's current state.
    double length(int a, const engine::StepMeasures* m) const;
    std::array<double, 3> lengths(const engine::StepMeasures* m) const;
    /// L_a0: the initial length, or the initial distance between the clamped layers' centroids.
    double reference_length(int a) const;
    double initial_length(int a) const { return length0_[static_cast<std::size_t>(a)]; }
    /// σ_aa from the walls or platens, tension positive (0 on a free face).
    double normal_stress(int a, const std::array<double, 3>& length,
                         const engine::StepMeasures* m) const;
    double face_area(int a) const;
    /// Compressive stress on wall `w` over the current face area, Pa.
    double wall_stress(int w) const;

    /// Keeps the latest fitted strains of the free axes, which give the free faces' lengths.
    void observe(const engine::StepMeasures& m);
    /// Refreshes the specimen's modulus and wave speed (servo gain) from its current Voigt
    /// modulus.
    void update_modulus();
    /// T_i of the servo on the longest axis, s.
    double servo_integral_time() const;
    /// Wall and platen velocities of the next step, which lasts `dt` (s).
    void drive(const std::array<AxisControl, 3>& control, double dt);
    /// The largest |σ − σ_goal| / σ_goal over the stress-controlled walls with a goal in the
    /// latest drive (0 if none), from the wall forces it saw.
    double goal_error() const { return goal_error_; }
    /// The largest |I/T_i| / σ_goal in the latest drive, I the mean of an axis' two wall
    /// integrals: the walls still close or open to follow a change of their goal while it is
    /// not small.
    double integral_share() const { return integral_share_; }

    /// The servo's state and the latest measures it drives from (for a checkpoint; what the
    /// constructor derives from the spheres is not saved).
    void save(const engine::StateWriter& out) const;
    void restore(const engine::StateReader& in);

private:
    engine::Engine& engine_;
    int axis_;
    double servo_transits_;
    std::array<Face, 3> face_{};
    std::array<double, 3> length0_{};       // m
    std::array<double, 3> fitted_strain_{}; // latest fitted normal strains of free axes
    double platen_gauge0_ = 0;              // distance between the clamped layers' centroids, m
    std::size_t gauge_count_ = 0;
    bool gauges_whole_ = false;
    /// τ = n L / c of an axis of length L, s.
    double servo_time(double length) const;
    /// G of axis `a` (see above), Pa/m.
    double closure_stiffness(int a, double area) const;

    double modulus_ = 0;                     // M of the specimen, Pa
    double wave_speed_ = 0;                  // c = √(M/ρ), m/s
    std::array<double, 6> servo_integral_{}; // ∫(σ − σ_goal) dt of each wall, Pa·s
    double goal_error_ = 0, integral_share_ = 0;
};

} // namespace tomodem::dem::loading
