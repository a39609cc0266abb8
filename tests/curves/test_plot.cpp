// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/plot.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;
using namespace tomodem::curves;

namespace {

PlotSeries series(const std::string& label, double sc, bool experimental, std::size_t n = 50) {
    PlotSeries s;
    s.label = label;
    s.confining_pressure_pa = sc;
    s.experimental = experimental;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = 1e-4 * static_cast<double>(i);
        s.eps_a.push_back(x);
        s.eps_t.push_back(-0.2 * x);
        s.eps_v.push_back(0.6 * x);
        s.stress_mpa.push_back(3e4 * x);
    }
    return s;
}

} // namespace

TEST(Plot, DecimationKeepsTheEndsAndBoundsTheSize) {
    const auto s = decimate(series("a", 0, false, 10001), 1000);
    ASSERT_EQ(s.stress_mpa.size(), 1000u);
    EXPECT_EQ(s.eps_a.size(), 1000u);
    EXPECT_DOUBLE_EQ(s.eps_a.front(), 0);
    EXPECT_DOUBLE_EQ(s.eps_a.back(), 1.0);
    EXPECT_EQ(decimate(series("b", 0, false, 10), 1000).eps_a.size(), 10u);
}

TEST(Plot, MeasuredCurvesTakeTheColourOfTheSimulationAtTheSameConfinement) {
    Figure fig;
    fig.title = "Triaxial \"compression\"";
    fig.series = {series("σc = 50 MPa", 50e6, false), series("σc = 100 MPa", 100e6, false),
                  series("exp 100", 100e6, true), series("exp ?", 7e6, true)};
    const std::string g = gnuplot_script(fig, "f.png", "f.svg");
    EXPECT_NE(g.find("$s3 << EOD"), std::string::npos);
    EXPECT_NE(g.find("'Triaxial \"compression\"' noenhanced"), std::string::npos);
    // Series 1 and the measured curve at 100 MPa share the second palette colour, dashed.
    EXPECT_NE(g.find("$s1 using 1:4 with lines lw 2 dt 1 lc rgb \"#D55E00\""), std::string::npos);
    EXPECT_NE(g.find("$s2 using 1:4 with lines lw 1.5 dt 2 lc rgb \"#D55E00\""), std::string::npos);
    EXPECT_NE(g.find("$s3 using 1:4 with lines lw 1.5 dt 2 lc rgb \"#555555\""), std::string::npos);
}

TEST(Plot, ASeriesWithoutVolumetricStrainIsLeftOutOfPanelB) {
    Figure fig;
    auto s = series("no eps_v", 0, true);
    s.eps_v.clear();
    fig.series = {series("sim", 0, false), s};
    const std::string g = gnuplot_script(fig, "f.png", "f.svg");
    EXPECT_NE(g.find("$s1 using 1:4"), std::string::npos);
    EXPECT_EQ(g.find("$s1 using 3:4"), std::string::npos);
    EXPECT_NE(g.find("$s0 using 3:4"), std::string::npos);
}

TEST(Plot, GnuplotDrawsAPngAndAnSvg) {
    const auto dir = test::scratch_dir();
    Figure fig;
    fig.title = "Uniaxial compression";
    fig.series = {series("uniaxial compression", 0, false), series("measured", 0, true)};
    std::ofstream(dir / "fig.gnu") << gnuplot_script(fig, "fig.png", "fig.svg");
    run_gnuplot(dir / "fig.gnu", dir / "out.png", dir / "out.svg");
    const std::string png = test::read_file(dir / "out.png");
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_NE(test::read_file(dir / "out.svg").find("<svg"), std::string::npos);
    EXPECT_EQ(test::xml_error(dir / "out.svg"), "");
}

TEST(Plot, AFailingScriptReportsGnuplotsMessage) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "bad.gnu") << "plot $nothing using 1:2\n";
    try {
        run_gnuplot(dir / "bad.gnu", dir / "out.png", dir / "out.svg");
        FAIL() << "expected a failure";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("gnuplot failed"), std::string::npos) << e.what();
    }
}

