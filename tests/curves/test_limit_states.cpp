// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "curves/history.hpp"
#include "curves/limit_states.hpp"
#include "synthetic_result.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <tuple>

using namespace tomodem;
using namespace tomodem::curves;
using tomodem::test::CurveShape;
using tomodem::test::SyntheticTest;
using tomodem::test::SyntheticTruth;

namespace {

struct Analysis {
    TestHistory history;
    LimitStates states;
    SyntheticTruth truth;
};

Analysis analyse(const SyntheticTest& spec, const LimitStateOptions& o = {},
                 StressSource source = StressSource::walls) {
    const auto path = test::scratch_dir() / "result.h5";
    Analysis a;
    a.truth = test::write_synthetic_result(path, spec);
    a.history = read_result(path, source);
    a.states = find_limit_states(a.history, to_compression_positive(a.history), o);
    return a;
}

bool mentions(const std::vector<std::string>& warnings, const std::string& text) {
    for (const auto& w : warnings)
        if (w.find(text) != std::string::npos)
            return true;
    return false;
}

} // namespace

TEST(LimitStates, UniaxialCompressionGivesTheKnownSlopesPeakTransitionAndResidual) {
    const auto a = analyse(test::uniaxial_compression());
    const auto& s = a.states;
    EXPECT_EQ(s.smoothing_window, 1u); // no noise, no smoothing
    ASSERT_TRUE(s.elastic);
    EXPECT_NEAR(s.elastic->young_modulus_pa, 30e9, 1e-6 * 30e9);
    EXPECT_NEAR(s.elastic->poisson_ratio, 0.2, 1e-6);
    EXPECT_NEAR(s.elastic->from_pa, 0.1 * 30e6, 1e3);
    EXPECT_NEAR(s.elastic->to_pa, 0.4 * 30e6, 1e3);
    EXPECT_EQ(s.limit_kind, LimitKind::peak);
    EXPECT_NEAR(s.limit.q, a.truth.peak_q, 1e-4 * a.truth.peak_q);
    EXPECT_NEAR(s.limit.eps_a, a.truth.peak_eps_a, 0.01 * a.truth.peak_eps_a);
    ASSERT_TRUE(s.transition);
    EXPECT_NEAR(s.transition->eps_a, a.truth.transition_eps_a, 0.01 * a.truth.transition_eps_a);
    EXPECT_NEAR(s.transition->eps_v, a.truth.transition_eps_v, 0.01 * a.truth.transition_eps_v);
    ASSERT_TRUE(s.residual);
    EXPECT_TRUE(s.residual_stabilised);
    EXPECT_NEAR(s.residual->q, a.truth.residual_q, 1e-3 * a.truth.peak_q);
    EXPECT_TRUE(s.warnings.empty());
}

TEST(LimitStates, TriaxialStrainsCountFromTheEndOfTheHydrostaticRamp) {
    SyntheticTest spec; // triaxial at 50 MPa
    const auto a = analyse(spec);
    const auto& s = a.states;
    EXPECT_GE(s.loading_start_row + 2, a.truth.loading_start_row + 1);
    EXPECT_LE(s.loading_start_row, a.truth.loading_start_row);
    ASSERT_TRUE(s.elastic);
    EXPECT_NEAR(s.elastic->young_modulus_pa, 30e9, 1e-3 * 30e9);
    EXPECT_NEAR(s.elastic->poisson_ratio, 0.2, 1e-3);
    EXPECT_EQ(s.limit_kind, LimitKind::peak);
    EXPECT_NEAR(s.limit.q, 150e6, 1e-4 * 150e6);
    EXPECT_NEAR(s.limit.sigma_l, 50e6, 1e-6 * 50e6);
    EXPECT_NEAR(s.limit.p, 50e6 + 150e6 / 3, 1e-4 * 100e6);
    EXPECT_NEAR(s.limit.eps_a, a.truth.peak_eps_a, 0.01 * a.truth.peak_eps_a);
    ASSERT_TRUE(s.transition);
    EXPECT_NEAR(s.transition->eps_a, a.truth.transition_eps_a, 0.01 * a.truth.transition_eps_a);
    EXPECT_LT(s.lateral_stress_deviation, 1e-6);
}

