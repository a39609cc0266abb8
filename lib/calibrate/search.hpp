// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The bounded one-parameter search that steps 4 and the ITZ step share: a measure that rises
// (or falls) with one micro-parameter is matched to its target by a bracketed root search
// (Boost.Math bracket_and_solve_root, TOMS 748), and a search that cannot match ends with why:
// the parameter left its range, the measure stopped following it, or the measure jumps across
// the target between two values of the parameter closer than the search can tell apart.
#include <functional>
#include <utility>
#include <vector>

namespace tomodem::calibrate {

/// Whether the last three of a search's measured values lie on one side of `target` within
/// `tolerance` (a fraction of the target) of each other: the measure no longer follows the
/// parameter searched (another mechanism sets it), so no value of it reaches the target.
bool stalled_on_one_side(const std::vector<double>& measured, double target, double tolerance);

struct BracketedMatch {
    enum class Outcome {
        matched,      // `x` gives the target within the tolerance
        out_of_reach, // the parameter left [lowest, highest], or the measure stalled on one side
        jump,         // the measure jumps across the target between below_x and above_x
        too_many_runs,
    } outcome = Outcome::matched;
    double x = 0;                                // the match, or the last parameter run
    std::vector<std::pair<double, double>> runs; // (parameter, measure), in the order run
    // A jump's two sides: the closest runs below and above the target.
    double below_x = 0, below_measure = 0, above_x = 0, above_measure = 0;
};

struct SearchRange {
    double lowest = 0, highest = 0; // the parameter's range
    bool rising = true;             // whether the measure rises with the parameter
    double growth = 1.3;            // the factor by which a bracket grows from the start
};

/// Finds the parameter at which `measure` is within `tolerance` (relative) of `target`, from
/// `start`, in `range`, in at most `max_runs` calls of `measure`, which may throw to end the
/// search. The bracket is searched until it is narrower than a tenth of the tolerance (relative
/// to the parameter); if its middle does not match either, the measure jumps there.
BracketedMatch bracketed_match(const std::function<double(double)>& measure, double start,
                               const SearchRange& range, double target, double tolerance,
                               int max_runs);

} // namespace tomodem::calibrate
