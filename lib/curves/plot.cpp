// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/plot.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace tomodem::curves {

namespace {

// Okabe-Ito colours: distinguishable with the common colour-vision deficiencies.
constexpr const char* palette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                   "#E69F00", "#56B4E9", "#000000", "#F0E442"};
constexpr const char* unmatched_reference_colour = "#555555";

std::string value(const std::vector<double>& v, std::size_t i) {
    return v.empty() ? "NaN" : fmt::format("{:.7g}", v[i]);
}

// Keeps evenly spaced samples, first and last among them, of vectors of n samples (an empty one
// stays empty).
void thin(std::vector<double>& v, std::size_t n, std::size_t max_points) {
    if (v.empty() || n <= max_points || max_points < 2)
        return;
    std::vector<double> out(max_points);
    for (std::size_t k = 0; k < max_points; ++k)
        out[k] = v[k * (n - 1) / (max_points - 1)];
    v.swap(out);
}

bool is_control(char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
}

// The script's head: its output names and, opened by terminals_begin, a loop drawing the PNG
// then the SVG.
std::string script_head(const std::string& png_name, const std::string& svg_name) {
    return "# Written by extract-curves. Redraw with `gnuplot <this file>` in its folder; it "
           "writes\n# png_out and svg_out (set them with -e to write elsewhere).\n"
           "if (!exists(\"png_out\")) png_out = " +
           gnuplot_path(png_name) +
           "\nif (!exists(\"svg_out\")) svg_out = " + gnuplot_path(svg_name) +
           "\nset encoding utf8\n";
}

std::string terminals_begin(int width, int height) {
    return fmt::format("do for [term = 1:2] {{\n"
                       "  if (term == 1) {{\n"
                       "    set terminal pngcairo size {0},{1} enhanced font \"Sans,11\"\n"
                       "    set output png_out\n"
                       "  }} else {{\n"
                       "    set terminal svg size {0},{1} dynamic enhanced font \"Sans,11\"\n"
                       "    set output svg_out\n"
                       "  }}\n",
                       width, height);
}

/// The caption as label 99, in small type under the title (at the figure's top, where the key
/// below the plots cannot cover it); nothing when there is none.
std::string caption_label(const std::string& caption) {
    return caption.empty() ? std::string()
                           : "  set label 99 " + gnuplot_string(caption) +
                                 " at screen 0.5, screen 0.935 center noenhanced font \",9\"\n";
}

void add_item(std::string& plot, const std::string& item) {
    plot += (plot.empty() ? "plot " : ", \\\n     ") + item;
}

} // namespace

PlotSeries decimate(PlotSeries s, std::size_t max_points) {
    const std::size_t n = s.stress_mpa.size();
    for (auto* v : {&s.eps_a, &s.eps_t, &s.eps_v, &s.stress_mpa})
        thin(*v, n, max_points);
    return s;
}

StressPath decimate(StressPath s, std::size_t max_points) {
    const std::size_t n = s.q_mpa.size();
    thin(s.p_mpa, n, max_points);
    thin(s.q_mpa, n, max_points);
    return s;
}

std::string gnuplot_string(const std::string& text) {
    std::string out = "'";
    for (char c : text) {
        if (c == '\'')
            out += "''";
        else
            out += is_control(c) ? ' ' : c;
    }
    return out + "'";
}

std::string gnuplot_path(const std::string& path) {
    if (std::any_of(path.begin(), path.end(), is_control)) {
        std::string shown = path;
        std::replace_if(shown.begin(), shown.end(), is_control, '?');
        throw InputError("the file name '" + shown +
                         "' holds a control character, which a gnuplot script cannot name");
    }
    return gnuplot_string(path);
}