TEST(LimitStates, TheRecordedPhaseGivesTheExactStartOfTheAxialLoading) {
    SyntheticTest spec;
    spec.write_phase = true;
    spec.stress_noise_pa = 0.02 * spec.confining_pressure_pa; // blurs the stress criterion
    const auto a = analyse(spec);
    EXPECT_EQ(a.states.loading_start_row, a.truth.loading_start_row);
    EXPECT_NEAR(a.states.limit.eps_a, a.truth.peak_eps_a, 0.05 * a.truth.peak_eps_a);
    // A run interrupted in phase 0 is refused by name.
    spec.status = "interrupted";
    spec.keep_fraction = 0.03;
    try {
        analyse(spec);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("never reaches 1"), std::string::npos) << e.what();
    }
}

TEST(LimitStates, NoisyCurvesAreSmoothedAndStillGiveTheKnownValues) {
    SyntheticTest spec;
    spec.stress_noise_pa = 0.01 * spec.peak_q_pa; // 1 % of the peak on every component
    spec.strain_noise = 2e-6;
    const auto a = analyse(spec);
    const auto& s = a.states;
    EXPECT_GT(s.smoothing_window, 1u);
    ASSERT_TRUE(s.elastic);
    EXPECT_NEAR(s.elastic->young_modulus_pa, 30e9, 0.02 * 30e9);
    EXPECT_NEAR(s.elastic->poisson_ratio, 0.2, 0.02);
    EXPECT_EQ(s.limit_kind, LimitKind::peak);
    EXPECT_NEAR(s.limit.q, a.truth.peak_q, 0.01 * a.truth.peak_q);
    EXPECT_GT(s.raw_maximum, s.limit.q); // the noise excursion the smoothing removed
    EXPECT_NEAR(s.limit.eps_a, a.truth.peak_eps_a, 0.05 * a.truth.peak_eps_a);
    ASSERT_TRUE(s.transition);
    EXPECT_NEAR(s.transition->eps_a, a.truth.transition_eps_a, 0.05 * a.truth.transition_eps_a);
    ASSERT_TRUE(s.residual);
    EXPECT_NEAR(s.residual->q, a.truth.residual_q, 0.02 * a.truth.peak_q);
}

TEST(LimitStates, TheRawMaximumOfANoisyCurveOverestimatesThePeak) {
    // The reason the peak is taken on the smoothed curve: without smoothing the largest noise
    // excursion near the peak is reported.
    SyntheticTest spec;
    spec.stress_noise_pa = 0.01 * spec.peak_q_pa;
    LimitStateOptions raw;
    raw.smoothing_window = 1;
    const auto a = analyse(spec, raw);
    EXPECT_GT(a.states.limit.q - a.truth.peak_q, 0.015 * a.truth.peak_q);
}

TEST(LimitStates, ACurveWithoutAPeakHasAPlateau) {
    SyntheticTest spec;
    spec.shape = CurveShape::plateau;
    spec.confining_pressure_pa = 400e6;
    spec.peak_q_pa = 700e6;
    const auto a = analyse(spec);
    const auto& s = a.states;
    EXPECT_EQ(s.limit_kind, LimitKind::plateau);
    EXPECT_NEAR(s.limit.q, 0.98 * a.truth.plateau_q, 2e-3 * a.truth.plateau_q);
    EXPECT_NEAR(s.limit.eps_a, a.truth.plateau_onset_eps_a, 0.01 * a.truth.plateau_onset_eps_a);
    EXPECT_FALSE(s.residual);
}