TEST(Plot, EachLoadingHasItsOwnAxes) {
    Figure fig;
    fig.series = {series("sim", 0, false)};
    const std::string deviatoric = gnuplot_script(fig, "f.png", "f.svg");
    EXPECT_NE(deviatoric.find("deviatoric stress q"), std::string::npos);
    EXPECT_NE(deviatoric.find("ε_t (left)   ε_a (right)"), std::string::npos);
    EXPECT_NE(deviatoric.find("$s0 using 2:4"), std::string::npos);
    EXPECT_NE(deviatoric.find("$s0 using 3:4"), std::string::npos);
    EXPECT_NE(deviatoric.find("layout 1,2"), std::string::npos);

    fig.axes = FigureAxes::tension;
    const std::string tension = gnuplot_script(fig, "f.png", "f.svg");
    EXPECT_NE(tension.find("set ylabel \"axial stress σ_a, tension positive (MPa)\""),
              std::string::npos);
    EXPECT_NE(tension.find("set xlabel \"axial strain ε_a, tension positive\""), std::string::npos);
    EXPECT_NE(tension.find("$s0 using 1:4"), std::string::npos);
    for (const char* absent : {"ε_t (left)", "deviatoric", "mean stress", "using 2:4", "using 3:4"})
        EXPECT_EQ(tension.find(absent), std::string::npos) << absent;

    fig.axes = FigureAxes::hydrostatic;
    const std::string hydrostatic = gnuplot_script(fig, "f.png", "f.svg");
    EXPECT_NE(hydrostatic.find("set ylabel \"mean stress p"), std::string::npos);
    EXPECT_NE(hydrostatic.find("set xlabel \"volumetric strain ε_v"), std::string::npos);
    EXPECT_NE(hydrostatic.find("$s0 using 3:4"), std::string::npos);
    for (const char* absent : {"ε_t (left)", "deviatoric", "using 1:4", "using 2:4"})
        EXPECT_EQ(hydrostatic.find(absent), std::string::npos) << absent;
}

TEST(Plot, StressPathsMarkLimitStatesAndLowerBoundsApart) {
    StressPathFigure fig;
    fig.title = "paths";
    const auto path = [](const std::string& label, LimitMark mark, double q_end) {
        StressPath s;
        s.label = label;
        for (int i = 0; i <= 10; ++i) {
            s.p_mpa.push_back(q_end * i / 30.0);
            s.q_mpa.push_back(q_end * i / 10.0);
        }
        s.mark = mark;
        s.limit_p_mpa = s.p_mpa.back();
        s.limit_q_mpa = q_end;
        return s;
    };
    fig.paths = {path("peaked", LimitMark::limit_state, 30),
                 path("ended 'early'", LimitMark::lower_bound, 45),
                 path("hydro", LimitMark::none, 0)};
    const std::string g = gnuplot_script(fig, "p.png", "p.svg");
    const auto block = [&](const std::string& name) {
        const auto start = g.find("$" + name + " << EOD\n");
        return start == std::string::npos
                   ? std::string()
                   : g.substr(start, g.find("EOD\n", start + name.size() + 8) - start);
    };
    const std::string limits = block("limits"), lower = block("lower_bounds");
    EXPECT_NE(limits.find("\n10 30  # 'peaked'\n"), std::string::npos) << limits;
    EXPECT_EQ(limits.find("early"), std::string::npos) << limits;
    EXPECT_NE(lower.find("\n15 45  # 'ended ''early'''\n"), std::string::npos) << lower;
    EXPECT_EQ(lower.find("peaked"), std::string::npos) << lower;
    EXPECT_NE(g.find("pt 7 ps 1.6 lc rgb \"black\" title \"limit state (peak or plateau)\""),
              std::string::npos);
    EXPECT_NE(g.find("pt 6 ps 1.6 lw 2 lc rgb \"black\" title \"lower bound (test ended before "
                     "its limit state)\""),
              std::string::npos);
    EXPECT_NE(g.find("$s2 using 1:2 with lines"), std::string::npos);
    EXPECT_NE(g.find("title 'ended ''early''' noenhanced"), std::string::npos);

    // Without a lower bound its legend entry goes too, and gnuplot draws both files.
    fig.paths.erase(fig.paths.begin() + 1);
    const std::string reached = gnuplot_script(fig, "p.png", "p.svg");
    EXPECT_EQ(reached.find("lower bound"), std::string::npos);
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "p.gnu") << reached;
    run_gnuplot(dir / "p.gnu", dir / "p.png", dir / "p.svg");
    EXPECT_EQ(test::read_file(dir / "p.png").substr(1, 3), "PNG");
    EXPECT_EQ(test::xml_error(dir / "p.svg"), "");
}
