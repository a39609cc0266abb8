// SPDX-License-Identifier: GPL-3.0-or-later
// The limit-state stop rule (loading/limit_state_watch.hpp): a triaxial test with the rule ends
// where the analysis of its own history (curves::find_limit_states, as extract-curves runs it)
// finds a peak or plateau and the contractancy–dilatancy transition, long before its strain cap,
// with the limit state of the same test run to the cap; a cap reached first is reported as the
// cap, and the analysis then has a lower bound; a stage with no limit state refuses the rule.
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "curves/limit_states.hpp"
#include "dem/loading/limit_state_watch.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;
using loading::HistoryRecord;
using loading::LoadingType;

namespace {

const packing::Packing& specimen() {
    static const auto pk = test::jittered_fcc(4, 1e-3, 0.2, 0.25, 3);
    return pk;
}

/// A triaxial test at 3 MPa whose axial strain rate reaches `cap` in `steps` time steps.
Scene triaxial(double cap, double steps, bool stop_at_limit_state) {
    Scene s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = LoadingType::triaxial;
    s.loading.confining_pressure = 3e6;
    s.loading.pressure_rate = 3e6 / 5e-4;
    s.loading.stop_axial_strain = cap;
    s.loading.stop_at_limit_state = stop_at_limit_state;
    s.output.history_interval = 50;
    s.loading.axial_strain_rate = cap / (steps * test::first_time_step(s, specimen()));
    return s;
}

struct Run {
    std::vector<HistoryRecord> rows;
    loading::RunSummary summary;
    curves::LimitStates states;
};

Run run(const Scene& s) {
    auto sim = prepare(s, specimen());
    Run r;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) { r.rows.push_back(h); };
    r.summary = sim.protocol->run(s.output, cb);
    curves::TestHistory h;
    h.loading = curves::Loading::triaxial;
    h.confining_pressure_pa = s.loading.confining_pressure;
    h.axial_axis = s.loading.axis;
    for (const auto& row : r.rows)
        loading::append_row(h, row);
    r.states = curves::find_limit_states(h, curves::to_compression_positive(h),
                                         curves::LimitStateOptions{});
    return r;
}

double axial_strain(const HistoryRecord& start, const HistoryRecord& end) {
    return std::abs(end.strain_gauges[2] - start.strain_gauges[2]);
}

const HistoryRecord& axial_start(const std::vector<HistoryRecord>& rows) {
    for (std::size_t i = 1; i < rows.size(); ++i)
        if (rows[i].phase == loading::LoadingPhase::axial)
            return rows[i - 1];
    return rows.front();
}

/// Rows of a synthetic triaxial test at `confinement` (Pa), every 1e-4 of axial strain to 0.24:
/// q(ε_a) in Pa; the volume contracts (ε_v = 0.4 ε_a) to `turn`, then dilates.
std::vector<HistoryRecord> synthetic_triaxial(const std::function<double(double)>& q,
                                              double confinement = 650e6, double turn = 0.08) {
    std::vector<HistoryRecord> rows;
    for (int i = 0; i <= 2400; ++i) {
        const double eps_a = 1e-4 * i;
        const double eps_t = eps_a < turn ? -0.3 * eps_a : -0.3 * turn - 0.8 * (eps_a - turn);
        HistoryRecord r;
        r.step = i;
        r.time = i; // a constant loading rate
        r.phase = i == 0 ? loading::LoadingPhase::hydrostatic : loading::LoadingPhase::axial;
        r.strain_gauges = {-eps_t, -eps_t, -eps_a, 0, 0, 0}; // tension positive
        r.stress_walls = {-confinement, -confinement, -(confinement + q(eps_a)), 0, 0, 0};
        rows.push_back(r);
    }
    return rows;
}

/// The axial strain of the row at which the watch says the limit is reached (-1: never).
double stop_strain(const std::vector<HistoryRecord>& rows) {
    loading::LimitStateWatch watch(loading::StageKind::triaxial_compression, false, 2, rows[0]);
    for (std::size_t i = 1; i < rows.size(); ++i) {
        watch.add(rows[i]);
        if (watch.reached())
            return -rows[i].strain_gauges[2];
    }
    return -1;
}

/// extract-curves' analysis of the rows up to axial strain `stop`.
curves::LimitStates limit_states_until(const std::vector<HistoryRecord>& rows, double stop,
                                       double confinement) {
    curves::TestHistory h;
    h.loading = curves::Loading::triaxial;
    h.confining_pressure_pa = confinement;
    h.axial_axis = 2;
    for (const auto& r : rows)
        if (-r.strain_gauges[2] <= stop)
            loading::append_row(h, r);
    return curves::find_limit_states(h, curves::to_compression_positive(h),
                                     curves::LimitStateOptions{});
}

} // namespace

// At high confinement a burst of link failures drops q by several per cent, then the specimen
// hardens past the burst and flattens: the limit is that plateau, not the burst.
TEST(LimitStateWatch, ABurstThatTheHardeningMakesGoodIsNoPeak) {
    const auto q = [](double e) {
        if (e <= 0.1)
            return 1e10 * e;                                  // 1000 MPa at 0.1
        return std::min(910e6 + 1e10 * (e - 0.1005), 1050e6); // -9 %, then past it, then flat
    };
    const auto rows = synthetic_triaxial(q);
    const double stop = stop_strain(rows);
    std::printf("burst at 0.1, back past it at 0.1095, flat from 0.1145: stopped at %.4g\n", stop);
    EXPECT_GT(stop, 0.1145);
    const auto states = limit_states_until(rows, stop, 650e6);
    EXPECT_EQ(states.limit_kind, curves::LimitKind::plateau);
    EXPECT_NEAR(states.limit.q, 1050e6, 0.03 * 1050e6);
}