TEST(LimitStates, AStillHardeningCurveReportsItsLastPointWithAWarning) {
    SyntheticTest spec;
    spec.shape = CurveShape::hardening;
    spec.transition = 5; // beyond the end: eps_v keeps increasing
    const auto a = analyse(spec);
    const auto& s = a.states;
    EXPECT_EQ(s.limit_kind, LimitKind::end_of_history);
    EXPECT_EQ(s.limit.row, a.history.size() - 1);
    EXPECT_TRUE(mentions(s.warnings, "no peak or plateau"));
    EXPECT_FALSE(s.transition);
    EXPECT_TRUE(mentions(s.warnings, "no contractancy-dilatancy transition"));
}

TEST(LimitStates, AnInterruptedRunStopsBeforeThePeakWithWarnings) {
    SyntheticTest spec = test::uniaxial_compression();
    spec.status = "interrupted";
    spec.keep_fraction = 0.25; // stops before the peak (at a third of the history)
    const auto a = analyse(spec);
    EXPECT_TRUE(a.history.interrupted);
    EXPECT_EQ(a.states.limit_kind, LimitKind::end_of_history);
    EXPECT_TRUE(mentions(a.states.warnings, "no peak or plateau"));
    ASSERT_TRUE(a.states.elastic); // the fit range is relative to what was reached
    EXPECT_NEAR(a.states.elastic->young_modulus_pa, 30e9, 0.02 * 30e9);
}

TEST(LimitStates, ARunInterruptedDuringTheRampIsAClearError) {
    SyntheticTest spec;
    spec.status = "interrupted";
    spec.keep_fraction = 0.02; // inside the hydrostatic ramp
    try {
        analyse(spec);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("never reached"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("interrupted"), std::string::npos) << e.what();
    }
}

TEST(LimitStates, TensionIsAnalysedWithItsOwnSign) {
    SyntheticTest spec;
    spec.loading = Loading::uniaxial_tension;
    spec.confining_pressure_pa = 0;
    spec.peak_q_pa = 3e6;
    const auto a = analyse(spec);
    const auto& s = a.states;
    ASSERT_TRUE(s.elastic);
    EXPECT_NEAR(s.elastic->young_modulus_pa, 30e9, 1e-3 * 30e9);
    EXPECT_NEAR(s.elastic->poisson_ratio, 0.2, 1e-3);
    EXPECT_EQ(s.limit_kind, LimitKind::peak);
    EXPECT_LT(s.limit.q, 0); // compression positive
    EXPECT_NEAR(s.limit.q, a.truth.peak_q, 1e-4 * 3e6);
    EXPECT_FALSE(s.transition);
}

TEST(LimitStates, HydrostaticTestsGiveTheBulkModulusOverAnAbsoluteRange) {
    SyntheticTest spec;
    spec.loading = Loading::hydrostatic;
    spec.confining_pressure_pa = 0;
    LimitStateOptions o;
    o.fit_range = parse_fit_range("5MPa:40MPa");
    const auto a = analyse(spec, o);
    const auto& s = a.states;
    ASSERT_TRUE(s.elastic);
    EXPECT_NEAR(s.elastic->bulk_modulus_pa, 15e9, 1e-3 * 15e9);
    EXPECT_EQ(s.limit_kind, LimitKind::maximum_pressure);
    EXPECT_NEAR(s.limit.p, 400e6, 1e-6 * 400e6);
    EXPECT_FALSE(s.transition);
    // The default, fractions of the maximum, spans the pore collapse: a softer secant.
    const auto d = analyse(spec);
    EXPECT_LT(d.states.elastic->bulk_modulus_pa, 0.5 * 15e9);
}

TEST(LimitStates, TheInternalStressCanBeChosen) {
    SyntheticTest spec = test::uniaxial_compression();
    spec.internal_scale = 1.1;
    const auto a = analyse(spec, {}, StressSource::internal);
    EXPECT_NEAR(a.states.elastic->young_modulus_pa, 33e9, 1e-3 * 33e9);
}

