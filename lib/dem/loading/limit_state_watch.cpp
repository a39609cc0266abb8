// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/loading/limit_state_watch.hpp"

#include "core/error.hpp"
#include "curves/curve.hpp"
#include "dem/engine/state_io.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tomodem::dem::loading {

void append_row(curves::TestHistory& history, const HistoryRecord& row) {
    history.step.push_back(row.step);
    history.time_s.push_back(row.time);
    history.strain.push_back(row.strain_gauges);
    history.stress_pa.push_back(row.stress_walls);
    history.phase.push_back(static_cast<std::int64_t>(row.phase));
}

LimitStateWatch::LimitStateWatch(StageKind kind, bool unload, int axis,
                                 const HistoryRecord& start) {
    const bool triaxial = kind == StageKind::triaxial_compression;
    history_.source = "the running stage";
    history_.loading = triaxial ? curves::Loading::triaxial
                       : unload ? curves::Loading::uniaxial_tension
                                : curves::Loading::uniaxial_compression;
    history_.axial_axis = axis;
    needs_transition_ = !unload;
    if (triaxial) {
        double lateral = 0;
        for (int a = 0; a < 3; ++a)
            if (a != axis)
                lateral -= 0.5 * start.stress_walls[static_cast<std::size_t>(a)];
        history_.confining_pressure_pa = std::max(lateral, 0.0);
    }
    // The start row is the end of the ramp before the stage (phase 0): where the analysis
    // measures the stage's strains from.
    add(start);
    history_.phase.back() = 0;
}

void LimitStateWatch::add(const HistoryRecord& row) {
    append_row(history_, row);
    history_.phase.back() = 1; // the analysis' code for the loading rows, whatever the stage
}

bool LimitStateWatch::reached() {
    const std::size_t n = history_.size();
    if (reached_ || n < analysed_rows_ + std::max<std::size_t>(16, analysed_rows_ / 64))
        return reached_;
    analysed_rows_ = n;
    curves::LimitStates states;
    try {
        states = curves::find_limit_states(history_, curves::to_compression_positive(history_),
                                           curves::LimitStateOptions{});
    } catch (const InputError&) {
        return false; // too few rows in the loading yet
    } catch (const std::invalid_argument&) {
        return false; // rows without a strain change yet: no fit
    }
    const bool found = curves::limit_reached(states.limit_kind) &&
                       (!needs_transition_ || states.transition.has_value());
    // The axial strain from the start of the loading, as the analysis measures it.
    const auto axis = static_cast<std::size_t>(history_.axial_axis);
    const double strain =
        std::abs(history_.strain.back()[axis] - history_.strain[states.loading_start_row][axis]);
    if (!found)
        found_at_strain_ = -1; // q went past what looked like a limit: watch again
    else if (found_at_strain_ < 0)
        found_at_strain_ = strain;
    reached_ = found && strain >= (1 + limit_confirmation) * found_at_strain_;
    return reached_;
}

void LimitStateWatch::save(const engine::StateWriter& out) const {
    out.put("confining_pressure", history_.confining_pressure_pa);
    out.put("step", history_.step);
    out.put("time", history_.time_s);
    std::vector<double> strain, stress;
    for (std::size_t i = 0; i < history_.size(); ++i) {
        strain.insert(strain.end(), history_.strain[i].begin(), history_.strain[i].end());
        stress.insert(stress.end(), history_.stress_pa[i].begin(), history_.stress_pa[i].end());
    }
    out.put("strain", strain);
    out.put("stress", stress);
    out.put("phase", history_.phase);
    out.put("analysed_rows", analysed_rows_);
    out.put("found_at_strain", found_at_strain_);
    out.put("reached", reached_);
}

void LimitStateWatch::restore(const engine::StateReader& in) {
    in.get("confining_pressure", history_.confining_pressure_pa);
    in.get("step", history_.step);
    const std::size_t n = history_.step.size();
    in.get("time", history_.time_s, n);
    in.get("phase", history_.phase, n);
    std::vector<double> strain, stress;
    in.get("strain", strain, 6 * n);
    in.get("stress", stress, 6 * n);
    history_.strain.assign(n, {});
    history_.stress_pa.assign(n, {});
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < 6; ++c) {
            history_.strain[i][c] = strain[6 * i + c];
            history_.stress_pa[i][c] = stress[6 * i + c];
        }
    in.get("analysed_rows", analysed_rows_);
    in.get("found_at_strain", found_at_strain_);
    in.get("reached", reached_);
}

} // namespace tomodem::dem::loading
