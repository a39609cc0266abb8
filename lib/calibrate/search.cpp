// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/search.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>

namespace tomodem::calibrate {

bool stalled_on_one_side(const std::vector<double>& measured, double target, double tolerance) {
    if (measured.size() < 3)
        return false;
    const auto [lo, hi] = std::minmax_element(measured.end() - 3, measured.end());
    return (*lo - target) * (*hi - target) > 0 && *hi - *lo < tolerance * target;
}

BracketedMatch bracketed_match(const std::function<double(double)>& measure, double start,
                               const SearchRange& range, double target, double tolerance,
                               int max_runs) {
    BracketedMatch out;
    std::vector<double> seen;
    struct End {
        BracketedMatch::Outcome outcome;
    };
    auto within = [&](double m) { return std::abs(m / target - 1) <= tolerance; };
    auto error = [&](double x) {
        if (x < range.lowest || x > range.highest)
            throw End{BracketedMatch::Outcome::out_of_reach};
        // TOMS 748 may ask for a point it was given or has run: the measure is not run twice.
        for (const auto& [x_run, m] : out.runs)
            if (x_run == x)
                return within(m) ? 0.0 : std::log(m / target);
        if (static_cast<int>(out.runs.size()) >= max_runs)
            throw End{BracketedMatch::Outcome::too_many_runs};
        const double m = measure(x);
        out.runs.emplace_back(x, m);
        out.x = x;
        seen.push_back(m);
        if (within(m))
            return 0.0;
        if (stalled_on_one_side(seen, target, tolerance))
            throw End{BracketedMatch::Outcome::out_of_reach};
        return std::log(m / target);
    };
    try {
        if (error(start) == 0)
            return out;
        // The runs are counted above; TOMS 748's own count (points it revisits included) only
        // guards against a search that never ends.
        std::uintmax_t iterations = 200;
        const auto bracket = boost::math::tools::bracket_and_solve_root(
            error, start, range.growth, range.rising,
            [&](double a, double b) { return b - a < 0.1 * tolerance * std::abs(a); }, iterations);
        auto matched = [&] {
            const auto run = std::find_if(out.runs.begin(), out.runs.end(),
                                          [&](const auto& r) { return within(r.second); });
            if (run != out.runs.end())
                out.x = run->first;
            return run != out.runs.end();
        };
        if (matched())
            return out;
        error(0.5 * (bracket.first + bracket.second));
        if (matched())
            return out;
        if (std::abs(bracket.second - bracket.first) >= 0.1 * tolerance * std::abs(bracket.first))
            throw End{BracketedMatch::Outcome::too_many_runs};
    } catch (const End& e) {
        out.outcome = e.outcome;
        return out;
    } catch (const boost::math::evaluation_error&) {
        out.outcome = BracketedMatch::Outcome::too_many_runs;
        return out;
    }
    // The bracket is as narrow as the search tells apart and the target is not met: find the
    // closest runs on each side of it.
    out.outcome = BracketedMatch::Outcome::jump;
    bool have_below = false, have_above = false;
    for (const auto& [x, m] : out.runs) {
        // "Closest" along the parameter: toward larger x on the side below a rising measure.
        const bool below = m < target;
        const bool toward_target = range.rising == below;
        if (below) {
            if (!have_below || (toward_target ? x > out.below_x : x < out.below_x))
                out.below_x = x, out.below_measure = m, have_below = true;
        } else if (!have_above || (toward_target ? x > out.above_x : x < out.above_x)) {
            out.above_x = x, out.above_measure = m, have_above = true;
        }
    }
    return out;
}

} // namespace tomodem::calibrate