TEST(LimitStates, TooFewSamplesInTheFitRangeLeaveOutTheElasticConstants) {
    SyntheticTest spec = test::uniaxial_compression();
    spec.loading_samples = 40;
    LimitStateOptions o;
    o.fit_range = parse_fit_range("0.10:0.11");
    const auto a = analyse(spec, o);
    EXPECT_FALSE(a.states.elastic);
    EXPECT_TRUE(mentions(a.states.warnings, "no elastic constants"));
}

TEST(FitRange, ParsesFractionsAndStressesAndRefusesNonsense) {
    const auto f = parse_fit_range("0.2:0.5");
    EXPECT_FALSE(f.absolute);
    EXPECT_DOUBLE_EQ(f.from, 0.2);
    const auto a = parse_fit_range("5MPa:0.04GPa");
    EXPECT_TRUE(a.absolute);
    EXPECT_DOUBLE_EQ(a.from, 5e6);
    EXPECT_DOUBLE_EQ(a.to, 40e6);
    for (const char* bad : {"0.4", "0.5:0.2", "0.1:2", "1MPa:0.5", "a:b", "1psi:2psi"})
        EXPECT_THROW(parse_fit_range(bad), InputError) << bad;
}

TEST(LimitStates, JsonHasUnitSuffixedKeysAndNullsForMissingStates) {
    SyntheticTest spec;
    spec.shape = CurveShape::plateau;
    const auto a = analyse(spec);
    const auto j = to_json(a.states, {});
    EXPECT_EQ(j["loading"], "triaxial");
    EXPECT_DOUBLE_EQ(j["confining_pressure_MPa"].get<double>(), 50);
    EXPECT_EQ(j["limit"]["kind"], "plateau");
    EXPECT_TRUE(j["residual"].is_null());
    EXPECT_NEAR(j["elastic"]["young_modulus_GPa"].get<double>(), 30, 0.03);
    EXPECT_DOUBLE_EQ(j["elastic"]["fit_range"]["from_fraction"].get<double>(), 0.1);
}

TEST(LimitStates, AHistoryWhoseStressNeverGrowsIsAClearError) {
    SyntheticTest spec = test::uniaxial_compression();
    spec.internal_scale = 0; // the internal stress stays zero
    try {
        analyse(spec, {}, StressSource::internal);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("never grows"), std::string::npos) << e.what();
    }
}

// A peak whose softening is still under way at the end of the history: the residual is not
// reached. That is worth a warning for a run to a fixed strain, not for one its stop rule ended
// at (or capped after) the limit state, which stops short of the residual by design.
TEST(LimitStates, AnUnfinishedSofteningIsWarnedOfUnlessTheStopRuleEndedTheRun) {
    SyntheticTest spec;
    spec.final_strain = 1.3;
    const auto fixed_strain = analyse(spec).states;
    EXPECT_EQ(fixed_strain.limit_kind, LimitKind::peak);
    EXPECT_FALSE(fixed_strain.residual_stabilised);
    EXPECT_TRUE(mentions(fixed_strain.warnings, "the residual strength is not reached"));
    for (const char* rule : {"limit_state", "axial_strain_cap", "post_peak_stress_fraction"}) {
        spec.stop_reason = rule;
        const auto stopped = analyse(spec).states;
        EXPECT_EQ(stopped.limit_kind, LimitKind::peak) << rule;
        EXPECT_FALSE(stopped.residual_stabilised) << rule;
        EXPECT_FALSE(mentions(stopped.warnings, "residual")) << rule;
    }
}

