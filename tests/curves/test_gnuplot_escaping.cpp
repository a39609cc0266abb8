// SPDX-License-Identifier: GPL-3.0-or-later
// Labels, titles and file names reach the gnuplot script as text and nothing else: no quote,
// backslash, newline, backquote or macro in them can end their string and run a command.
#include "core/error.hpp"
#include "curves/plot.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;
using namespace tomodem::curves;
namespace fs = std::filesystem;

namespace {

// Each tries a way out of a gnuplot string or comment; the commands would create `marker`.
std::vector<std::string> hostile_labels(const fs::path& marker) {
    const std::string m = marker.string();
    return {"a\nsystem \"touch " + m + "-1\"",
            "b `touch " + m + "-2`",
            "c\n! touch " + m + "-3",
            "d \\",
            "e' . system('touch " + m + "-4') . '",
            "f\" . system(\"touch " + m + "-5\") . \"",
            "g\r\n!touch " + m + "-6",
            "h $HOME ; @GPVAL_VERSION \\n \\\\ σc = 50 MPa, ü 日本"};
}

PlotSeries series(const std::string& label) {
    PlotSeries s;
    s.label = label;
    for (int i = 0; i < 20; ++i) {
        s.eps_a.push_back(1e-4 * i);
        s.eps_t.push_back(-2e-5 * i);
        s.eps_v.push_back(6e-5 * i);
        s.stress_mpa.push_back(3.0 * i);
    }
    return s;
}

std::string without_control_characters(std::string s) {
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20)
            c = ' ';
    return s;
}

} // namespace

TEST(GnuplotString, IsOneSingleQuotedStringOnOneLine) {
    for (const auto& label : hostile_labels("/x")) {
        const std::string q = gnuplot_string(label);
        ASSERT_GE(q.size(), 2u);
        EXPECT_EQ(q.front(), '\'');
        EXPECT_EQ(q.back(), '\'');
        EXPECT_EQ(q.find_first_of("\n\r"), std::string::npos) << q;
        // Inside, every quote is doubled: undoubling gives back the text.
        std::string inner, text;
        const std::string body = q.substr(1, q.size() - 2);
        for (std::size_t i = 0; i < body.size(); ++i) {
            if (body[i] == '\'') {
                ASSERT_LT(i + 1, body.size()) << "a lone quote ends the string: " << q;
                ASSERT_EQ(body[i + 1], '\'') << "a lone quote ends the string: " << q;
                ++i;
            }
            text += body[i];
        }
        EXPECT_EQ(text, without_control_characters(label));
    }
}

TEST(GnuplotString, GnuplotReadsBackExactlyTheText) {
    const auto dir = test::scratch_dir();
    const auto labels = hostile_labels(dir / "ran");
    {
        std::ofstream script(dir / "print.gnu");
        for (const auto& label : labels)
            script << "print " << gnuplot_string(label) << "\n";
    }
    const auto r =
        test::run_shell("cd " + test::shell_quote(dir.string()) + " && gnuplot print.gnu 2>&1");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::string expected;
    for (const auto& label : labels)
        expected += without_control_characters(label) + "\n";
    EXPECT_EQ(r.out, expected);
    for (const auto& f : fs::directory_iterator(dir))
        EXPECT_EQ(f.path().filename().string().rfind("ran", 0), std::string::npos)
            << "a label ran a command: " << f.path();
}

TEST(GnuplotString, NoLabelOrTitleOfAFigureRunsACommand) {
    const auto dir = test::scratch_dir();
    const auto labels = hostile_labels(dir / "ran");
    const FigureAxes axes[] = {FigureAxes::deviatoric, FigureAxes::tension,
                               FigureAxes::hydrostatic};
    for (std::size_t t = 0; t < labels.size(); ++t) {
        const auto& title = labels[t];
        Figure fig;
        fig.title = title;
        fig.axes = axes[t % std::size(axes)];
        StressPathFigure paths;
        paths.title = title;
        for (std::size_t i = 0; i < labels.size(); ++i) {
            fig.series.push_back(series(labels[i]));
            const auto& s = fig.series.back();
            paths.paths.push_back({labels[i], s.eps_a, s.stress_mpa,
                                   i % 2 ? LimitMark::lower_bound : LimitMark::limit_state,
                                   s.eps_a.back(), s.stress_mpa.back()});
        }
        fig.series.back().experimental = true;
        std::ofstream(dir / "fig.gnu") << gnuplot_script(fig, "fig.png", "fig.svg");
        std::ofstream(dir / "paths.gnu") << gnuplot_script(paths, "paths.png", "paths.svg");
        try {
            run_gnuplot(dir / "fig.gnu", dir / "fig.png", dir / "fig.svg");
            run_gnuplot(dir / "paths.gnu", dir / "paths.png", dir / "paths.svg");
        } catch (const std::exception& e) {
            ADD_FAILURE() << e.what(); // and see below whether a command ran before the error
        }
        for (const auto& f : fs::directory_iterator(dir))
            EXPECT_EQ(f.path().filename().string().rfind("ran", 0), std::string::npos)
                << "a label ran a command: " << f.path() << " (title " << title << ")";
    }
    std::ifstream in(dir / "fig.svg");
    std::stringstream svg;
    svg << in.rdbuf();
    EXPECT_NE(svg.str().find("ü 日本"), std::string::npos) << "the legend keeps the text";
    EXPECT_EQ(test::xml_error(dir / "paths.svg"), "");
}

TEST(GnuplotPath, AQuoteInAFileNameIsKeptAndAControlCharacterRefused) {
    const auto dir = test::scratch_dir() / "it's `a` \"figure\"";
    fs::create_directories(dir);
    Figure fig;
    fig.series = {series("s")};
    std::ofstream(dir / "f.gnu") << gnuplot_script(fig, "f'.png", "f'.svg");
    run_gnuplot(dir / "f.gnu", dir / "f'.png", dir / "f'.svg");
    EXPECT_TRUE(fs::exists(dir / "f'.png"));
    EXPECT_TRUE(fs::exists(dir / "f'.svg"));
    EXPECT_THROW(gnuplot_path("f\n! touch x.png"), InputError);
    EXPECT_THROW(gnuplot_script(fig, "f\r.png", "f.svg"), InputError);
    EXPECT_THROW(run_gnuplot(dir / "f.gnu", dir / "f\n.png", dir / "f.svg"), InputError);
}
