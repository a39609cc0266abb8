// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/compaction.hpp"

#include "calibrate/measure.hpp"
#include "core/error.hpp"
#include "curves/curve.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numeric>

namespace tomodem::calibrate {

namespace {

struct Points {
    std::vector<double> eps, p;
};

Points sorted_points(const std::vector<double>& eps, const std::vector<double>& p) {
    if (eps.size() != p.size())
        throw InputError("a hydrostatic curve needs as many strains as stresses");
    std::vector<std::size_t> order(eps.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return eps[a] < eps[b]; });
    Points out;
    for (auto i : order) {
        if (!std::isfinite(eps[i]) || !std::isfinite(p[i]))
            throw InputError("a hydrostatic curve holds a value that is not finite");
        out.eps.push_back(eps[i]);
        out.p.push_back(p[i]);
    }
    return out;
}

struct BranchSolve {
    Eigen::Vector3d k = Eigen::Vector3d::Zero();
    double residual = std::numeric_limits<double>::infinity(); // sum of squares, Pa²
};

/// The least-squares slopes of the three branches for knees e1 < e2.
BranchSolve solve_branches(const Points& pts, double e1, double e2) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    double pp = 0;
    for (std::size_t i = 0; i < pts.eps.size(); ++i) {
        const double e = pts.eps[i];
        const Eigen::Vector3d b(std::min(e, e1), std::clamp(e - e1, 0.0, e2 - e1),
                                std::max(e - e2, 0.0));
        a.noalias() += b * b.transpose();
        y += b * pts.p[i];
        pp += pts.p[i] * pts.p[i];
    }
    BranchSolve s;
    const auto ldlt = a.ldlt();
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
        return s;
    s.k = ldlt.solve(y);
    s.residual = pp - 2 * s.k.dot(y) + s.k.dot(a * s.k);
    return s;
}

/// Whether each branch of knees e1 < e2 holds at least two points.
bool identifiable(const Points& pts, double e1, double e2) {
    const auto below = std::upper_bound(pts.eps.begin(), pts.eps.end(), e1) - pts.eps.begin();
    const auto middle = std::upper_bound(pts.eps.begin(), pts.eps.end(), e2) - pts.eps.begin();
    const auto n = static_cast<std::ptrdiff_t>(pts.eps.size());
    return below >= 2 && middle - below >= 2 && n - middle >= 2;
}

} // namespace

ThreeBranchFit fit_three_branches(const std::vector<double>& volumetric_strain,
                                  const std::vector<double>& mean_stress_pa) {
    const Points pts = sorted_points(volumetric_strain, mean_stress_pa);
    if (pts.eps.size() < 6)
        throw InputError(fmt::format("a hydrostatic curve needs at least 6 points for its three "
                                     "branches (2 each), not {}",
                                     pts.eps.size()));
    // Knee candidates: every point's strain and the midpoints between points; the best pair is
    // then refined between its neighbouring candidates.
    std::vector<double> candidates;
    for (std::size_t i = 0; i + 1 < pts.eps.size(); ++i) {
        candidates.push_back(pts.eps[i]);
        candidates.push_back(0.5 * (pts.eps[i] + pts.eps[i + 1]));
    }
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    double best_e1 = 0, best_e2 = 0;
    BranchSolve best;
    auto consider = [&](double e1, double e2) {
        if (!(e1 < e2) || !identifiable(pts, e1, e2))
            return;
        const auto s = solve_branches(pts, e1, e2);
        if (s.residual < best.residual) {
            best = s;
            best_e1 = e1;
            best_e2 = e2;
        }
    };
    for (std::size_t i = 0; i < candidates.size(); ++i)
        for (std::size_t j = i + 1; j < candidates.size(); ++j)
            consider(candidates[i], candidates[j]);
    if (!std::isfinite(best.residual))
        throw InputError("a hydrostatic curve needs distinct strains, at least two in each of "
                         "its three branches");
    // Refinement: a grid over the neighbouring candidates' span around each knee, twice, the
    // second 12 times finer.
    auto span = [&](double e) {
        const auto i = static_cast<std::size_t>(
            std::lower_bound(candidates.begin(), candidates.end(), e) - candidates.begin());
        return 0.5 * (candidates[std::min(i + 1, candidates.size() - 1)] -
                      candidates[i == 0 ? 0 : i - 1]);
    };
    double w1 = span(best_e1), w2 = span(best_e2);
    for (int pass = 0; pass < 2; ++pass, w1 /= 12, w2 /= 12) {
        constexpr int half = 12;
        const double c1 = best_e1, c2 = best_e2;
        for (int i = -half; i <= half; ++i)
            for (int j = -half; j <= half; ++j)
                consider(c1 + w1 * i / half, c2 + w2 * j / half);
    }
    ThreeBranchFit f;
    f.bulk_modulus = best.k[0];
    f.compaction_modulus = best.k[1];
    f.consolidated_modulus = best.k[2];
    f.onset_strain = best_e1;
    f.onset_pressure = best.k[0] * best_e1;
    f.consolidation_strain = best_e2;
    f.consolidation_pressure = f.onset_pressure + best.k[1] * (best_e2 - best_e1);
    f.rms_misfit_pa = std::sqrt(std::max(best.residual, 0.0) / static_cast<double>(pts.eps.size()));
    return f;
}