// At high confinement the servo holds the lateral stress only to a fraction of it, so a drop of
// q smaller than that fraction of the confinement is no peak: at 650 MPa a 2.2 MPa fall from 22
// MPa (what stopped a campaign's test at 0.1 % axial strain) is not one, an 80 MPa fall from 800
// MPa is, and at 50 MPa a 15 MPa fall from 150 MPa still is.
TEST(LimitStates, APeakFallsByMoreThanTheServoHoldsTheConfinementTo) {
    SyntheticTest spec;
    spec.residual_fraction = 0.9;
    spec.confining_pressure_pa = 650e6;
    spec.peak_q_pa = 22e6;
    EXPECT_NE(analyse(spec).states.limit_kind, LimitKind::peak);
    spec.peak_q_pa = 800e6;
    EXPECT_EQ(analyse(spec).states.limit_kind, LimitKind::peak);
    spec.confining_pressure_pa = 50e6;
    spec.peak_q_pa = 150e6;
    EXPECT_EQ(analyse(spec).states.limit_kind, LimitKind::peak);
}

// Once a specimen localises, the gauges in its middle may unload while the platens advance: q
// still rises in time while the gauges' axial strain turns back. That is no plateau (q against
// the gauges' strain would call it one); the loading's time says q still rises.
TEST(LimitStates, AHardeningCurveWhoseGaugesTurnBackIsNoPlateau) {
    TestHistory h;
    h.loading = Loading::triaxial;
    h.confining_pressure_pa = 50e6;
    Curve c;
    const std::size_t ramp = 10, loading = 200, turn = 140;
    for (std::size_t i = 0; i < ramp + loading; ++i) {
        const double k = i < ramp ? 0.0 : static_cast<double>(i - ramp);
        h.phase.push_back(i < ramp ? 0 : 1);
        h.time_s.push_back(1e-5 * static_cast<double>(i));
        // q rises steadily in time; the gauges follow it up to `turn`, then turn back.
        const double q = 0.8e6 * k;
        const double eps_a = k <= turn ? q / 30e9 : (0.8e6 * turn - 0.2e6 * (k - turn)) / 30e9;
        c.eps_a.push_back(eps_a);
        c.eps_t.push_back(-0.2 * eps_a);
        c.eps_v.push_back(0.6 * eps_a);
        c.sigma_l.push_back(i < ramp ? 5e6 * static_cast<double>(i + 1) : 50e6);
        c.sigma_a.push_back(c.sigma_l.back() + q);
        c.p.push_back(c.sigma_l.back() + q / 3);
        c.q.push_back(q);
    }
    const auto s = find_limit_states(h, c, {});
    EXPECT_EQ(s.limit_kind, LimitKind::end_of_history);
    // Without the time, judged on the gauges: a plateau.
    h.time_s.clear();
    EXPECT_EQ(find_limit_states(h, c, {}).limit_kind, LimitKind::plateau);
}

namespace {

/// A triaxial test at 50 MPa: elastic (E 30 GPa) for 40 rows, then hardening at E/5, and flat
/// from row `flat_from` of `loading`, the strain and the time proportional to the rows.
std::pair<TestHistory, Curve> hardening_then_flat(std::size_t loading, std::size_t flat_from) {
    TestHistory h;
    h.loading = Loading::triaxial;
    h.confining_pressure_pa = 50e6;
    Curve c;
    const std::size_t ramp = 10;
    const double row_strain = 1e-4, e = 30e9;
    for (std::size_t i = 0; i < ramp + loading; ++i) {
        const double k = i < ramp ? 0.0 : static_cast<double>(i - ramp);
        const double hardening = std::min(k, static_cast<double>(flat_from)) - 40;
        const double q = k <= 40 ? e * row_strain * k : e * row_strain * (40 + 0.2 * hardening);
        h.phase.push_back(i < ramp ? 0 : 1);
        h.time_s.push_back(1e-5 * static_cast<double>(i));
        c.eps_a.push_back(row_strain * k);
        c.eps_t.push_back(-0.2 * row_strain * k);
        c.eps_v.push_back(0.6 * row_strain * k);
        c.sigma_l.push_back(i < ramp ? 5e6 * static_cast<double>(i + 1) : 50e6);
        c.sigma_a.push_back(c.sigma_l.back() + q);
        c.p.push_back(c.sigma_l.back() + q / 3);
        c.q.push_back(q);
    }
    return {h, c};
}

} // namespace

