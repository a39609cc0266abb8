// SPDX-License-Identifier: GPL-3.0-or-later
// The tests extract-curves draws: their legend labels and the figure they share.
#include "core/error.hpp"
#include "curves/figure.hpp"

#include <gtest/gtest.h>

using namespace tomodem;
using namespace tomodem::curves;

namespace {

AnalysedTest analysed(const std::string& source, Loading loading, double confinement_mpa = 0) {
    AnalysedTest t;
    t.history.source = source;
    t.history.loading = loading;
    t.history.confining_pressure_pa = confinement_mpa * 1e6;
    for (int i = 0; i < 10; ++i) {
        const double e = 1e-4 * i, s = 3e6 * i;
        t.curve.eps_a.push_back(e);
        t.curve.eps_t.push_back(-0.2 * e);
        t.curve.eps_v.push_back(0.6 * e);
        t.curve.q.push_back(s);
        t.curve.p.push_back(s / 3 + confinement_mpa * 1e6);
        t.curve.sigma_a.push_back(s);
        t.curve.sigma_l.push_back(0);
    }
    t.states.loading_start_row = 4;
    return t;
}

} // namespace

TEST(Figure, DefaultLabelsNameTheLoadingAndTellApartTestsThatShareOne) {
    std::vector<AnalysedTest> tests = {
        analysed("runs/uc/result.h5", Loading::uniaxial_compression),
        analysed("runs/it's `b`/result.h5", Loading::uniaxial_compression),
        analysed("tx50.h5", Loading::triaxial, 50)};
    label_tests(tests, {});
    EXPECT_EQ(tests[0].label, "uniaxial compression (uc)");
    EXPECT_EQ(tests[1].label, "uniaxial compression (it's `b`)");
    EXPECT_EQ(tests[2].label, "σc = 50 MPa");
    label_tests(tests, {"x", "y", "z"});
    EXPECT_EQ(tests[1].label, "y");
}

TEST(Figure, SeriesStartAtTheAxialLoadingInMpaThenTheMeasuredCurves) {
    std::vector<AnalysedTest> tests = {analysed("a.h5", Loading::triaxial, 50),
                                       analysed("b.h5", Loading::uniaxial_compression)};
    label_tests(tests, {});
    ReferenceCurve measured;
    measured.source = "exp.csv";
    measured.label = "measured";
    measured.eps_a = {0, 0.001};
    measured.q = {0, 20e6};
    const Figure fig = build_figure(tests, {measured}, "");
    EXPECT_EQ(fig.title, "Compression tests");
    EXPECT_EQ(fig.axes, FigureAxes::deviatoric);
    ASSERT_EQ(fig.series.size(), 3u);
    EXPECT_EQ(fig.series[0].stress_mpa.size(), 6u);
    EXPECT_DOUBLE_EQ(fig.series[0].stress_mpa.front(), 12);
    EXPECT_DOUBLE_EQ(fig.series[0].eps_a.front(), 0); // strains from the start of the loading
    EXPECT_NEAR(fig.series[0].eps_a.back(), 5e-4, 1e-15);
    EXPECT_TRUE(fig.series[2].experimental);
    EXPECT_DOUBLE_EQ(fig.series[2].stress_mpa.back(), 20);
    EXPECT_EQ(build_figure(tests, {}, "Mine").title, "Mine");
}

TEST(Figure, RefusesMixedAxesAndAMeasuredCurveWithoutTheirColumns) {
    const std::vector<AnalysedTest> mixed = {analysed("h.h5", Loading::hydrostatic),
                                             analysed("u.h5", Loading::uniaxial_compression)};
    EXPECT_THROW(build_figure(mixed, {}, ""), InputError);
    const std::vector<AnalysedTest> both_signs = {analysed("t.h5", Loading::uniaxial_tension),
                                                  analysed("u.h5", Loading::uniaxial_compression)};
    EXPECT_THROW(build_figure(both_signs, {}, ""), InputError);
    ReferenceCurve only_p;
    only_p.source = "p-only.csv";
    only_p.eps_v = {0, 0.001};
    only_p.p = {0, 1e6};
    try {
        build_figure({analysed("u.h5", Loading::uniaxial_compression)}, {only_p}, "");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("p-only.csv"), std::string::npos) << e.what();
    }
}

TEST(Figure, ATensionFigureShowsTheAxialStressAndStrainTensionPositive) {
    AnalysedTest t = analysed("ut.h5", Loading::uniaxial_tension);
    for (auto* v : {&t.curve.eps_a, &t.curve.eps_t, &t.curve.eps_v, &t.curve.q, &t.curve.p})
        for (double& x : *v)
            x = -x;
    for (double& x : t.curve.sigma_a)
        x = -0.5 * x; // unlike q, so the figure is seen to take sigma_a
    const Figure fig = build_figure({t}, {}, "");
    EXPECT_EQ(fig.axes, FigureAxes::tension);
    EXPECT_EQ(fig.title, "Uniaxial tension");
    const auto& s = fig.series.at(0);
    // Rows 4 to 9: sigma_a from -6 to -13.5 MPa, eps_a from 0 to -5e-4 after the shift.
    EXPECT_DOUBLE_EQ(s.stress_mpa.front(), 6);
    EXPECT_DOUBLE_EQ(s.stress_mpa.back(), 13.5);
    EXPECT_NEAR(s.eps_a.back(), 5e-4, 1e-15);
    EXPECT_EQ(build_figure({analysed("h.h5", Loading::hydrostatic)}, {}, "").axes,
              FigureAxes::hydrostatic);
}

TEST(Figure, StressPathsRunTheWholeHistoryAndMarkWhatBoundsTheStrength) {
    std::vector<AnalysedTest> tests = {analysed("peak.h5", Loading::triaxial, 50),
                                       analysed("early.h5", Loading::triaxial, 100),
                                       analysed("h.h5", Loading::hydrostatic)};
    tests[0].states.limit_kind = LimitKind::peak;
    tests[1].states.limit_kind = LimitKind::end_of_history;
    tests[2].states.limit_kind = LimitKind::maximum_pressure;
    for (auto& t : tests) {
        t.states.limit.p = t.curve.p[7];
        t.states.limit.q = t.curve.q[7];
    }
    label_tests(tests, {});
    const StressPathFigure fig = build_stress_paths(tests);
    ASSERT_EQ(fig.paths.size(), 3u);
    const auto& early = fig.paths[1];
    EXPECT_EQ(early.label, "σc = 100 MPa");
    ASSERT_EQ(early.q_mpa.size(), 10u); // from row 0, before the axial loading starts
    EXPECT_DOUBLE_EQ(early.p_mpa.front(), 100);
    EXPECT_DOUBLE_EQ(early.q_mpa.back(), 27);
    EXPECT_DOUBLE_EQ(early.p_mpa.back(), 109);
    EXPECT_EQ(fig.paths[0].mark, LimitMark::limit_state);
    EXPECT_EQ(early.mark, LimitMark::lower_bound);
    EXPECT_EQ(fig.paths[2].mark, LimitMark::none);
    EXPECT_DOUBLE_EQ(early.limit_q_mpa, 21);
    EXPECT_DOUBLE_EQ(early.limit_p_mpa, 107);
}