// At 50 MPa a burst after the peak, a recovery to within 2 % of it that looks like a plateau,
// then softening in steps to a residual: the limit is the peak.
TEST(LimitStateWatch, ARecoveryThatSoftensAfterAllIsNoPlateau) {
    const auto q = [](double e) {
        if (e <= 0.039)
            return 183e6 * (1 - (1 - e / 0.039) * (1 - e / 0.039)); // flattening to its peak
        if (e <= 0.0445)
            return 166e6 + (179.5e6 - 166e6) * (e - 0.039) / 0.0055; // -9 %, back to -2 %
        if (e <= 0.047)
            return 179.5e6;
        return std::max(179.5e6 - 61.5e6 * (e - 0.047) / 0.015, 118e6); // steps down
    };
    const auto rows = synthetic_triaxial(q, 50e6, 0.03);
    const double stop = stop_strain(rows);
    std::printf("peak at 0.039, back near it from 0.0445, softening from 0.047: stopped at %.4g\n",
                stop);
    EXPECT_GE(stop, (1 + loading::limit_confirmation) * 0.039);
    const auto states = limit_states_until(rows, stop, 50e6);
    EXPECT_EQ(states.limit_kind, curves::LimitKind::peak);
    EXPECT_NEAR(states.limit.q, 183e6, 0.02 * 183e6);
}

// A peak that q does not come back to stops the stage a quarter of the strain at which the drop
// showed it later.
TEST(LimitStateWatch, APeakStopsTheStageOnceConfirmed) {
    const auto q = [](double e) {
        return e <= 0.1 ? 1e10 * e : 910e6 - 2e9 * (e - 0.1005); // -9 %, then softening
    };
    const double stop = stop_strain(synthetic_triaxial(q));
    std::printf("peak at 0.1, softening after: stopped at %.4g\n", stop);
    EXPECT_GE(stop, (1 + loading::limit_confirmation) * 0.1);
    EXPECT_LT(stop, (1 + loading::limit_confirmation) * 0.102 + 0.002);
}

TEST(LimitStateStop, ATriaxialTestEndsAtTheLimitStateItsAnalysisFinds) {
    omp_set_num_threads(1);
    const auto stopped = run(triaxial(0.012, 96000, true));
    EXPECT_EQ(stopped.summary.stop_reason, "limit_state");
    ASSERT_TRUE(stopped.states.limit_kind == curves::LimitKind::peak ||
                stopped.states.limit_kind == curves::LimitKind::plateau);
    ASSERT_TRUE(stopped.states.transition.has_value());
    const double stop_strain = axial_strain(axial_start(stopped.rows), stopped.rows.back());
    std::printf("stopped at %.4g axial strain (cap 0.012): %s q %.4g MPa at %.4g, transition at "
                "%.4g\n",
                stop_strain, curves::limit_kind_name(stopped.states.limit_kind),
                stopped.states.limit.q / 1e6, stopped.states.limit.eps_a,
                stopped.states.transition->eps_a);
    EXPECT_LT(stop_strain, 0.5 * 0.012);

    // The same test to its cap: the runs are the same up to the stop, and the analysis of the
    // whole history finds the same limit state.
    const auto full = run(triaxial(0.012, 96000, false));
    EXPECT_EQ(full.summary.stop_reason, "axial_strain");
    EXPECT_EQ(full.states.limit_kind, stopped.states.limit_kind);
    EXPECT_NEAR(full.states.limit.q, stopped.states.limit.q, 0.01 * full.states.limit.q);
    EXPECT_NEAR(full.states.limit.eps_a, stopped.states.limit.eps_a,
                0.05 * full.states.limit.eps_a);
    ASSERT_TRUE(full.states.transition.has_value());
    EXPECT_NEAR(full.states.transition->eps_a, stopped.states.transition->eps_a,
                0.05 * full.states.transition->eps_a);
}

TEST(LimitStateStop, ACapReachedFirstIsReportedAsTheCap) {
    omp_set_num_threads(1);
    const auto r = run(triaxial(5e-4, 4000, true));
    EXPECT_EQ(r.summary.stop_reason, "axial_strain_cap");
    EXPECT_EQ(r.states.limit_kind, curves::LimitKind::end_of_history); // a lower bound
}

TEST(LimitStateStop, AStageWithoutALimitStateRefusesTheRule) {
    Scene s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = LoadingType::path;
    loading::Stage h;
    h.mean_stress = 3e6;
    h.stress_rate = 3e6 / 5e-4;
    loading::Stage o;
    o.kind = loading::StageKind::oedometric;
    o.axial_strain_rate = 1;
    o.stop_axial_strain = 1e-3;
    o.stop_at_limit_state = true;
    s.loading.stages = {h, o};
    EXPECT_THROW(prepare(s, specimen()), InputError);
}
