// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Figures in the paper's layout (Figures 8-12): (a) deviatoric stress against axial and
// transverse strain, (b) deviatoric stress against volumetric strain; a uniaxial tension test
// shows its axial stress against its axial strain, a hydrostatic one its mean stress against its
// volumetric strain. Several tests on one figure, measured curves overlaid dashed. Also the
// stress paths of several tests in the q-p plane with their limit states. Drawn by gnuplot from
// a self-contained script (data inline) kept beside the PNG and SVG, so a figure can be restyled
// and redrawn without rerunning anything.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::curves {

struct PlotSeries {
    std::string label;
    std::vector<double> eps_a, eps_t, eps_v; // from the start of the axial loading
    std::vector<double> stress_mpa;          // the figure's stress (FigureAxes)
    std::optional<double> confining_pressure_pa;
    bool experimental = false;
};

/// What a figure's axes show, by loading:
///  deviatoric   q against eps_t (left) and eps_a (right), and q against eps_v, compression
///               positive (uniaxial compression and triaxial tests);
///  tension      sigma_a against eps_a, both tension positive (uniaxial tension);
///  hydrostatic  p against eps_v, compression positive.
enum class FigureAxes { deviatoric, tension, hydrostatic };

struct Figure {
    std::string title;
    std::string caption; // one line under the title, e.g. where the parameters come from
    FigureAxes axes = FigureAxes::deviatoric;
    std::vector<PlotSeries> series;
};

/// How a stress path's end is marked: a limit state (a peak or a plateau), a lower bound of the
/// strength (the test ended before its limit state) or not at all (a hydrostatic test).
enum class LimitMark { none, limit_state, lower_bound };

/// One test's stress path in the q-p plane, compression positive, MPa.
struct StressPath {
    std::string label;
    std::vector<double> p_mpa, q_mpa;
    LimitMark mark = LimitMark::none;
    double limit_p_mpa = 0, limit_q_mpa = 0;
};

struct StressPathFigure {
    std::string title;
    std::string caption;
    std::vector<StressPath> paths;
};

/// At most `max_points` evenly spaced samples of each series (first and last kept): a figure
/// needs no more, and an SVG of every DEM sample would be huge.
PlotSeries decimate(PlotSeries series, std::size_t max_points = 2000);
StressPath decimate(StressPath path, std::size_t max_points = 2000);

/// A gnuplot string literal that holds `text` and nothing else can leave: single-quoted (gnuplot
/// runs backquoted commands inside double quotes, not inside single ones), a quote doubled, and
/// each control character a space (a newline would end the command and start another).
std::string gnuplot_string(const std::string& text);

/// The same for a file name, which must reach gnuplot as it is: an InputError if it holds a
/// control character.
std::string gnuplot_path(const std::string& path);

/// The gnuplot script; it writes the variables png_out and svg_out, defaulting to the given
/// names. Every label and the title go into it through gnuplot_string, the names through
/// gnuplot_path.
std::string gnuplot_script(const Figure& figure, const std::string& png_name,
                           const std::string& svg_name);

/// The same for the q-p figure: every path a line, limit states filled circles, lower bounds
/// open ones.
std::string gnuplot_script(const StressPathFigure& figure, const std::string& png_name,
                           const std::string& svg_name);

/// Runs gnuplot on `script` with the outputs redirected to the given paths; throws
/// std::runtime_error with gnuplot's message if it is missing or fails.
void run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& png,
                 const std::filesystem::path& svg);

} // namespace tomodem::curves
