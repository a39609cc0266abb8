// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The explicit time stepping of rigid spheres (docs/model.md, "Time integration"): a force pass
// through the interaction model, a gather of forces and torques per sphere (in a fixed order, so
// results do not depend on the number of threads), frictionless walls, Cundall non-viscous damping
// and a leap-frog update of translations and, when some law transmits shear, rotations. The time
// step follows the current tangent stiffnesses (links, contacts in their K_N3 branch, walls) with a
// safety factor; contacts are searched on a cell grid with a Verlet skin, and not at all while no
// link has broken and no unlinked pair can have closed its gap.
#include "dem/engine/interaction_model.hpp"
#include "dem/engine/strain_fit.hpp"
#include "dem/engine/walls.hpp"
#include "dem/laws/wall_contact.hpp"

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>

namespace tomodem::dem::engine {

/// The numerical settings of the time integration (the scene's [numerics]; these defaults are
/// the scene file's).
struct IntegrationSettings {
    /// The largest s the scene accepts: a stiff case lost its energy balance at 1.0, and the
    /// deep consolidation of the tests holds at 0.9 (docs/model.md, "Time integration").
    static constexpr double largest_time_step_safety = 0.9;

    double damping = 0.3;                   // Cundall λ_d
    double time_step_safety = 0.4;          // s in dt = s √2 min √(m/K)
    std::optional<double> forced_time_step; // s; checked against the critical step
    std::int64_t time_step_interval = 10;   // steps between time-step updates
    /// Quasi-static runs: at the start, each sphere whose own critical step is below the median
    /// of all spheres' gets its inertia scaled up to reach it (docs/model.md, "Time
    /// integration"), so the smallest, stiffest spheres no longer set the step.
    bool density_scaling = false;
};

struct EngineOptions : IntegrationSettings {
    double verlet_skin = 0; // m
    int loading_axis = 2;   // axis of the clamped platens
    Vec3 escape_low = Vec3::Constant(-INFINITY), escape_high = Vec3::Constant(INFINITY);
    /// The wall contact law of each phase code (laws/wall_contact.hpp), k_w being the sphere's
    /// Particles::wall_stiffness. Empty: linear contacts, k_w h.
    std::vector<laws::WallContactLaw> wall_law_by_phase;
};

/// The spheres within the skin of one wall (ascending).
struct WallContacts {
    std::vector<std::int32_t> sphere;
    // 1 where the last time-step update counted the contact's stiffened slope.
    std::vector<std::uint8_t> stiffened_counted;
};

/// The state at the start of a step (positions x_n, forces F_n), gathered when asked.
struct StepMeasures {
    std::int64_t step = 0;
    double time = 0;      // s
    double time_step = 0; // s
    double kinetic = 0;   // J, mean of the half-step values around this step
    // Mean |net force| on free spheres over the mean |interaction force|.
    double unbalanced_force_ratio = 0;
    InteractionEnergies interactions;
    InteractionCounts counts;
    double wall_elastic = 0;  // J, in the wall contacts
    double boundary_work = 0; // J, by walls and platens so far
    double damping = 0;       // J, dissipated by numerical damping so far
    // −Σ_pairs F ⊗ (x_b − x_a) + Σ_wall contacts f ⊗ (x_c − x_p), symmetrised, N·m: divided by the
    // specimen volume, the Love–Weber mean stress, tension positive.
    Eigen::Matrix3d stress_moment = Eigen::Matrix3d::Zero();
    // Least-squares homogeneous strain (symmetric displacement gradient) of the free spheres.
    Eigen::Matrix3d fitted_strain = Eigen::Matrix3d::Zero();
    // The same over the gauge spheres (set_gauge_spheres): the strain of the specimen's middle,
    // as gauges glued on a real specimen measure it, away from walls and platens.
    Eigen::Matrix3d gauge_strain = Eigen::Matrix3d::Zero();
    std::array<double, 6> wall_position{}, wall_force{};
    std::array<double, 2> platen_reaction{}, platen_displacement{};
};

class Engine {
public:
    Engine(Particles particles, std::unique_ptr<InteractionModel> model, EngineOptions options);

    /// Builds the neighbour lists and the first time step for the walls and clamps set so far
    /// (done by the first step() otherwise).
    void prepare();

    /// One step; throws std::runtime_error if the motion went unstable: a non-finite position, or
    /// a sphere that leaves the escape box faster than a tenth of its radius per step. A slower
    /// one is a fragment thrown out of the specimen (a brittle failure's spalling): it is parked
    /// where it left, out of the motion and the neighbour search, and its kinetic energy is
    /// counted with the damping, since it leaves the system.
    StepMeasures step(bool measure);

    const Particles& particles() const { return p_; }
    Particles& particles() { return p_; }
    const InteractionModel& model() const { return *model_; }
    WallSet& walls() { return walls_; }
    const WallSet& walls() const { return walls_; }
    const WallContacts& wall_contacts(int wall) const {
        return wall_contacts_[static_cast<std::size_t>(wall)];
    }
    /// The compressive force of sphere i's contact with wall w at the current positions, N (0
    /// when apart; the law is elastic, so the state is the overlap alone).
    double wall_contact_force(int w, std::size_t i) const;
    /// Axial velocities of the two clamped platens (low, high), m/s.
    std::array<double, 2>& platen_velocity() { return platen_velocity_; }
    /// Axial force the specimen exerts on each platen's clamped spheres, N (sum of the
    /// interaction forces on them along the loading axis).
    const std::array<double, 2>& platen_reaction() const { return platen_reaction_; }
    const std::array<double, 2>& platen_displacement() const { return platen_displacement_; }