std::vector<double> compaction_feature_errors(const ThreeBranchFit& target,
                                              const ThreeBranchFit& achieved) {
    return {achieved.onset_pressure / target.onset_pressure - 1,
            achieved.compaction_modulus / target.compaction_modulus - 1,
            achieved.consolidation_strain / target.consolidation_strain - 1,
            achieved.consolidated_modulus / target.consolidated_modulus - 1};
}

namespace {

/// The ramp of a hydrostatic run: its rows up to the first largest pressure (the hold after it
/// adds settling at one pressure).
curves::Curve ramp_of(const Measurement& m) {
    auto c = curves::to_compression_positive(m.history);
    const auto top =
        static_cast<std::size_t>(std::max_element(c.p.begin(), c.p.end()) - c.p.begin());
    return curves::slice_from(c, 0, top + 1);
}

std::array<double, 4> as_array(const CompactionParameters& c) {
    return {c.compaction_onset_strain, c.compaction_stiffness_ratio, c.consolidation_strain,
            c.consolidation_stiffness_ratio};
}

/// RMS over the target points of the run's ε_v at each target pressure minus the target's, over
/// the target's largest ε_v (the run's pressure rises along its ramp).
double curve_strain_error(const curves::Curve& run, const CompactionTargets& t) {
    double sum = 0, largest = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < t.mean_stress.size(); ++i) {
        largest = std::max(largest, t.volumetric_strain[i]);
        const double p = t.mean_stress[i];
        const auto it = std::find_if(run.p.begin(), run.p.end(), [&](double v) { return v >= p; });
        if (it == run.p.end())
            continue;
        const auto k = static_cast<std::size_t>(it - run.p.begin());
        double eps = run.eps_v[k];
        if (k > 0 && run.p[k] > run.p[k - 1])
            eps = run.eps_v[k - 1] + (run.eps_v[k] - run.eps_v[k - 1]) * (p - run.p[k - 1]) /
                                         (run.p[k] - run.p[k - 1]);
        sum += (eps - t.volumetric_strain[i]) * (eps - t.volumetric_strain[i]);
        ++n;
    }
    return n > 0 && largest > 0 ? std::sqrt(sum / static_cast<double>(n)) / largest : INFINITY;
}

} // namespace

