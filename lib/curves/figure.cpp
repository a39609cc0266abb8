// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/figure.hpp"

#include "core/error.hpp"

#include <cctype>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

namespace tomodem::curves {

namespace {

const char* loading_title(Loading loading) {
    switch (loading) {
    case Loading::uniaxial_compression:
        return "Uniaxial compression";
    case Loading::uniaxial_tension:
        return "Uniaxial tension";
    case Loading::hydrostatic:
        return "Hydrostatic compression";
    case Loading::triaxial:
        return "Triaxial compression";
    case Loading::path:
        return "Loading path";
    }
    return "";
}

std::string default_label(const TestHistory& h) {
    if (h.loading == Loading::triaxial)
        return fmt::format("σc = {:g} MPa", h.confining_pressure_pa / 1e6);
    std::string label = loading_title(h.loading);
    label[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(label[0])));
    return label;
}

std::string default_title(const std::vector<AnalysedTest>& tests) {
    std::set<Loading> kinds;
    for (const auto& t : tests)
        kinds.insert(t.history.loading);
    return kinds.size() > 1 ? "Compression tests" : loading_title(*kinds.begin());
}

FigureAxes axes_of(Loading loading) {
    return loading == Loading::hydrostatic        ? FigureAxes::hydrostatic
           : loading == Loading::uniaxial_tension ? FigureAxes::tension
                                                  : FigureAxes::deviatoric;
}

// Curves are compression positive; a tension figure shows tension positive.
PlotSeries tension_positive(PlotSeries s) {
    for (auto* v : {&s.eps_a, &s.eps_t, &s.eps_v, &s.stress_mpa})
        for (double& x : *v)
            x = -x;
    return s;
}

PlotSeries in_mpa(PlotSeries s) {
    for (double& v : s.stress_mpa)
        v /= 1e6;
    return decimate(std::move(s));
}

} // namespace

std::string test_name(const std::string& path) {
    const std::filesystem::path p(path);
    if (p.stem() == "result" && p.has_parent_path() && p.parent_path().has_filename())
        return p.parent_path().filename().string();
    return p.stem().string();
}

void label_tests(std::vector<AnalysedTest>& tests, const std::vector<std::string>& labels) {
    if (!labels.empty()) {
        for (std::size_t i = 0; i < tests.size(); ++i)
            tests[i].label = labels.at(i);
        return;
    }
    std::map<std::string, int> uses;
    for (auto& t : tests)
        ++uses[t.label = default_label(t.history)];
    for (auto& t : tests)
        if (uses[t.label] > 1)
            t.label += " (" + test_name(t.history.source) + ")";
}

Figure build_figure(const std::vector<AnalysedTest>& tests,
                    const std::vector<ReferenceCurve>& measured, const std::string& title) {
    Figure fig;
    fig.title = title.empty() ? default_title(tests) : title;
    std::set<FigureAxes> axes;
    for (const auto& t : tests)
        axes.insert(axes_of(t.history.loading));
    if (axes.size() > 1)
        throw InputError("hydrostatic, tension and compression tests cannot share a figure (its "
                         "axes show p, the tensile stress or q): plot them separately");
    fig.axes = *axes.begin();
    const bool hydrostatic = fig.axes == FigureAxes::hydrostatic;
    const bool tension = fig.axes == FigureAxes::tension;
    for (const auto& t : tests) {
        const Curve part = slice_from(t.curve, t.path ? 0 : t.states.loading_start_row);
        PlotSeries s{t.label,
                     part.eps_a,
                     part.eps_t,
                     part.eps_v,
                     hydrostatic ? part.p : (tension ? part.sigma_a : part.q),
                     t.history.confining_pressure_pa,
                     false};
        fig.series.push_back(in_mpa(tension ? tension_positive(std::move(s)) : std::move(s)));
    }
    for (const auto& r : measured) {
        // A measured uniaxial test has sigma_l = 0, so its q is its axial stress.
        const auto& y = hydrostatic ? r.p : r.q;
        if (y.empty() || (hydrostatic ? r.eps_v.empty() : r.eps_a.empty()))
            throw InputError(fmt::format("'{}' has no {} columns, which a {} figure needs",
                                         r.source, hydrostatic ? "eps_v and p" : "eps_a and q",
                                         hydrostatic ? "hydrostatic"
                                         : tension   ? "tension"
                                                     : "deviatoric"));
        PlotSeries s{r.label, r.eps_a, r.eps_t, r.eps_v, y, r.confining_pressure_pa, true};
        fig.series.push_back(in_mpa(tension ? tension_positive(std::move(s)) : std::move(s)));
    }
    return fig;
}

StressPathFigure build_stress_paths(const std::vector<AnalysedTest>& tests) {
    StressPathFigure fig;
    fig.title = "Stress paths and limit states";
    for (const auto& t : tests) {
        StressPath s;
        s.label = t.label;
        for (std::size_t i = 0; i < t.curve.size(); ++i) {
            s.p_mpa.push_back(t.curve.p[i] / 1e6);
            s.q_mpa.push_back(t.curve.q[i] / 1e6);
        }
        if (t.path) {
            for (const auto& stage : t.path->stages)
                if (stage.limit_states) {
                    s.mark = stage.limit_states->limit_kind == LimitKind::end_of_history
                                 ? LimitMark::lower_bound
                                 : LimitMark::limit_state;
                    s.limit_p_mpa = stage.limit_states->limit.p / 1e6;
                    s.limit_q_mpa = stage.limit_states->limit.q / 1e6;
                }
            fig.paths.push_back(decimate(std::move(s)));
            continue;
        }
        switch (t.states.limit_kind) {
        case LimitKind::peak:
        case LimitKind::plateau:
            s.mark = LimitMark::limit_state;
            break;
        case LimitKind::end_of_history:
            s.mark = LimitMark::lower_bound;
            break;
        case LimitKind::maximum_pressure:
            s.mark = LimitMark::none;
            break;
        }
        s.limit_p_mpa = t.states.limit.p / 1e6;
        s.limit_q_mpa = t.states.limit.q / 1e6;
        fig.paths.push_back(decimate(std::move(s)));
    }
    return fig;
}

void draw_figure(const std::string& text, const std::filesystem::path& script,
                 const std::filesystem::path& png, const std::filesystem::path& svg) {
    {
        std::ofstream f(script);
        f << text;
        f.flush();
        if (!f)
            throw std::runtime_error("cannot write the gnuplot script '" + script.string() + "'");
    }
    run_gnuplot(script, png, svg);
}

} // namespace tomodem::curves