std::string gnuplot_script(const Figure& fig, const std::string& png_name,
                           const std::string& svg_name) {
    // Colours: simulations in palette order; a measured curve takes the colour of the
    // simulation at the same confining pressure (within 1 %), else grey.
    std::vector<std::string> colour(fig.series.size(), unmatched_reference_colour);
    std::size_t next = 0;
    for (std::size_t i = 0; i < fig.series.size(); ++i)
        if (!fig.series[i].experimental)
            colour[i] = palette[next++ % std::size(palette)];
    for (std::size_t i = 0; i < fig.series.size(); ++i) {
        const auto& e = fig.series[i];
        if (!e.experimental || !e.confining_pressure_pa)
            continue;
        for (std::size_t j = 0; j < fig.series.size(); ++j) {
            const auto& s = fig.series[j];
            if (!s.experimental && s.confining_pressure_pa &&
                std::abs(*s.confining_pressure_pa - *e.confining_pressure_pa) <=
                    0.01 * std::max(1e6, *s.confining_pressure_pa)) {
                colour[i] = colour[j];
                break;
            }
        }
    }

    std::ostringstream g;
    g << script_head(png_name, svg_name);
    const bool tension = fig.axes == FigureAxes::tension;
    const char* stress_name = fig.axes == FigureAxes::hydrostatic ? "p" : tension ? "sigma_a" : "q";
    for (std::size_t i = 0; i < fig.series.size(); ++i) {
        const auto& s = fig.series[i];
        // The label quoted here too: a newline would end the comment, a final backslash continue
        // it.
        g << "# " << gnuplot_string(s.label) << (s.experimental ? " (measured)" : "") << "\n"
          << "$s" << i << " << EOD\n# eps_a eps_t eps_v " << stress_name << "_MPa ("
          << (tension ? "tension" : "compression") << " positive)\n";
        for (std::size_t k = 0; k < s.stress_mpa.size(); ++k)
            g << value(s.eps_a, k) << ' ' << value(s.eps_t, k) << ' ' << value(s.eps_v, k) << ' '
              << value(s.stress_mpa, k) << '\n';
        g << "EOD\n";
    }

    // Each panel plots the stress (column 4) against its strain columns; the first one present
    // in a series carries its legend entry.
    struct Panel {
        std::string x_label;
        std::vector<int> columns;
        std::string plot;
    };
    const std::string eps_v_label = "volumetric strain ε_v = ε_a + 2ε_t (compression positive)";
    std::string y_label;
    std::vector<Panel> panels;
    switch (fig.axes) {
    case FigureAxes::deviatoric:
        y_label = "deviatoric stress q = σ_a − σ_l (MPa)";
        // The transverse strain (negative when the specimen swells) left of the axial one.
        panels = {{"strain, compression positive:  ε_t (left)   ε_a (right)", {1, 2}, ""},
                  {eps_v_label, {3}, ""}};
        break;
    case FigureAxes::tension:
        y_label = "axial stress σ_a, tension positive (MPa)";
        panels = {{"axial strain ε_a, tension positive", {1}, ""}};
        break;
    case FigureAxes::hydrostatic:
        y_label = "mean stress p = (σ_a + 2σ_l)/3 (MPa)";
        panels = {{eps_v_label, {3}, ""}};
        break;
    }
    for (std::size_t i = 0; i < fig.series.size(); ++i) {
        const auto& s = fig.series[i];
        const std::string style =
            fmt::format("with lines lw {} dt {} lc rgb \"{}\"", s.experimental ? 1.5 : 2,
                        s.experimental ? 2 : 1, colour[i]);
        const std::string title = "title " + gnuplot_string(s.label) + " noenhanced";
        const std::vector<double>* strain[] = {&s.eps_a, &s.eps_t, &s.eps_v};
        for (auto& panel : panels) {
            bool titled = false;
            for (int c : panel.columns) {
                if (strain[c - 1]->empty())
                    continue;
                add_item(panel.plot, fmt::format("$s{} using {}:4 {} {}", i, c, style,
                                                 titled ? "notitle" : title));
                titled = true;
            }
        }
    }

    const bool several = panels.size() > 1;
    g << terminals_begin(several ? 1500 : 900, 640) << "  set multiplot layout 1," << panels.size()
      << " title " << gnuplot_string(fig.title) << " noenhanced font \",14\"\n"
      << "  set grid\n  set xzeroaxis lt -1\n  set yzeroaxis lt -1\n"
      << "  set key below maxrows 3\n"
      << "  set ylabel \"" << y_label << "\"\n"
      << (fig.caption.empty() ? "" : "  set tmargin 5\n") << caption_label(fig.caption);
    for (std::size_t k = 0; k < panels.size(); ++k) {
        g << "  set xlabel \"" << panels[k].x_label << "\"\n";
        if (several)
            g << "  set label 1 \"(" << static_cast<char>('a' + k)
              << ")\" at graph 0.02, graph 0.95 font \",13\"\n";
        g << "  " << (panels[k].plot.empty() ? "set multiplot next" : panels[k].plot) << "\n";
        // Drawn once, not by every panel.
        if (k == 0 && !fig.caption.empty())
            g << "  unset label 99\n";
    }
    g << "  unset multiplot\n  unset label 1\n  unset tmargin\n  set output\n"
      << "}\n";
    return g.str();
}