CompactionCalibration calibrate_compaction(const dem::Scene& scene, const packing::Packing& packing,
                                           const CompactionTargets& targets,
                                           const std::function<void(const std::string&)>& log) {
    const auto start = std::chrono::steady_clock::now();
    CompactionCalibration out;
    out.target = fit_three_branches(targets.volumetric_strain, targets.mean_stress);
    const auto& t = out.target;
    if (!(t.compaction_modulus > 0))
        throw InputError(fmt::format(
            "the target hydrostatic curve does not rise after its first knee (slope {:.4g} GPa "
            "from {:.4g} MPa): the compaction branch K_N2 > 0 cannot follow a curve that softens",
            t.compaction_modulus / 1e9, t.onset_pressure / 1e6));
    if (!(t.consolidated_modulus > t.compaction_modulus) ||
        !(t.compaction_modulus < t.bulk_modulus))
        throw InputError(fmt::format(
            "the target hydrostatic curve is not elastic, then compacting, then consolidated: its "
            "slopes are {:.4g}, {:.4g} and {:.4g} GPa (the second must be the smallest; give "
            "points from the origin up into the stiffening branch)",
            t.bulk_modulus / 1e9, t.compaction_modulus / 1e9, t.consolidated_modulus / 1e9));

    auto material = scene.parameters.pair[dem::model::mortar_mortar];
    dem::Scene hydrostatic = scene;
    hydrostatic.loading.type = dem::loading::LoadingType::hydrostatic;
    hydrostatic.loading.platens = dem::loading::Platens::walls;
    hydrostatic.loading.confining_pressure =
        *std::max_element(targets.mean_stress.begin(), targets.mean_stress.end());

    // Affine start: a link's strain is ε_v/3 and every slope scales with the link stiffness.
    CompactionParameters c{t.onset_strain / 3, t.compaction_modulus / t.bulk_modulus,
                           t.consolidation_strain / 3, t.consolidated_modulus / t.bulk_modulus};
    out.start = c;
    for (int run = 1;; ++run) {
        material.compaction_onset_strain = c.compaction_onset_strain;
        material.compaction_stiffness_ratio = c.compaction_stiffness_ratio;
        material.consolidation_strain = c.consolidation_strain;
        material.consolidation_stiffness_ratio = c.consolidation_stiffness_ratio;
        const auto m = measure_hydrostatic(homogeneous(hydrostatic, material), packing,
                                           targets.ramp_steps, curves::LimitStateOptions{});
        const auto ramp = ramp_of(m);
        CompactionEvaluation e;
        e.micro = c;
        e.fit = fit_three_branches(ramp.eps_v, ramp.p);
        e.curve_strain_error = curve_strain_error(ramp, targets);
        e.links_broken = m.summary.last.links_broken_tension + m.summary.last.links_broken_shear;
        e.wall_time_s = m.wall_time_s;
        e.guards = m.summary.guards;
        out.evaluations.push_back(e);
        const auto err = compaction_feature_errors(t, e.fit);
        if (log)
            log(fmt::format("run {}: eps_el {:.4g}, K_N2/K_N {:.4g}, eps_cons {:.4g}, K_N3/K_N "
                            "{:.4g}: p1 {:+.2f} %, K2 {:+.2f} %, eps_v2 {:+.2f} %, K3 {:+.2f} %, "
                            "curve {:.2f} %, {} links broken, {:.1f} s",
                            run, c.compaction_onset_strain, c.compaction_stiffness_ratio,
                            c.consolidation_strain, c.consolidation_stiffness_ratio, 100 * err[0],
                            100 * err[1], 100 * err[2], 100 * err[3], 100 * e.curve_strain_error,
                            e.links_broken, e.wall_time_s));
        if (std::all_of(err.begin(), err.end(),
                        [&](double v) { return std::abs(v) <= targets.tolerance; })) {
            out.result = c;
            out.achieved = e.fit;
            out.curve_strain_error = e.curve_strain_error;
            out.wall_time_s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            return out;
        }
        if (run >= targets.max_runs)
            throw std::runtime_error(fmt::format(
                "the compaction calibration did not match its targets in {} runs (last errors: "
                "p1 {:+.2f} %, K2 {:+.2f} %, eps_v2 {:+.2f} %, K3 {:+.2f} %)",
                run, 100 * err[0], 100 * err[1], 100 * err[2], 100 * err[3]));
        // Each parameter governs its own feature: a secant step on each, in logarithms, with
        // the slope of the last two runs (1, the affine slope, on the first; bounded, since a
        // feature's response to its parameter is monotone but a run's round-off is not).
        auto x = as_array(c);
        for (std::size_t k = 0; k < 4; ++k) {
            double slope = 1;
            if (out.evaluations.size() >= 2) {
                const auto& prev = out.evaluations[out.evaluations.size() - 2];
                const double dx = std::log(x[k] / as_array(prev.micro)[k]);
                const double df =
                    std::log((1 + err[k]) / (1 + compaction_feature_errors(t, prev.fit)[k]));
                if (std::abs(dx) > 1e-6)
                    slope = std::clamp(df / dx, 0.25, 4.0);
            }
            x[k] *= std::exp(std::clamp(-std::log1p(err[k]) / slope, -1.0, 1.0));
        }
        c = {x[0], x[1], x[2], x[3]};
        c.consolidation_strain = std::max(c.consolidation_strain, 1.01 * c.compaction_onset_strain);
    }
}

std::string consolidation_below_elastic(const CompactionCalibration& c) {
    if (!(c.result.consolidation_stiffness_ratio < 1))
        return {};
    return fmt::format("K_N3/K_N {:.3g} is below 1, where the paper's law has K_N3 > K_N (eq. 4): "
                       "the target curve's consolidated slope, {:.4g} GPa, is below its elastic "
                       "slope, {:.4g} GPa",
                       c.result.consolidation_stiffness_ratio, c.target.consolidated_modulus / 1e9,
                       c.target.bulk_modulus / 1e9);
}

} // namespace tomodem::calibrate
