// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What extract-curves draws: the tests read from result files (or CSV histories), named and
// labelled for the legend, and the figure of several of them with measured curves overlaid
// (plot.hpp draws it).
#include "curves/curve.hpp"
#include "curves/curve_csv.hpp"
#include "curves/history.hpp"
#include "curves/limit_states.hpp"
#include "curves/path_stages.hpp"
#include "curves/plot.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::curves {

/// A test with its curve (compression positive), its limit states (a path: its stages) and
/// its legend label.
struct AnalysedTest {
    TestHistory history;
    Curve curve;
    LimitStates states;               // the fixed tests
    std::optional<PathAnalysis> path; // a path
    std::string label;
};

/// A short name of a test: the result's folder if the file is result.h5 (one folder per test,
/// as the pipelines write), else its stem.
std::string test_name(const std::string& path);

/// The legend labels: `labels` in order if given (one per test), else from the loading
/// ("σc = 50 MPa" for a triaxial test), the test's name appended to a label several tests share.
void label_tests(std::vector<AnalysedTest>& tests, const std::vector<std::string>& labels);

/// The figure of the tests from the start of their axial loading (a path: q against the
/// strains over the whole path), then the measured curves dashed, on the axes of their loading
/// (FigureAxes); `title` empty for one from the loading.
/// InputError when tests of different axes are mixed (hydrostatic, tension, compression) or a
/// measured curve lacks the columns the figure needs.
Figure build_figure(const std::vector<AnalysedTest>& tests,
                    const std::vector<ReferenceCurve>& measured, const std::string& title);

/// The q-p figure: each test's whole stress path (a triaxial test's hydrostatic ramp included)
/// and its limit state, a lower bound when the test ended before it (LimitKind::end_of_history);
/// a hydrostatic test has none, a path that of its last stage with one.
StressPathFigure build_stress_paths(const std::vector<AnalysedTest>& tests);

/// Writes the gnuplot script `text` to `script` and has gnuplot draw `png` and `svg` with it.
void draw_figure(const std::string& text, const std::filesystem::path& script,
                 const std::filesystem::path& png, const std::filesystem::path& svg);

} // namespace tomodem::curves