std::string gnuplot_script(const StressPathFigure& fig, const std::string& png_name,
                           const std::string& svg_name) {
    std::ostringstream g;
    g << script_head(png_name, svg_name);
    std::string plot, limits, lower_bounds;
    for (std::size_t i = 0; i < fig.paths.size(); ++i) {
        const auto& s = fig.paths[i];
        g << "# " << gnuplot_string(s.label) << "\n$s" << i
          << " << EOD\n# p_MPa q_MPa (compression positive)\n";
        for (std::size_t k = 0; k < s.q_mpa.size(); ++k)
            g << value(s.p_mpa, k) << ' ' << value(s.q_mpa, k) << '\n';
        g << "EOD\n";
        add_item(plot, fmt::format("$s{} using 1:2 with lines lw 2 lc rgb \"{}\" title {} "
                                   "noenhanced",
                                   i, palette[i % std::size(palette)], gnuplot_string(s.label)));
        const std::string point = fmt::format("{:.7g} {:.7g}  # {}\n", s.limit_p_mpa, s.limit_q_mpa,
                                              gnuplot_string(s.label));
        if (s.mark == LimitMark::limit_state)
            limits += point;
        else if (s.mark == LimitMark::lower_bound)
            lower_bounds += point;
    }
    // Limit states and lower bounds in black above the paths; an empty set is left out (gnuplot
    // refuses a plot of no points).
    if (!limits.empty()) {
        g << "$limits << EOD\n# p_MPa q_MPa of each limit state (peak or plateau)\n"
          << limits << "EOD\n";
        add_item(plot, "$limits using 1:2 with points pt 7 ps 1.6 lc rgb \"black\" "
                       "title \"limit state (peak or plateau)\"");
    }
    if (!lower_bounds.empty()) {
        g << "$lower_bounds << EOD\n# p_MPa q_MPa of each test that ended before its limit "
             "state\n"
          << lower_bounds << "EOD\n";
        add_item(plot, "$lower_bounds using 1:2 with points pt 6 ps 1.6 lw 2 lc rgb \"black\" "
                       "title \"lower bound (test ended before its limit state)\"");
    }
    // With a caption, the title is a label at the top as a multiplot's is, the caption under it.
    if (fig.caption.empty())
        g << terminals_begin(900, 700) << "  set title " << gnuplot_string(fig.title)
          << " noenhanced font \",14\"\n";
    else
        g << terminals_begin(900, 700) << "  set label 98 " << gnuplot_string(fig.title)
          << " at screen 0.5, screen 0.975 center noenhanced font \",14\"\n";
    g << "  set grid\n  set xzeroaxis lt -1\n  set yzeroaxis lt -1\n"
      << "  set key below maxrows 4\n"
      << "  set xlabel \"mean stress p = (σ_a + 2σ_l)/3 (MPa)\"\n"
      << "  set ylabel \"deviatoric stress q = σ_a − σ_l (MPa)\"\n"
      << (fig.caption.empty() ? "" : "  set tmargin 5\n") << caption_label(fig.caption) << "  "
      << plot << "\n"
      << "  set output\n"
      << "}\n";
    return g.str();
}

void run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& png,
                 const std::filesystem::path& svg) {
    const std::filesystem::path log =
        std::filesystem::temp_directory_path() /
        fmt::format("tomodem-gnuplot-{}-{}.log", ::getpid(), script.filename().string());
    const std::string assign =
        "png_out = " + gnuplot_path(png.string()) + "; svg_out = " + gnuplot_path(svg.string());
    const std::string script_s = script.string();
    std::vector<char*> argv = {const_cast<char*>("gnuplot"), const_cast<char*>("-e"),
                               const_cast<char*>(assign.c_str()),
                               const_cast<char*>(script_s.c_str()), nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid = 0;
    const int spawn_error = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawn_error != 0) {
        std::filesystem::remove(log);
        throw std::runtime_error("cannot run gnuplot (install gnuplot-nox, or leave out --plot)");
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::string message;
    {
        std::ifstream in(log);
        std::string line;
        while (std::getline(in, line))
            if (line.find_first_not_of(" \t^") != std::string::npos)
                message = line; // gnuplot's last non-blank line says what went wrong
    }
    std::filesystem::remove(log);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok || !std::filesystem::exists(png) || !std::filesystem::exists(svg))
        throw std::runtime_error("gnuplot failed on '" + script_s +
                                 "': " + (message.empty() ? "no output" : message));
}

} // namespace tomodem::curves
