// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The limit-state stop rule of an axial stage (docs/model.md, "Stopping at the limit state"):
// the stage's history rows so far, analysed as extract-curves analyses a result
// (curves::find_limit_states, default options), show its limit state — a peak or a plateau of
// q and, in compression, the contractancy–dilatancy transition. So a test stops where the
// analysis of its result will find the limit state, not at a fixed strain.
#include "curves/history.hpp"
#include "curves/limit_states.hpp"
#include "dem/loading/protocol.hpp"

#include <cstddef>

namespace tomodem::dem::loading {

/// Appends `row` to `history` as extract-curves reads a result's row: the gauges' strain and the
/// walls' stress, with the row's phase.
void append_row(curves::TestHistory& history, const HistoryRecord& row);

/// A limit state stops the stage only once the axial strain has grown by this fraction since
/// the rows first showed it, and they still show one: after a burst of link failures q may
/// harden past a peak again (650 MPa), and a recovery that looked like a plateau may soften
/// after all (50 MPa) (docs/model.md, "Stopping at the limit state"). The same fraction as
/// curves::LimitStateOptions::plateau_tail.
inline constexpr double limit_confirmation = 0.25;

class LimitStateWatch {
public:
    /// Watches a stage of `kind` (uniaxial or triaxial compression, or uniaxial tension when
    /// `unload`) on `axis` that starts at row `start`; a triaxial stage is analysed as a triaxial
    /// test at the lateral stress it starts from.
    LimitStateWatch(StageKind kind, bool unload, int axis, const HistoryRecord& start);

    /// Adds a measured row of the stage.
    void add(const HistoryRecord& row);

    /// Whether the rows so far show the limit state. The rows are analysed again once they grew
    /// by 16 or by a 64th, so the rule costs a small fraction of a run.
    bool reached();

    /// The rows so far and where the analysis stands, for a checkpoint; restore() takes what a
    /// watch of the same stage saved.
    void save(const engine::StateWriter& out) const;
    void restore(const engine::StateReader& in);

private:
    curves::TestHistory history_;
    std::size_t analysed_rows_ = 0;
    // The axial strain at which the rows first showed the limit state now shown (-1: none).
    double found_at_strain_ = -1;
    bool needs_transition_ = true;
    bool reached_ = false;
};

} // namespace tomodem::dem::loading
