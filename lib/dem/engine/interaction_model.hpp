// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The one door between the engine and the laws. The engine (integrator, neighbour search, time
// step, walls) calls these hooks once per pass; a model loops over its interactions with its laws
// inlined (no virtual call per interaction) and writes forces into its InteractionList.
#include "dem/engine/interaction_list.hpp"
#include "dem/engine/neighbour_grid.hpp"

#include <cstdint>
#include <vector>

namespace tomodem::dem::engine {

class StateWriter;
class StateReader;

/// Energies held or dissipated by the interactions, J.
struct InteractionEnergies {
    double elastic = 0;    // recoverable, in normal and shear springs
    double friction = 0;   // dissipated by slip, cumulative
    double fracture = 0;   // dissipated by tensile softening and released at rupture, cumulative
    double compaction = 0; // dissipated by irreversible compaction, cumulative
};

struct InteractionCounts {
    std::int64_t links_intact = 0;
    std::int64_t links_broken_tension = 0;
    std::int64_t links_broken_shear = 0;
    std::int64_t contacts = 0; // interactions without a link that carry a force
};

/// What a measured step records of the interactions.
struct InteractionMeasures {
    InteractionEnergies energies;
    InteractionCounts counts;
};

/// What one force pass reports.
struct ForcePassEvents {
    bool broke = false;     // a link broke
    bool stiffened = false; // an interaction entered a stiffer branch (time step to update)
};

class InteractionModel {
public:
    virtual ~InteractionModel() = default;

    virtual const InteractionList& list() const = 0;
    /// Changes whenever interactions are added, removed or reordered.
    virtual std::uint64_t structure_version() const = 0;

    /// True if some law has a shear spring (so spheres need rotations).
    virtual bool transmits_shear() const = 0;
    /// True if some interaction can break (so contacts may appear where links were).
    virtual bool can_break() const = 0;

    /// Forces at the current positions; `dt` is the step that brought the spheres there.
    virtual ForcePassEvents compute_forces(const Particles& p, double dt) = 0;

    /// Per interaction, the normal and shear tangent stiffness the next steps may use (N/m), and
    /// the rolling stiffness of its couple (N·m/rad; left empty when no interaction has one),
    /// zero for an interaction that carries nothing.
    virtual void tangent_stiffness(const Particles& p, std::vector<double>& normal,
                                   std::vector<double>& shear,
                                   std::vector<double>& rolling) const = 0;

    /// New contacts between spheres that touch or may soon touch (pairs not in the list yet).
    virtual void add_contacts(const std::vector<Pair>& pairs, const Particles& p) = 0;
    /// Drops contacts that never were links and are further apart than `gap` (m).
    virtual void remove_separated_contacts(const Particles& p, double gap) = 0;

    /// Every interaction with its law state, for a checkpoint (Engine::save); restore() takes
    /// the state saved by a model built from the same scene and packing.
    virtual void save(const StateWriter& out) const = 0;
    virtual void restore(const StateReader& in) = 0;

    /// Energies and counts in one pass, for a measured step.
    virtual InteractionMeasures measure(const Particles& p) const = 0;
};

} // namespace tomodem::dem::engine