TEST(LimitStates, AFlatStretchAtTheEndOfAHardeningCurveIsNoPlateauUntilItLasts) {
    // Flat over the last tenth only, as a concrete's hardening curve is between bursts of link
    // failures: the test goes on.
    auto [h, c] = hardening_then_flat(200, 180);
    EXPECT_EQ(find_limit_states(h, c, {}).limit_kind, LimitKind::end_of_history);
    // Flat over the last quarter and more: a plateau, from where the hardening ended.
    std::tie(h, c) = hardening_then_flat(200, 140);
    const auto s = find_limit_states(h, c, {});
    EXPECT_EQ(s.limit_kind, LimitKind::plateau);
    EXPECT_NEAR(s.limit.eps_a, 1e-4 * 134, 1e-4 * 2); // q within 2 % of its maximum
}

TEST(LimitStates, TheLimitsStrainComesWithTheBandWhereQStaysWithinTwoPercentOfIt) {
    // The synthetic peak: q = Q (1 - u^2 / 2) before it, u = (xp - x) / (xp - x1), and
    // Q (1 - (1 - r)(1 - exp(-((x - xp) / xs)^2))) after it, so q >= 0.98 Q from
    // xp - 0.2 (xp - x1) to xp + xs sqrt(-ln(1 - 0.02 / (1 - r))).
    SyntheticTest spec;
    const double e = spec.young_modulus_pa, qp = spec.peak_q_pa;
    const double x1 = qp / (2 * e), xp = 1.5 * qp / e, xs = 0.5 * xp;
    const auto peak = analyse(spec).states;
    ASSERT_EQ(peak.limit_kind, LimitKind::peak);
    ASSERT_TRUE(peak.limit_band_eps_a);
    const double step = spec.final_strain * xp / static_cast<double>(spec.loading_samples);
    // Strains from the start of the axial loading, as found: the band about the limit found.
    const double at = peak.limit.eps_a;
    EXPECT_NEAR(at, xp, 2 * step);
    EXPECT_NEAR(peak.limit_band_eps_a->first, at - 0.2 * (xp - x1), 1.5 * step);
    EXPECT_NEAR(peak.limit_band_eps_a->second,
                at + xs * std::sqrt(-std::log(1 - 0.02 / (1 - spec.residual_fraction))),
                1.5 * step);
    LimitStateOptions wider;
    wider.limit_band = 0.08;
    EXPECT_NEAR(analyse(spec, wider).states.limit_band_eps_a->first, at - 0.4 * (xp - x1),
                1.5 * step);

    // A burst just past the peak takes q below the band and back: the band still ends where q
    // last comes within 2 % of the peak.
    SyntheticTest burst = spec;
    burst.dip_depth = 0.05;
    burst.dip_from = 1.03;
    burst.dip_to = 1.06;
    const auto dipped = analyse(burst).states;
    ASSERT_EQ(dipped.limit_kind, LimitKind::peak);
    EXPECT_NEAR(dipped.limit_band_eps_a->second, peak.limit_band_eps_a->second, 1.5 * step);

    // A plateau's band starts where the plateau does and runs to the end of the history.
    spec.shape = CurveShape::plateau;
    const auto plateau = analyse(spec).states;
    ASSERT_EQ(plateau.limit_kind, LimitKind::plateau);
    ASSERT_TRUE(plateau.limit_band_eps_a);
    EXPECT_NEAR(plateau.limit_band_eps_a->first, plateau.limit.eps_a, 1.5 * step);
    EXPECT_NEAR(plateau.limit_band_eps_a->second, spec.final_strain * xp, 1.5 * step);
    // A lower bound has none.
    spec.shape = CurveShape::hardening;
    EXPECT_FALSE(analyse(spec).states.limit_band_eps_a);
}
