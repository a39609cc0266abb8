// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The discrete model of the paper (§3): cohesive links created at t = 0 and contacts that appear
// during the run, each with the normal law of laws/link_normal.hpp (links) or
// laws/normal_compression.hpp (contacts) and the shear law of laws/shear_mohr_coulomb.hpp, with
// parameters per interaction type (model/parameters.hpp).
// A link that breaks keeps its interaction as a contact with reference distance D_init and its
// compaction history (docs/model.md, "Links that break"); its shear force is cut to the contact
// limit and the elastic energy this releases counts as fracture. Contacts between spheres never
// linked use R_a + R_b (or their distance, if they already overlap when found, so they start
// unloaded). The force pass is compiled for the features the scene uses (shear, breakage,
// compaction), so a purely elastic scene runs none of the rest. Contacts (not links) may resist
// rolling (laws/rolling_resistance.hpp), an extension the paper's model does not have.
#include "dem/engine/interaction_model.hpp"
#include "dem/laws/link_normal.hpp"
#include "dem/laws/rolling_resistance.hpp"
#include "dem/laws/shear_mohr_coulomb.hpp"
#include "dem/model/parameters.hpp"

#include <array>

namespace tomodem::dem::model {

enum InteractionState : std::uint8_t {
    link = 0,              // intact cohesive link
    broken_in_tension = 1, // ex-link, now a contact
    broken_in_shear = 2,   // ex-link, now a contact
    contact = 3            // contact between spheres that were never linked
};

/// The laws' constants of one interaction type; each interaction scales them by its K_N, S_int
/// and reference distance.
struct PairLaw {
    double shear_ratio = 0, kn2_ratio = 1, kn3_ratio = 1;
    double compaction_onset_strain = INFINITY, consolidation_strain = INFINITY;
    double tensile_strength = INFINITY, softening = 0;
    double cohesion = INFINITY, residual_cohesion = 0;
    double tan_link_friction = 0, tan_contact_friction = 0;
    double rolling_stiffness_ratio = 0, rolling_friction = 0;
    laws::CohesionReading reading = laws::CohesionReading::contact_cohesion;

    laws::CompressionParameters compression(double kn, double d_ref) const {
        return {kn, kn2_ratio * kn, kn3_ratio * kn, compaction_onset_strain * d_ref,
                consolidation_strain * d_ref};
    }
    laws::TensionParameters tension(double kn, double area) const {
        return {kn, tensile_strength * area, softening};
    }
    laws::ShearParameters shear(double kn, double area) const {
        return {shear_ratio * kn,  cohesion * area,      residual_cohesion * area,
                tan_link_friction, tan_contact_friction, reading};
    }
    laws::RollingParameters rolling(double kn, double ra, double rb) const {
        return laws::rolling_parameters(rolling_stiffness_ratio, rolling_friction, shear_ratio * kn,
                                        ra, rb);
    }
};

class ConcreteModel final : public engine::InteractionModel {
public:
    /// Links between the given pairs (a < b), at their current distance.
    ConcreteModel(const ModelParameters& parameters, const engine::Particles& p,
                  const std::vector<engine::Pair>& links);

    const engine::InteractionList& list() const override { return list_; }
    std::uint64_t structure_version() const override { return version_; }
    bool transmits_shear() const override { return shear_; }
    bool can_break() const override { return breakable_; }
    engine::ForcePassEvents compute_forces(const engine::Particles& p, double dt) override;
    void tangent_stiffness(const engine::Particles& p, std::vector<double>& normal,
                           std::vector<double>& shear, std::vector<double>& rolling) const override;
    void add_contacts(const std::vector<engine::Pair>& pairs, const engine::Particles& p) override;
    void remove_separated_contacts(const engine::Particles& p, double gap) override;
    void save(const engine::StateWriter& out) const override;
    void restore(const engine::StateReader& in) override;
    engine::InteractionMeasures measure(const engine::Particles& p) const override;

    // Inspection, for snapshots and tests.
    InteractionState state(std::size_t k) const { return InteractionState(state_[k]); }
    PairType type(std::size_t k) const { return PairType(type_[k]); }
    double reference_distance(std::size_t k) const { return d_ref_[k]; }
    double normal_stiffness(std::size_t k) const { return kn_[k]; }
    double cross_section(std::size_t k) const { return area_[k]; }
    const engine::Vec3& shear_force(std::size_t k) const { return shear_force_[k]; }
    /// F_N at the current positions (compression positive), from the state, without changing it.
    double normal_force(const engine::Particles& p, std::size_t k) const;
    /// Tensile damage of a link, u* / u_r in [0, 1] (1 once broken in tension).
    double tensile_damage(std::size_t k) const;
    const PairLaw& law(PairType t) const { return laws_[t]; }

private:
    template <bool Shear, bool Breakable, bool Compaction>
    engine::ForcePassEvents compute(const engine::Particles& p, double dt);
    /// The rolling couple of contact k updated over the step; returns the energy it dissipated.
    double roll(std::size_t k, const PairLaw& law, const engine::Vec3& normal, double fn,
                const engine::Vec3* w, const double* radius, double dt);
    void append(std::int32_t a, std::int32_t b, InteractionState s, double d_ref,
                const engine::Particles& p);
    void sort_by_pair();
    /// Calls f(name, column) on every per-interaction column (the list's and the laws' state),
    /// so that sorting, removal and checkpoints never forget one.
    template <class Self, class F> static void for_each_column(Self& self, F&& f) {
        f("first", self.list_.first);
        f("second", self.list_.second);
        f("force", self.list_.force);
        f("moment", self.list_.moment);
        if (self.rolling_)
            f("couple", self.list_.couple);
        f("type", self.type_);
        f("state", self.state_);
        f("reference_distance", self.d_ref_);
        f("normal_stiffness", self.kn_);
        f("cross_section", self.area_);
        f("compaction_delta_max", self.delta_max_);
        f("tension_u_max", self.u_max_);
        f("shear_force", self.shear_force_);
        f("friction_work", self.friction_work_);
        f("rupture_release", self.rupture_release_);
        f("compaction_before_rupture", self.compaction_before_rupture_);
    }

    ModelParameters parameters_;
    std::array<PairLaw, pair_type_count> laws_;
    bool shear_ = false, breakable_ = false, compaction_ = false;
    bool rolling_ = false; // some contacts resist rolling (list_.couple is their couple)

    engine::InteractionList list_;
    std::vector<std::uint8_t> type_, state_;
    std::vector<double> d_ref_;     // D_init of links and ex-links, reference of contacts, m
    std::vector<double> kn_;        // K_N, N/m
    std::vector<double> area_;      // S_int, m²
    std::vector<double> delta_max_; // compaction history, m
    std::vector<double> u_max_;     // tension history, m
    std::vector<engine::Vec3> shear_force_; // on `second`, N
    std::vector<double> friction_work_;     // dissipated by slip and rolling slip, J
    std::vector<double> rupture_release_;   // elastic energy released at rupture, J
    // Compaction work of a sheared link rebased to its touching distance, J: the contact's
    // compaction history starts again from there.
    std::vector<double> compaction_before_rupture_;
    double retired_friction_ = 0, retired_compaction_ = 0; // of removed contacts, J
    std::vector<engine::Vec3> zero_spins_;                 // the spins of spheres without rotations
    std::uint64_t version_ = 0;
};

} // namespace tomodem::dem::model