    double time() const { return time_; }
    double time_step() const { return dt_; }
    double critical_time_step() const { return dt_critical_; }
    /// Σ scaled masses / Σ masses − 1 (0 without density scaling), and how many spheres were
    /// scaled; set by prepare().
    double mass_increase() const { return mass_increase_; }
    std::size_t inertia_scaled_spheres() const { return inertia_scaled_; }
    std::int64_t steps() const { return steps_; }
    bool contact_detection_active() const { return detection_active_; }
    /// The fragments parked so far (see step()), the kinetic energy they took with them, J, and
    /// the fastest one's speed, m/s.
    std::size_t ejected_spheres() const;
    double ejected_kinetic_energy() const { return ejected_energy_; }
    double ejected_max_speed() const { return ejected_max_speed_; }

    /// The spheres whose displacements give StepMeasures::gauge_strain (at least four, not all
    /// in one plane; throws InputError otherwise).
    void set_gauge_spheres(std::vector<std::int32_t> spheres);
    const StrainFit& gauges() const { return gauges_; }

    /// The state a run resumes from (io/checkpoint.hpp): the spheres' motion and scaled inertia,
    /// the walls and platens, the counters, time step and energies, the neighbour bookkeeping
    /// and the interaction model's state. restore() needs an engine built and prepared as the
    /// saved one was (same scene, packing and gauges); what prepare() derives from those alone
    /// (gauges, the strain fit, the clamped layers) is not saved.
    void save(const StateWriter& out) const;
    void restore(const StateReader& in);

    /// Σ k_n D² / 3 over the interactions, with their current tangent normal stiffness, N·m:
    /// divided by the specimen volume, the kinematic (Voigt) estimate of its normal modulus.
    double voigt_stiffness_moment() const;

private:
    /// Recomputes the critical time step and the step used; throws if a fixed step exceeds it.
    void update_time_step();
    /// Sphere i's own critical step √(min(m/K_w, I/K_r)) over its axes, s (before the √2).
    double sphere_critical_step(std::size_t i);
    void scale_inertia();
    void rebuild_gather();
    void rebuild_neighbours();
    /// The wall contact forces at the current positions; true if a contact stiffened before
    /// the time step counted it.
    bool wall_pass();
    double wall_overlap(int w, std::size_t sphere) const;
    const laws::WallContactLaw& wall_law(std::size_t sphere) const;
    /// Index of a sphere in wall w's contacts (it must be near the wall).
    std::size_t wall_contact_index(int w, std::size_t sphere) const;
    void measure_state(StepMeasures& out) const;
    /// Parks sphere i, thrown out of the specimen (see step()).
    void eject(std::size_t i);
    bool ejected(std::size_t i) const { return !ejected_.empty() && ejected_[i] != 0; }
    /// The fitted strain's spheres: the free ones that were not thrown out.
    void fit_free_spheres();
    Eigen::Matrix3d stress_moment() const;

    Particles p_;
    std::unique_ptr<InteractionModel> model_;
    EngineOptions o_;
    WallSet walls_;
    std::array<double, 6> wall_previous_force_{}, wall_previous_move_{};
    std::array<double, 2> platen_velocity_{0, 0}, platen_reaction_{0, 0},
        platen_previous_reaction_{0, 0}, platen_previous_move_{0, 0}, platen_displacement_{0, 0};

    double time_ = 0, dt_ = 0, dt_previous_ = 0, dt_critical_ = 0;
    std::int64_t steps_ = 0, next_time_step_update_ = 0;
    double boundary_work_ = 0;
    double mass_increase_ = 0;
    std::size_t inertia_scaled_ = 0;

    // Gather: interactions are sorted by `first`, so each sphere's first-side interactions are a
    // range; the second side is a CSR list.
    std::uint64_t gathered_version_ = ~std::uint64_t(0);
    std::vector<std::int32_t> first_start_, second_start_, second_items_;

    // Verlet lists: positions at the last build, walls each sphere is near, clamped spheres.
    std::vector<Vec3> reference_position_;
    std::array<double, 6> reference_wall_position_{};
    std::vector<std::uint8_t> near_walls_; // bit w: within the skin of wall w
    std::array<WallContacts, 6> wall_contacts_;
    std::array<std::vector<std::int32_t>, 2> clamped_;
    std::vector<double> clamp_force_; // axial net force on clamped spheres, N
    StrainFit free_spheres_, gauges_; // the fitted and the gauge strains
    bool prepared_ = false;
    bool detection_active_ = false;
    // Tangent stiffnesses per interaction, kept between time-step updates to avoid reallocating.
    mutable std::vector<double> tangent_normal_, tangent_shear_, tangent_rolling_;
    double dormant_gap_ = INFINITY; // smallest unlinked gap at the start, m
    double dormant_travel_ = 0;     // bound on any sphere's travel since the start, m
    double max_displacement_ = 0;   // since the last build, m
    // 1 for a parked fragment; empty until the first.
    std::vector<std::uint8_t> ejected_;
    double ejected_energy_ = 0, ejected_max_speed_ = 0;
};

} // namespace tomodem::dem::engine
