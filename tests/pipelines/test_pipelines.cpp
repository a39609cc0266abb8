// SPDX-License-Identifier: GPL-3.0-or-later
// The Make pipelines as a user runs them: what each target builds, what a change rebuilds, and
// that a failure leaves no half-made output. The stages upstream of dem-run are stood in for
// by synthetic-result, so these run in seconds.
#include "packing/packing.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

struct Shell {
    int exit_code = -1;
    std::string out; // stdout and stderr
};

Shell sh(const std::string& command) {
    Shell r;
    FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), buf.size(), p))
        r.out += buf.data();
    const int status = ::pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1))
        ++n;
    return n;
}

const std::string synthetic = std::string(TOMODEM_TEST_BIN_DIR) + "/synthetic-result";

/// Synthetic results of a uniaxial, a hydrostatic and two triaxial tests.
fs::path make_results(const fs::path& dir) {
    const fs::path results = dir / "results";
    const std::vector<std::pair<std::string, std::string>> tests = {
        {"uc", "--loading uniaxial_compression --peak-mpa 30"},
        {"hydro", "--loading hydrostatic"},
        {"tx200", "--confinement-mpa 200 --peak-mpa 450 --shape plateau"},
        {"tx50", "--confinement-mpa 50 --peak-mpa 160 --noise-mpa 1"}};
    for (const auto& [name, args] : tests) {
        fs::create_directories(results / name);
        const auto r = sh(synthetic + " --samples 300 -o " +
                          (results / name / "result.h5").string() + " " + args);
        EXPECT_EQ(r.exit_code, 0) << r.out;
    }
    return results;
}

std::string curves_make(const fs::path& results, const fs::path& out, const std::string& args) {
    return "make --no-print-directory -f " +
           (test::source_dir() / "pipelines" / "curves.mk").string() + " BIN=" + TOMODEM_BIN_DIR +
           " RESULTS_DIR=" + results.string() + " OUT=" + out.string() + " " + args;
}

} // namespace

TEST(CurvesPipeline, DrawsEveryTestAndOneFigurePerTypeThenHasNothingLeftToDo) {
    const auto dir = test::scratch_dir();
    const auto results = make_results(dir);
    const auto out = dir / "out";
    const auto r = sh(curves_make(results, out, "-j2 curves figures"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (const char* t : {"uc", "hydro", "tx50", "tx200"})
        for (const char* f : {"curves.csv", "limits.json", "curves.png", "curves.svg"})
            EXPECT_TRUE(fs::exists(out / "07-curves" / t / f)) << t << "/" << f;
    for (const char* f :
         {"uniaxial_compression.png", "hydrostatic.svg", "triaxial.gnu", "limit-states.csv",
          "limit-states.json", "limit-states.png", "limit-states.svg", "stress-paths.png",
          "stress-paths.svg", "stress-paths.gnu"})
        EXPECT_TRUE(fs::exists(out / "08-figures" / f)) << f;
    // Every SVG beside a PNG, and well-formed.
    for (const auto& e : fs::directory_iterator(out / "08-figures"))
        if (e.path().extension() == ".png") {
            auto svg = e.path();
            EXPECT_EQ(test::xml_error(svg.replace_extension(".svg")), "") << svg;
        }
    EXPECT_FALSE(fs::exists(out / "08-figures" / "uniaxial_tension.png")); // no such test
    // Triaxial curves in order of confinement, whatever the folder order.
    const std::string gnu = test::read_file(out / "08-figures" / "triaxial.gnu");
    EXPECT_LT(gnu.find("σc = 50 MPa"), gnu.find("σc = 200 MPa"));
    const std::string summary = test::read_file(out / "08-figures" / "limit-states.csv");
    EXPECT_LT(summary.find("\nuc,"), summary.find("\nhydro,"));
    EXPECT_LT(summary.find("\ntx50,"), summary.find("\ntx200,"));

    const auto again = sh(curves_make(results, out, "curves figures"));
    ASSERT_EQ(again.exit_code, 0) << again.out;
    EXPECT_EQ(count(again.out, "extract-curves"), 0u) << again.out;
}

namespace {

/// How many points the plot titled `title` draws in a gnuplot SVG (each plot is a group holding
/// its points and, last, the legend's sample), and whether its symbol is filled.
struct SvgPoints {
    std::size_t count = 0;
    bool filled = false;
};
SvgPoints svg_points(const std::string& svg, const std::string& title) {
    SvgPoints r;
    const auto start = svg.find("<title>" + title + "</title>");
    if (start == std::string::npos)
        return r;
    const auto end = svg.find("<g id=\"gnuplot_plot_", start);
    const std::string group = svg.substr(start, end - start);
    const std::size_t uses = count(group, "<use xlink:href='#");
    r.count = uses > 0 ? uses - 1 : 0;
    const auto href = group.find("<use xlink:href='#");
    if (href != std::string::npos) {
        const auto id_start = href + 18;
        const std::string id = group.substr(id_start, group.find('\'', id_start) - id_start);
        const auto def = svg.find("id='" + id + "'");
        const std::string line =
            svg.substr(svg.rfind('<', def), svg.find('>', def) - svg.rfind('<', def));
        r.filled = line.find("fill='currentColor'") != std::string::npos;
    }
    return r;
}

} // namespace

TEST(CurvesPipeline, TheLimitStatesPlotTellsLowerBoundsFromLimitStates) {
    const auto dir = test::scratch_dir();
    const auto plot = [&](const std::string& tx50_kind) {
        std::ofstream(dir / "s.csv")
            << "# a summary as extract-curves writes it, the columns the plot reads\n"
               "test,loading,confining_pressure_MPa,limit_kind,q_limit_MPa,q_transition_MPa\n"
               "uc,uniaxial_compression,0,peak,30,25\n"
               "hydro,hydrostatic,400,maximum_pressure,0,nan\n"
               "tx50,triaxial,50,"
            << tx50_kind << ",150,nan\ntx200,triaxial,200,plateau,300,250\n";
        const auto r =
            sh("cd " + test::shell_quote(dir.string()) +
               " && gnuplot -e \"summary='s.csv'; "
               "png_out='l.png'; svg_out='l.svg'\" " +
               test::shell_quote((test::source_dir() / "pipelines" / "limit-states.gnu").string()));
        EXPECT_EQ(r.exit_code, 0) << r.out;
        EXPECT_EQ(test::xml_error(dir / "l.svg"), "");
        return test::read_file(dir / "l.svg");
    };
    const std::string reached = "limit state (peak or plateau)",
                      lower = "lower bound (test ended before its limit state)";
    const std::string ended = plot("end_of_history");
    EXPECT_EQ(svg_points(ended, reached).count, 2u) << ended;
    EXPECT_EQ(svg_points(ended, lower).count, 1u);
    EXPECT_TRUE(svg_points(ended, reached).filled);
    EXPECT_FALSE(svg_points(ended, lower).filled);
    const std::string peaked = plot("peak");
    EXPECT_EQ(svg_points(peaked, reached).count, 3u);
    EXPECT_EQ(svg_points(peaked, lower).count, 0u);
}

TEST(CurvesPipeline, AChangedParameterOrInputRedrawsExactlyWhatDependsOnIt) {
    const auto dir = test::scratch_dir();
    const auto results = make_results(dir);
    const auto out = dir / "out";
    ASSERT_EQ(sh(curves_make(results, out, "-j2 curves figures")).exit_code, 0);

    // The bulk modulus range concerns the hydrostatic test only.
    auto r = sh(curves_make(results, out, "curves figures CURVES_HYDRO_FIT_RANGE=2MPa:30MPa"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(count(r.out, "extract-curves " + (results / "hydro").string()), 2u) << r.out;
    EXPECT_EQ(count(r.out, "--summary"), 1u) << r.out;
    EXPECT_EQ(count(r.out, "07-curves/uc/"), 0u) << r.out;
    EXPECT_EQ(count(r.out, "triaxial"), 0u) << r.out;

    // A new result for one test: its curves, its figure and the summary.
    fs::last_write_time(results / "tx50" / "result.h5", fs::file_time_type::clock::now());
    r = sh(curves_make(results, out, "curves figures CURVES_HYDRO_FIT_RANGE=2MPa:30MPa"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(count(r.out, "07-curves/tx50/curves.csv"), 1u) << r.out;
    EXPECT_EQ(count(r.out, "--plot " + (out / "08-figures" / "triaxial").string()), 1u) << r.out;
    EXPECT_EQ(count(r.out, "--summary"), 1u) << r.out;
    EXPECT_EQ(count(r.out, "07-curves/tx200/"), 0u) << r.out;
    EXPECT_EQ(count(r.out, "uniaxial_compression"), 0u) << r.out;
}

TEST(CurvesPipeline, ABadResultFailsItsStageAndLeavesNoOutput) {
    const auto dir = test::scratch_dir();
    const auto results = make_results(dir);
    std::ofstream(results / "tx200" / "result.h5") << "not a result\n";
    const auto out = dir / "out";
    const auto r = sh(curves_make(results, out, "-k curves"));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("extract-curves: error: '" + (results / "tx200" / "result.h5").string() +
                         "' is not an HDF5 file"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(out / "07-curves" / "tx200" / "curves.csv"));
    EXPECT_TRUE(test::leftover_temporaries(out / "07-curves" / "tx200").empty());
    EXPECT_TRUE(fs::exists(out / "07-curves" / "tx50" / "curves.csv")); // -k: the others go on
}

// Make expands a variable where it is read, and exports command-line variables, expanded, to
// every recipe: a Make reference in a value would run. Each is refused before anything runs.
TEST(Pipelines, AMakeReferenceInAParameterIsRefusedBeforeItRuns) {
    const auto dir = test::scratch_dir();
    const auto pwned = dir / "PWNED";
    const std::string touch = "'$(shell touch " + pwned.string() + ")'";
    const std::string concrete = "make --no-print-directory -n -f " +
                                 (test::source_dir() / "pipelines" / "concrete.mk").string() +
                                 " BIN=" + dir.string() + " OUT=" + (dir / "out").string();
    const std::string demo = "make --no-print-directory -n -f " +
                             (test::source_dir() / "pipelines" / "demo.mk").string() +
                             " BIN=" + dir.string() + " OUT=" + (dir / "out").string();
    for (const std::string& cmd :
         {"make --no-print-directory -n -C " + test::source_dir().string() + " demo SCAN=" + touch,
          concrete + " POROSITY=" + touch, "POROSITY=" + touch + " " + concrete,
          "STRAIN_RATE_tx50=" + touch + " " + concrete,
          "DEMO_EXPECTED_WARNINGS='x$$|$(shell touch " + pwned.string() + ")' " + demo}) {
        const auto r = sh(cmd);
        EXPECT_NE(r.exit_code, 0) << cmd;
        EXPECT_NE(r.out.find("*** "), std::string::npos) << cmd << "\n" << r.out;
        EXPECT_FALSE(fs::exists(pwned)) << cmd;
    }
    // A regular expression keeps its anchor.
    const auto anchored = sh("DEMO_EXPECTED_WARNINGS='a$$' " + demo + " help");
    EXPECT_EQ(anchored.exit_code, 0) << anchored.out;
}

TEST(Pipelines, HelpListsTargetsAndParameters) {
    for (const char* mk : {"curves.mk", "concrete.mk", "demo.mk"}) {
        const auto r = sh("make --no-print-directory -f " +
                          (test::source_dir() / "pipelines" / mk).string() + " help");
        ASSERT_EQ(r.exit_code, 0) << mk << ": " << r.out;
        for (const char* s : {"CURVES_FIT_RANGE", "EXPERIMENTAL_<type>", "figures", "BIN=", "help"})
            EXPECT_NE(r.out.find(s), std::string::npos) << mk << ": " << s;
        if (std::string(mk) != "curves.mk") {
            for (const char* s : {"CONFINEMENTS", "SCAN="})
                EXPECT_NE(r.out.find(s), std::string::npos) << mk << ": " << s;
        }
    }
}

namespace {

/// A BIN directory for concrete.mk: the real specimen tools and extract-curves behind wrappers
/// that log each call, and fake-dem-run and fake-calibrate for dem-run and calibrate.
struct ConcreteBin {
    fs::path dir, log;

    explicit ConcreteBin(const fs::path& scratch)
        : dir(scratch / "bin"), log(scratch / "calls.log") {
        fs::create_directories(dir);
        for (const char* tool :
             {"convert-scan", "segment-pores", "segment-aggregates", "mesh-cube", "pack-spheres",
              "import-packing", "tag-phases", "extract-curves"}) {
            const fs::path real = fs::path(TOMODEM_BIN_DIR) / tool;
            std::ofstream(dir / tool)
                << "#!/usr/bin/env bash\necho \"" << tool << " $*\" >> \"$PIPELINE_LOG\"\nexec "
                << real.string() << " \"$@\"\n";
            fs::permissions(dir / tool, fs::perms::owner_all, fs::perm_options::add);
        }
        fs::copy_file(test::source_dir() / "tests" / "pipelines" / "fake-dem-run", dir / "dem-run");
        fs::copy_file(test::source_dir() / "tests" / "pipelines" / "fake-calibrate",
                      dir / "calibrate");
    }

    /// make -f concrete.mk with this BIN and a small specimen, tagged from the phantom's true
    /// labels unless `segment`.
    std::string make(const fs::path& out, const std::string& args, bool segment = false,
                     const std::string& makefile = "concrete.mk") const {
        const std::string labels =
            segment ? "" : " LABELS=" + (test::source_dir() / "sample_data" / "truth.vdb").string();
        return "PIPELINE_LOG=" + log.string() + " SYNTHETIC_RESULT=" + synthetic +
               " make --no-print-directory -f " +
               (test::source_dir() / "pipelines" / makefile).string() + " BIN=" + dir.string() +
               " OUT=" + out.string() + labels + " SPHERES=300 CUBE_EDGE=0.012 " + args;
    }

    /// Calls logged since the last take(), then the log is cleared.
    std::string take() const {
        const std::string calls = test::read_file(log);
        fs::remove(log);
        return calls;
    }
};

std::size_t calls_of(const std::string& log, const std::string& tool) {
    return count(log, "\n" + tool + " ") + (log.rfind(tool + " ", 0) == 0 ? 1 : 0);
}

} // namespace

TEST(ConcretePipeline, RunsEveryStageOnceInDependencyOrderThenHasNothingLeftToDo) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto r = sh(bin.make(out, "-j2"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "mesh-cube"), 1u) << log;
    EXPECT_EQ(calls_of(log, "pack-spheres"), 1u);
    EXPECT_EQ(calls_of(log, "tag-phases"), 1u);
    EXPECT_EQ(calls_of(log, "dem-run"), 8u); // uc ut hydro tx50 tx100 tx200 tx400 tx650
    // Under make -j2 each run gets one thread (DEM_THREADS=auto).
    EXPECT_EQ(count(log, "--threads 1\n"), 8u) << log;
    // 8 tests + 4 figures (one per test type) + the summary.
    EXPECT_EQ(calls_of(log, "extract-curves"), 13u);
    EXPECT_LT(log.find("mesh-cube"), log.find("pack-spheres"));
    EXPECT_LT(log.find("pack-spheres"), log.find("tag-phases"));
    EXPECT_LT(log.find("tag-phases"), log.find("dem-run"));
    for (const char* f : {"03-mesh/mesh.h5", "04-packing/packing.h5", "05-specimen/specimen.h5",
                          "06-tests/tx650/scene.toml", "06-tests/tx650/result.h5",
                          "07-curves/ut/curves.csv", "08-figures/triaxial.png",
                          "08-figures/uniaxial_tension.svg", "08-figures/limit-states.csv"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    // Every stage records its parameters.
    EXPECT_NE(test::read_file(out / "04-packing" / "params").find("--spheres\n300\n"),
              std::string::npos);
    const std::string scene = test::read_file(out / "06-tests" / "tx650" / "scene.toml");
    EXPECT_NE(scene.find("type = \"triaxial\"\n"), std::string::npos) << scene;
    EXPECT_NE(scene.find("confining_pressure = 650e6\n"), std::string::npos) << scene;
    EXPECT_NE(scene.find("[materials.aggregate]\n"), std::string::npos) << scene;

    ASSERT_EQ(sh(bin.make(out, "-j2")).exit_code, 0);
    EXPECT_EQ(bin.take(), "");
}

TEST(ConcretePipeline, TriaxialTestsStopAtTheirLimitStateUnlessAskedNot) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const std::string scenes = (out / "06-tests" / "tx50" / "scene.toml").string() + " " +
                               (out / "06-tests" / "uc" / "scene.toml").string();
    ASSERT_EQ(sh(bin.make(out, scenes)).exit_code, 0);
    const auto tx50 = [&] { return test::read_file(out / "06-tests" / "tx50" / "scene.toml"); };
    EXPECT_NE(tx50().find("[stop]\naxial_strain = 0.015\n"), std::string::npos) << tx50();
    EXPECT_NE(tx50().find("limit_state = true\n"), std::string::npos) << tx50();
    const std::string uc = test::read_file(out / "06-tests" / "uc" / "scene.toml");
    EXPECT_EQ(uc.find("limit_state"), std::string::npos) << uc; // its post-peak branch is wanted
    ASSERT_EQ(sh(bin.make(out, scenes + " LIMIT_STATE=no")).exit_code, 0);
    EXPECT_EQ(tx50().find("limit_state"), std::string::npos) << tx50();
    const auto bad = sh(bin.make(out, scenes + " LIMIT_STATE=maybe"));
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.out.find("LIMIT_STATE='maybe': choose yes or no"), std::string::npos) << bad.out;
}

TEST(ConcretePipeline, TheRateControlIsSetPerTest) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto scene = [&](const char* test) {
        return test::read_file(out / "06-tests" / test / "scene.toml");
    };
    const std::string scenes = (out / "06-tests" / "tx50" / "scene.toml").string() + " " +
                               (out / "06-tests" / "tx650" / "scene.toml").string();
    ASSERT_EQ(sh(bin.make(out, scenes)).exit_code, 0);
    EXPECT_EQ(scene("tx650").find("max_rate_factor"), std::string::npos) << "none by default";
    ASSERT_EQ(sh(bin.make(out, scenes + " MAX_RATE_FACTOR_tx650=4")).exit_code, 0);
    EXPECT_NE(scene("tx650").find("[numerics]\nmax_rate_factor = 4\n"), std::string::npos)
        << scene("tx650");
    EXPECT_EQ(scene("tx50").find("max_rate_factor"), std::string::npos) << scene("tx50");
    // Density scaling likewise, off unless asked for; anything but yes or no is refused.
    EXPECT_EQ(scene("tx650").find("density_scaling"), std::string::npos) << scene("tx650");
    ASSERT_EQ(sh(bin.make(out, scenes + " DENSITY_SCALING=yes DENSITY_SCALING_tx50=no")).exit_code,
              0);
    EXPECT_NE(scene("tx650").find("\ndensity_scaling = true\n"), std::string::npos)
        << scene("tx650");
    EXPECT_EQ(scene("tx50").find("density_scaling"), std::string::npos) << scene("tx50");
    const auto bad = sh(bin.make(out, scenes + " DENSITY_SCALING_tx50=maybe"));
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.out.find("DENSITY_SCALING_tx50='maybe': choose yes or no"), std::string::npos)
        << bad.out;
}

TEST(ConcretePipeline, TheWeakenedMortarPairRunsWithHalfTheMortarsStrengthsAndFeedsTheFinding) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const std::string args = "TESTS='uc tx50 tx200' WEAKENED_MORTAR=yes -j2";
    auto r = sh(bin.make(out, args));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "dem-run"), 5u) << log; // three tests, uc and tx200 weakened
    const auto weakened = out / "06-weakened-mortar";
    for (const char* t : {"uc", "tx200"})
        EXPECT_TRUE(fs::exists(weakened / t / "result.h5")) << t;
    EXPECT_FALSE(fs::exists(weakened / "tx50"));
    // The weakened scene is the test's own with T and C0 halved, nothing else changed.
    const std::string own = test::read_file(out / "06-tests" / "tx200" / "scene.toml");
    std::string expected = own;
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"tensile_strength = 3.5e6             # T, Pa",
              "tensile_strength = 1750000  # halved for the weakened-mortar tests (3.5e6)"},
             {"cohesion = 10e6                      # C0, Pa",
              "cohesion = 5000000  # halved for the weakened-mortar tests (10e6)"}}) {
        const auto at = expected.find(from);
        ASSERT_NE(at, std::string::npos) << from << "\n" << own;
        expected.replace(at, from.size(), to);
    }
    EXPECT_EQ(test::read_file(weakened / "tx200" / "scene.toml"), expected);
    // extract-curves draws the limit states with both weakened results.
    const auto summary = log.find("--summary");
    ASSERT_NE(summary, std::string::npos) << log;
    const std::string call = log.substr(log.rfind('\n', summary) + 1,
                                        log.find('\n', summary) - log.rfind('\n', summary) - 1);
    EXPECT_NE(call.find("--weakened-mortar " + (weakened / "uc" / "result.h5").string() + " " +
                        (weakened / "tx200" / "result.h5").string()),
              std::string::npos)
        << call;
    const auto finding = "# finding: at high confinement the limit state depends little on the "
                         "mortar's strength";
    EXPECT_NE(test::read_file(out / "08-figures" / "limit-states.csv").find(finding),
              std::string::npos);

    r = sh(bin.make(out, args));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(bin.take(), "") << "nothing left to do";
    // Without the pair the limit states are drawn again, without the finding.
    r = sh(bin.make(out, "TESTS='uc tx50 tx200'"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    EXPECT_EQ(calls_of(log, "dem-run"), 0u) << log;
    EXPECT_NE(log.find("--summary"), std::string::npos) << log;
    EXPECT_EQ(log.find("--weakened-mortar"), std::string::npos) << log;
    EXPECT_EQ(test::read_file(out / "08-figures" / "limit-states.csv").find(finding),
              std::string::npos);
    const auto bad = sh(bin.make(out, "WEAKENED_MORTAR=maybe"));
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.out.find("WEAKENED_MORTAR='maybe': choose yes or no"), std::string::npos)
        << bad.out;
}

TEST(ConcretePipeline, EveryDemRunGoesThroughTheLauncherAndAHostileOneIsRefused) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    // A stand-in for srun: logs its own arguments, then runs the command it was given.
    const auto launcher = dir / "launch";
    // Its line names what it launched, since the runs of make -j2 log in any order.
    std::ofstream(launcher) << "#!/usr/bin/env bash\n"
                               "echo \"launch $1 $2 $(basename \"$3\") $4\" >> \"$PIPELINE_LOG\"\n"
                               "shift 2\nexec \"$@\"\n";
    fs::permissions(launcher, fs::perms::owner_all, fs::perm_options::add);
    const auto out = dir / "out";
    const auto r =
        sh(bin.make(out, "-j2 CONFINEMENTS=50 DEM_LAUNCH='" + launcher.string() + " -n1 -c2'"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "dem-run"), 4u) << log; // uc ut hydro tx50
    EXPECT_EQ(calls_of(log, "launch"), 4u) << log;
    for (const char* t : {"uc", "ut", "hydro", "tx50"})
        EXPECT_EQ(count(log, "launch -n1 -c2 dem-run " +
                                 (out / "06-tests" / t / "scene.toml").string() + "\n"),
                  1u)
            << t << "\n"
            << log;
    EXPECT_TRUE(fs::exists(out / "06-tests" / "tx50" / "result.h5"));
    // The launcher is not a parameter of the results: changing it reruns nothing.
    ASSERT_EQ(sh(bin.make(out, "CONFINEMENTS=50")).exit_code, 0);
    EXPECT_EQ(bin.take(), "");

    const auto hostile =
        sh(bin.make(dir / "out2", "DEM_LAUNCH='srun;touch " + (dir / "PWNED").string() + "'"));
    EXPECT_NE(hostile.exit_code, 0);
    EXPECT_NE(hostile.out.find("DEM_LAUNCH="), std::string::npos) << hostile.out;
    EXPECT_FALSE(fs::exists(dir / "PWNED"));
    EXPECT_FALSE(fs::exists(dir / "out2"));
}

TEST(ConcretePipeline, AChangedParameterRerunsExactlyTheStagesDownstreamOfIt) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    ASSERT_EQ(sh(bin.make(out, "-j2 CONFINEMENTS='50 200'")).exit_code, 0);
    bin.take();

    // One test's strain rate: that test, its curves, its figure and the summary.
    auto r = sh(bin.make(out, "CONFINEMENTS='50 200' STRAIN_RATE_tx200=0.1"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "dem-run"), 1u) << log;
    EXPECT_NE(log.find("06-tests/tx200/scene.toml --threads 0\n"), std::string::npos) << log;
    EXPECT_EQ(calls_of(log, "extract-curves"), 3u) << log;
    EXPECT_EQ(calls_of(log, "tag-phases"), 0u) << log;

    // The packing seed: packing, tags, every test and curve; not the mesh.
    r = sh(bin.make(out, "CONFINEMENTS='50 200' STRAIN_RATE_tx200=0.1 PACKING_SEED=2"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    EXPECT_EQ(calls_of(log, "mesh-cube"), 0u) << log;
    EXPECT_EQ(calls_of(log, "pack-spheres"), 1u) << log;
    EXPECT_EQ(calls_of(log, "tag-phases"), 1u) << log;
    EXPECT_EQ(calls_of(log, "dem-run"), 5u) << log;

    // A material fragment: every test, not the specimen.
    fs::copy_file(test::source_dir() / "pipelines" / "materials" / "mortar.toml",
                  dir / "mortar.toml");
    std::ofstream(dir / "mortar.toml", std::ios::app) << "# edited\n";
    r = sh(bin.make(out, "CONFINEMENTS='50 200' STRAIN_RATE_tx200=0.1 PACKING_SEED=2 "
                         "MATERIALS_MORTAR=" +
                             (dir / "mortar.toml").string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    EXPECT_EQ(calls_of(log, "pack-spheres"), 0u) << log;
    EXPECT_EQ(calls_of(log, "dem-run"), 5u) << log;
}

// A rebuild stamps the new commit into every tool (cmake/WriteVersion.cmake); the pipelines
// depend on the tools' content hashes, which leave that stamp out, so only a tool whose code
// changed reruns what it made.
TEST(ToolContentHash, LeavesOutTheCommitStampAndSeesEverythingElse) {
    const auto dir = test::scratch_dir();
    const fs::path tool = dir / "mesh-cube";
    fs::copy_file(fs::path(TOMODEM_BIN_DIR) / "mesh-cube", tool);
    const std::string hash_tool = (test::source_dir() / "pipelines" / "tool-content-hash").string();
    const auto hash = [&] {
        const auto r = sh(hash_tool + " " + tool.string());
        EXPECT_EQ(r.exit_code, 0) << r.out;
        return r.out;
    };
    const std::string before = hash();
    ASSERT_EQ(before.size(), 65u) << before; // 64 hex digits and a line end
    // Another commit in the stamp (what a rebuild after a commit elsewhere makes).
    std::string stamp = "0123456-another-commit";
    stamp.resize(64, '\0');
    std::ofstream(dir / "stamp", std::ios::binary) << stamp;
    // objcopy OPTION into a copy, which then replaces the tool.
    const auto rewrite = [&](const std::string& option) {
        const fs::path other = dir / "other";
        ASSERT_EQ(sh("objcopy " + option + " " + tool.string() + " " + other.string()).exit_code,
                  0);
        fs::rename(other, tool);
        fs::permissions(tool, fs::perms::owner_all, fs::perm_options::add);
    };
    rewrite("--update-section .tomodem_commit=" + (dir / "stamp").string());
    EXPECT_NE(sh(tool.string() + " --version").out.find("git 0123456-another-commit"),
              std::string::npos)
        << "the section is the stamp the tool reports";
    EXPECT_EQ(hash(), before);
    // Any other change is seen.
    std::ofstream(dir / "extra") << "code";
    rewrite("--add-section .extra=" + (dir / "extra").string());
    EXPECT_NE(hash(), before);
}

TEST(ConcretePipeline, ATouchedToolRerunsNothingAChangedOneWhatItMade) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    ASSERT_EQ(sh(bin.make(out, "-j2 CONFINEMENTS=50")).exit_code, 0);
    bin.take();
    // Rebuilt, the same content: nothing reruns.
    for (const char* t : {"pack-spheres", "dem-run", "extract-curves"})
        fs::last_write_time(bin.dir / t,
                            fs::file_time_type::clock::now() + std::chrono::seconds(2));
    auto r = sh(bin.make(out, "CONFINEMENTS=50"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(bin.take(), "");
    // pack-spheres changed: the packing and everything after it, not the mesh.
    std::ofstream(bin.dir / "pack-spheres", std::ios::app) << "# changed\n";
    r = sh(bin.make(out, "CONFINEMENTS=50"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "mesh-cube"), 0u) << log;
    EXPECT_EQ(calls_of(log, "pack-spheres"), 1u) << log;
    EXPECT_EQ(calls_of(log, "tag-phases"), 1u) << log;
    EXPECT_EQ(calls_of(log, "dem-run"), 4u) << log;
}

TEST(ConcretePipeline, AFailedTestLeavesNoResultAndTheOthersGoOn) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto r =
        sh("FAKE_FAIL=tx200 " + bin.make(out, "-k CONFINEMENTS='50 200' TESTS='uc tx50 tx200'"));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("simulated failure"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out / "06-tests" / "tx200" / "result.h5")); // .DELETE_ON_ERROR
    EXPECT_TRUE(fs::exists(out / "07-curves" / "tx50" / "curves.csv"));
    EXPECT_TRUE(fs::exists(out / "08-figures" / "uniaxial_compression.png"));
    EXPECT_FALSE(fs::exists(out / "08-figures" / "triaxial.png"));
}

TEST(DemoPipeline, ExpectedWarningsAreOneLineAndEveryOtherStandsOut) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const std::string args = "CONFINEMENTS=50 TESTS='uc tx50' "
                             "DEMO_EXPECTED_WARNINGS='simulated warning \\(tx50\\)'";
    // A failing tool's error reaches the terminal even though its warnings are kept.
    auto r = sh("FAKE_FAIL=uc FAKE_WARN='uc tx50' " + bin.make(out, args, false, "demo.mk"));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("dem-run: error: simulated failure"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dem-run: warning: simulated warning (uc)"), std::string::npos) << r.out;

    r = sh("FAKE_WARN='uc tx50' " + bin.make(out, args, false, "demo.mk"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    // While the pipeline runs, no warning is printed; at the end, one line for the expected
    // one and the other in full.
    std::istringstream lines(r.out);
    std::string line;
    std::size_t summary = 0, unexpected = 0;
    while (std::getline(lines, line)) {
        if (line.find("warning:") != std::string::npos) {
            EXPECT_EQ(line.rfind("demo: not expected: ", 0), 0u) << line;
        }
        summary +=
            line.rfind("demo: 1 expected warnings about what its tests do not reach", 0) == 0;
        unexpected += line == "demo: not expected: dem-run: warning: simulated warning (uc)";
    }
    EXPECT_EQ(summary, 1u) << r.out;
    EXPECT_EQ(unexpected, 1u) << r.out;
    const std::string kept = test::read_file(out / "warnings.txt");
    EXPECT_NE(kept.find("simulated warning (tx50)"), std::string::npos) << kept;
    EXPECT_NE(kept.find("simulated warning (uc)"), std::string::npos) << kept;
}

TEST(CampaignPipeline, CalibratesTheConstituentsThenLoadsTheConcreteWithThem) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto targets = test::source_dir() / "pipelines" / "targets";
    const std::string args = "CONFINEMENTS=50 TESTS='uc tx50'";
    auto r = sh(bin.make(out, args, false, "campaign.mk"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    auto calls = bin.take();
    const auto cal = out / "05-calibration";
    EXPECT_EQ(calls_of(calls, "calibrate"), 3u) << calls;
    EXPECT_NE(calls.find("calibrate " + (cal / "mortar-scene.toml").string() + " --targets " +
                         (targets / "r30a7-mortar.toml").string()),
              std::string::npos)
        << calls;
    EXPECT_NE(calls.find("calibrate " + (cal / "rock-scene.toml").string() + " --targets " +
                         (targets / "r30a7-rock.toml").string()),
              std::string::npos)
        << calls;
    EXPECT_NE(calls.find("calibrate " + (cal / "interface-scene.toml").string() +
                         " --targets  --concrete-compressive-strength 29e6 --triaxial-limit "
                         "50MPa:175MPa --triaxial-limit 650MPa:1000MPa"),
              std::string::npos)
        << calls;
    // The mortar and the rock are calibrated before the interface, which starts from them, and
    // the tests run with all three.
    EXPECT_LT(calls.find("rock-scene.toml"), calls.find("interface-scene.toml")) << calls;
    EXPECT_LT(calls.find("interface-scene.toml"), calls.find("dem-run ")) << calls;
    const std::string interface_scene = test::read_file(cal / "interface-scene.toml");
    EXPECT_NE(interface_scene.find("[materials.aggregate]\n# fake calibration of " +
                                   (cal / "rock-scene.toml").string()),
              std::string::npos)
        << interface_scene;
    for (const char* t : {"uc", "tx50"}) {
        const std::string scene = test::read_file(out / "06-tests" / t / "scene.toml");
        EXPECT_NE(scene.find("# fake calibration of " + (cal / "mortar-scene.toml").string()),
                  std::string::npos)
            << scene;
        EXPECT_NE(scene.find("[interface]\n# fake calibration of"), std::string::npos) << scene;
        EXPECT_NE(scene.find("degradation_factor = 2.5"), std::string::npos) << scene;
        EXPECT_NE(scene.find("sheared_link_reference = \"touching_distance\""), std::string::npos)
            << scene;
    }
    EXPECT_NE(test::read_file(cal / "mortar-scene.toml")
                  .find("sheared_link_reference = \"touching_distance\""),
              std::string::npos);
    // Its triaxial tests are capped where a limit state at high confinement is still found.
    EXPECT_NE(test::read_file(out / "06-tests" / "tx50" / "scene.toml")
                  .find("[stop]\naxial_strain = 0.0625\n"),
              std::string::npos);
    EXPECT_TRUE(fs::exists(out / "08-figures" / "limit-states.csv"));
    // Quiet calibrations can be followed in their logs.
    for (const char* c : {"mortar", "rock", "interface"})
        EXPECT_TRUE(fs::exists(cal / (std::string(c) + ".log"))) << c;

    // Nothing reruns; a changed rock target recalibrates the rock, and since its material came
    // out the same, nothing after it.
    r = sh(bin.make(out, args, false, "campaign.mk"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    calls = bin.take();
    EXPECT_EQ(calls_of(calls, "calibrate") + calls_of(calls, "dem-run"), 0u) << calls;
    const auto rock = dir / "rock.toml";
    fs::copy_file(targets / "r30a7-rock.toml", rock);
    std::ofstream(rock, std::ios::app) << "# edited\n";
    r = sh(bin.make(out, args + " TARGETS_ROCK=" + rock.string(), false, "campaign.mk"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    calls = bin.take();
    EXPECT_EQ(calls_of(calls, "calibrate"), 1u) << calls;
    EXPECT_NE(calls.find("--targets " + rock.string()), std::string::npos) << calls;
    EXPECT_EQ(calls_of(calls, "dem-run"), 0u) << calls;
}

TEST(ConcretePipeline, TheHydrostaticCycleAndTheOedometricTestAreLoadingPaths) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto tests = out / "06-tests";
    const std::string scenes = (tests / "hydrocycle" / "scene.toml").string() + " " +
                               (tests / "oedo" / "scene.toml").string();
    auto r =
        sh(bin.make(out, "TESTS='hydrocycle oedo' HYDRO_PRESSURE=100e6 HYDRO_UNLOAD_PRESSURE=10e6 "
                         "OEDO_STRESS=50e6 PRESSURE_RATE=1e11 STRAIN_RATE=10 specimen " +
                             scenes));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string cycle = test::read_file(tests / "hydrocycle" / "scene.toml");
    const std::string oedo = test::read_file(tests / "oedo" / "scene.toml");
    EXPECT_NE(cycle.find("type = \"path\""), std::string::npos) << cycle;
    EXPECT_EQ(count(cycle, "kind = \"hydrostatic\""), 3u) << cycle;
    EXPECT_NE(cycle.find("mean_stress = 100e6\nstress_rate = 1e11\n[[loading.stage]]\nkind = "
                         "\"hydrostatic\"\nmean_stress = 10e6"),
              std::string::npos)
        << cycle;
    EXPECT_NE(oedo.find("kind = \"oedometric\"\naxial_strain_rate = 10\nstop_axial_stress = 50e6"),
              std::string::npos)
        << oedo;
    // dem-run itself runs them, each stage ending as its scene says.
    for (const char* t : {"hydrocycle", "oedo"}) {
        const auto result = dir / (std::string(t) + ".h5");
        const auto stages = dir / (std::string(t) + "-stages.csv");
        r = sh(std::string(TOMODEM_BIN_DIR) + "/dem-run " + (tests / t / "scene.toml").string() +
               " -o " + result.string() + " --packing " +
               (out / "05-specimen" / "specimen.h5").string() + " --threads 1 -q && " +
               TOMODEM_BIN_DIR + "/extract-curves " + result.string() + " --stages " +
               stages.string() + " -q");
        ASSERT_EQ(r.exit_code, 0) << t << ": " << r.out;
        const std::string table = test::read_file(stages);
        EXPECT_EQ(count(table, std::string("\n") + t + ","), t == std::string("oedo") ? 1u : 3u)
            << table;
        EXPECT_EQ(count(table, t == std::string("oedo") ? ",oedometric,no,loading,axial_stress"
                                                        : ",pressure_reached"),
                  t == std::string("oedo") ? 1u : 3u)
            << table;
    }
}

TEST(ConcretePipeline, DryRunShowsTheWiringWithoutRunningAnything) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto r = sh(bin.make(out, "-n"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(bin.take(), "");
    EXPECT_FALSE(fs::exists(out / "03-mesh" / "mesh.h5"));
    EXPECT_EQ(count(r.out, "/dem-run " + (out / "06-tests").string()), 8u) << r.out;
    EXPECT_LT(r.out.find("/mesh-cube "), r.out.find("/pack-spheres "));
    EXPECT_LT(r.out.find("/tag-phases "), r.out.find("/dem-run "));
    EXPECT_NE(r.out.find("--plot " + (out / "08-figures" / "triaxial").string()),
              std::string::npos);
}

// make -jN starts the runs in the order it meets them: the longest first (the triaxial tests
// by decreasing confinement, a weakened-mortar test beside its full one, then the loading paths
// and the rest), so that the 650 MPa test does not start last and finish alone.
TEST(ConcretePipeline, TheTestsStartLongestFirst) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    const auto r = sh(bin.make(out, "-n TESTS='uc ut hydrocycle oedo tx50 tx650 tx200' "
                                    "CONFINEMENTS='50 200 650' WEAKENED_MORTAR=yes"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::vector<std::string> started;
    const std::string run = "/dem-run ";
    for (std::size_t at = r.out.find(run + out.string()); at != std::string::npos;
         at = r.out.find(run + out.string(), at + 1)) {
        const auto scene =
            r.out.substr(at + run.size(), r.out.find(' ', at + run.size()) - at - run.size());
        const auto test_dir = fs::path(scene).parent_path();
        started.push_back(test_dir.parent_path().filename().string() + "/" +
                          test_dir.filename().string());
    }
    const std::vector<std::string> longest_first = {
        "06-tests/tx650", "06-weakened-mortar/tx650", "06-tests/tx200",
        "06-tests/tx50",  "06-tests/hydrocycle",      "06-tests/oedo",
        "06-tests/uc",    "06-weakened-mortar/uc",    "06-tests/ut"};
    EXPECT_EQ(started, longest_first) << r.out;
}

TEST(HomogeneousPipelines, MortarAndRockLoadTheUntaggedPackingWithOneMaterial) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto make = [&](const std::string& mk, const fs::path& out, const std::string& args) {
        return sh("PIPELINE_LOG=" + bin.log.string() + " SYNTHETIC_RESULT=" + synthetic +
                  " make --no-print-directory -f " +
                  (test::source_dir() / "pipelines" / mk).string() + " BIN=" + bin.dir.string() +
                  " OUT=" + out.string() + " SPHERES=300 CUBE_EDGE=0.012 " + args);
    };
    auto r = make("rock.mk", dir / "rock", "-j2");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "tag-phases"), 0u) << log;
    EXPECT_EQ(calls_of(log, "dem-run"), 3u) << log; // uc, hydro, tx50
    const std::string scene = test::read_file(dir / "rock" / "06-tests" / "tx50" / "scene.toml");
    const std::string rock =
        test::read_file(test::source_dir() / "pipelines" / "materials" / "rock.toml");
    EXPECT_NE(scene.find("[materials.mortar]\n" + rock), std::string::npos) << scene;
    EXPECT_EQ(scene.find("\n[materials.aggregate]\n"), std::string::npos);
    EXPECT_EQ(scene.find("\n[interface]\n"), std::string::npos);
    for (const char* f : {"uniaxial_compression.png", "hydrostatic.png", "triaxial.png"})
        EXPECT_TRUE(fs::exists(dir / "rock" / "08-figures" / f)) << f;

    r = make("mortar.mk", dir / "mortar", "-n CONFINEMENTS='50 100'");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(count(r.out, "/dem-run " + (dir / "mortar" / "06-tests").string()), 3u)
        << r.out; // uc, tx50, tx100
    EXPECT_NE(r.out.find("cat " +
                         (test::source_dir() / "pipelines" / "materials" / "mortar.toml").string()),
              std::string::npos)
        << r.out;
}

TEST(ConcretePipeline, SegmentsTheScanWhenNoLabelsAreGiven) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    auto r = sh(bin.make(out, "-j2 TESTS=uc", true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "segment-pores"), 1u) << log;
    EXPECT_EQ(calls_of(log, "segment-aggregates"), 1u) << log;
    EXPECT_NE(log.find("-l " + (out / "02-aggregates" / "phases.vdb").string()), std::string::npos)
        << log;
    EXPECT_TRUE(fs::exists(out / "02-aggregates" / "slice.png"));
    EXPECT_NE(test::read_file(out / "01-pores" / "params").find("--porosity\n0.035\n"),
              std::string::npos);

    // The porosity: both segmentations, the tags and the test; not the mesh or the packing.
    r = sh(bin.make(out, "TESTS=uc POROSITY=0.04", true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    for (const char* tool : {"segment-pores", "segment-aggregates", "tag-phases", "dem-run"})
        EXPECT_EQ(calls_of(log, tool), 1u) << tool << "\n" << log;
    EXPECT_EQ(calls_of(log, "pack-spheres"), 0u) << log;
}

TEST(ConcretePipeline, AnOwnScanIsCutBinnedAndSegmentedInItsBoxFrame) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    // An 18 mm specimen in 0.25 mm voxels; the box keeps 72 of its 80 slices, binned by 2.
    const auto scan = dir / "scan";
    ASSERT_EQ(test::run_tool("make-phantom",
                             {"--size", "72", "--slices", "80", "--voxel-size", "2.5e-4", "-o",
                              scan.string(), "-t", (dir / "truth.vdb").string(), "-q"})
                  .exit_code,
              0);
    const auto out = dir / "out";
    const std::string own =
        "SCAN=" + scan.string() + " VOXEL_SIZE=2.5e-4 ROI=:,:,4:76 " + "CUBE_EDGE=0.008 TESTS=uc";
    auto r = sh(bin.make(out, "-j2 BINNING=2 " + own, true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    std::string log = bin.take();
    EXPECT_EQ(calls_of(log, "convert-scan"), 1u) << log;
    EXPECT_NE(log.find("--roi :,:,4:76 --bin 2"), std::string::npos) << log;
    const auto prepared = (out / "00-scan" / "scan.vdb").string();
    EXPECT_NE(log.find("segment-pores " + prepared), std::string::npos) << log;
    EXPECT_NE(log.find("segment-aggregates " + prepared), std::string::npos) << log;
    EXPECT_EQ(calls_of(log, "dem-run"), 1u) << log;
    EXPECT_TRUE(fs::exists(out / "07-curves" / "uc" / "curves.csv"));
    const auto report = nlohmann::json::parse(test::read_file(out / "00-scan" / "report.json"));
    EXPECT_EQ(report.at("roi_voxels"), "0:72,0:72,4:76");
    EXPECT_EQ(report.at("dims"), (std::vector<int>{36, 36, 36}));
    EXPECT_EQ(report.at("binning"), 2);
    EXPECT_NEAR(report.at("source_origin_m").at(2).get<double>(), 1e-3, 1e-12);
    EXPECT_NEAR(report.at("voxel_size_m").at(0).get<double>(), 5e-4, 1e-12);

    ASSERT_EQ(sh(bin.make(out, "BINNING=2 " + own, true)).exit_code, 0);
    EXPECT_EQ(bin.take(), "");
    // Another box reruns the scan, the segmentation, the tags and the test; not the packing.
    r = sh(bin.make(out,
                    "BINNING=2 SCAN=" + scan.string() +
                        " VOXEL_SIZE=2.5e-4 ROI=:,:,8:72 CUBE_EDGE=0.008 TESTS=uc",
                    true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    EXPECT_NE(test::read_file(out / "00-scan" / "report.json").find("0:72,0:72,8:72"),
              std::string::npos);
    for (const char* tool :
         {"convert-scan", "segment-pores", "segment-aggregates", "tag-phases", "dem-run"})
        EXPECT_EQ(calls_of(log, tool), 1u) << tool << "\n" << log;
    EXPECT_EQ(calls_of(log, "pack-spheres"), 0u) << log;
    // Without a box the scan itself is segmented again.
    r = sh(bin.make(out, "SCAN=" + scan.string() + " CUBE_EDGE=0.008 TESTS=uc", true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    EXPECT_EQ(calls_of(log, "convert-scan"), 0u) << log;
    EXPECT_NE(log.find("segment-pores " + scan.string()), std::string::npos) << log;

    // The same box in mm: 1 to 19 mm of 0.25 mm slices are slices 4 to 75.
    r = sh(bin.make(out,
                    "BINNING=2 SCAN=" + scan.string() +
                        " VOXEL_SIZE=2.5e-4 ROI_MM=:,:,1:19 CUBE_EDGE=0.008 TESTS=uc",
                    true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(bin.take().find("--roi-mm :,:,1:19"), std::string::npos);
    EXPECT_NE(test::read_file(out / "00-scan" / "report.json").find("0:72,0:72,4:76"),
              std::string::npos);

    // Rings: the scan goes through convert-scan again, with the axis given or not.
    r = sh(bin.make(out, "REMOVE_RINGS=yes SCAN=" + scan.string() + " CUBE_EDGE=0.008 TESTS=uc",
                    true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    log = bin.take();
    EXPECT_NE(log.find("--remove-rings"), std::string::npos) << log;
    EXPECT_NE(test::read_file(out / "00-scan" / "report.json").find("\"max_offset\""),
              std::string::npos);
    r = sh(bin.make(out,
                    "REMOVE_RINGS=yes 'RING_CENTRE=36 35' SCAN=" + scan.string() +
                        " CUBE_EDGE=0.008 TESTS=uc",
                    true));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(bin.take().find("--remove-rings --ring-centre 36 35"), std::string::npos);
    r = sh(bin.make(out, "REMOVE_RINGS=maybe SCAN=" + scan.string(), true));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("REMOVE_RINGS='maybe'"), std::string::npos) << r.out;
    EXPECT_EQ(bin.take(), "");

    // Bad values: the tool's one-line error (exit 2), no scan left behind.
    for (const std::string& bad :
         std::vector<std::string>{"BINNING=0", "BINNING=7", "ROI=:,:,70:90", "ROI=5:5,:,:"}) {
        const auto refused = dir / "refused";
        r = sh(bin.make(refused, bad + " SCAN=" + scan.string() + " TESTS=uc", true));
        EXPECT_NE(r.exit_code, 0) << bad;
        EXPECT_NE(r.out.find("convert-scan: error: --"), std::string::npos) << bad << r.out;
        EXPECT_FALSE(fs::exists(refused / "00-scan" / "scan.vdb")) << bad;
        bin.take();
    }
    // Strings Make or the shell would read are refused before anything runs, from the command
    // line and from the environment.
    for (const std::string variable : {"ROI", "ROI_MM", "BINNING", "VOXEL_SIZE", "RING_CENTRE"}) {
        const std::string hostile = variable + "='1;touch " + (dir / "PWNED").string() + "'";
        for (const auto& command :
             {bin.make(dir / "hostile", hostile + " SCAN=" + scan.string(), true),
              hostile + " " + bin.make(dir / "hostile", "SCAN=" + scan.string(), true)}) {
            r = sh(command);
            EXPECT_NE(r.exit_code, 0) << command;
            EXPECT_NE(r.out.find("*** " + variable + "='"), std::string::npos) << r.out;
        }
    }
    EXPECT_FALSE(fs::exists(dir / "PWNED"));
    EXPECT_FALSE(fs::exists(dir / "hostile"));
    EXPECT_EQ(bin.take(), "");
}

TEST(ReportPipeline, ErrorsAndTheCheapestSettingsFollowAKnownModel) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "report";
    const auto r = sh("FAKE_MODEL=report PIPELINE_LOG=" + bin.log.string() +
                      " SYNTHETIC_RESULT=" + synthetic + " make --no-print-directory -f " +
                      (test::source_dir() / "pipelines" / "report.mk").string() +
                      " BIN=" + bin.dir.string() + " REPORT_OUT=" + out.string() +
                      " REPORT_TESTS=uc REPORT_SPHERES='1000 2000 4000' REPORT_RATES='1 2 4'"
                      " REPORT_SAFETY='0.2 0.4 0.8' REPORT_BASE='1000 2 0.4' -j2");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string log = bin.take();
    // 3 + 3 + 3 settings, the base shared, and two turned packings of 1000 and 2000 spheres.
    EXPECT_EQ(calls_of(log, "dem-run"), 11u) << log;
    // The model: q = 30 MPa (1 + 0.02 rate)(1 + 50/N)(1 + 0.01 s)(1 + 0.002 (turn - 1)),
    // 1000/(rate s) steps.
    const std::string errors = test::read_file(out / "errors.csv");
    const auto error_of = [&](const std::string& prefix) {
        const auto p = errors.find("\n" + prefix + ",");
        EXPECT_NE(p, std::string::npos) << prefix << "\n" << errors;
        std::vector<std::string> f;
        std::stringstream ss(errors.substr(p + 1, errors.find('\n', p + 1) - p - 1));
        for (std::string x; std::getline(ss, x, ',');)
            f.push_back(x);
        return std::stod(f.at(11)); // error_q_peak
    };
    EXPECT_NEAR(error_of("strain_rate,4,uc"), 1.08 / 1.02 - 1, 2e-4);
    // Three specimens (turns of the packing) below the reference: the RMS of their errors.
    double mean_square = 0;
    for (int turn = 1; turn <= 3; ++turn)
        mean_square += std::pow(1.05 * (1 + 0.002 * (turn - 1)) / 1.0125 - 1, 2) / 3;
    EXPECT_NEAR(error_of("spheres,1000,uc"), std::sqrt(mean_square), 2e-4);
    EXPECT_NEAR(error_of("time_step_safety,0.8,uc"), 1.008 / 1.002 - 1, 2e-4);
    EXPECT_NEAR(error_of("strain_rate,1,uc"), 0, 1e-9); // the reference
    // Errors add: (2000, 2, 0.8) gives 1.4 + 2.0 + 0.6 = 4.0 % at 2000 x 625 sphere-steps,
    // 1.25 s at 1e6 per second, the cheapest within 5 %; nothing that avoids the references
    // reaches 2 %.
    const std::string md = test::read_file(out / "report.md");
    EXPECT_NE(md.find("| 5 % | uc | 2000 | 2 | 0.8 | 1 |"), std::string::npos) << md;
    EXPECT_NE(md.find("| 2 % | uc | not reached"), std::string::npos) << md;
    EXPECT_NE(md.find("make segmentation-report"), std::string::npos);
    EXPECT_TRUE(fs::exists(out / "error-vs-time.png"));
    EXPECT_TRUE(fs::exists(out / "error-vs-time.svg"));
    // The second specimen is the packing turned so that its x axis is loaded (becomes z).
    const auto base = packing::read_packing(out / "specimens" / "n1000" / "packing.h5");
    const auto turned = packing::read_packing(out / "specimens" / "n1000" / "o2" / "packing.h5");
    ASSERT_EQ(turned.size(), base.size());
    for (std::size_t k = 0; k < base.size(); ++k) {
        EXPECT_EQ(turned.position[k][0], base.position[k][1]);
        EXPECT_EQ(turned.position[k][1], base.position[k][2]);
        EXPECT_EQ(turned.position[k][2], base.position[k][0]);
        EXPECT_EQ(turned.radius[k], base.radius[k]);
    }
    EXPECT_EQ(turned.box.max, base.box.max);
}

namespace {

/// The names a folder or parameter may be given that Make or the shell would read as syntax.
/// `PWNED` is the file each would create if it ran.
const std::vector<std::string> hostile_names = {"with space",
                                                "quote'd",
                                                "double\"quoted",
                                                "semi;>PWNED",
                                                "dollar$(shell touch PWNED)",
                                                "back`>PWNED`tick",
                                                "new\nline",
                                                "-leading-dash",
                                                "hash#mark",
                                                "colon:name",
                                                "paren(s)",
                                                "pipe|>PWNED",
                                                "glob*",
                                                "percent%",
                                                "equals=sign",
                                                "amp&>PWNED"};

/// Exactly one line of output, a make error naming `variable`.
void expect_one_refusal(const Shell& r, const std::string& variable, const std::string& name) {
    EXPECT_NE(r.exit_code, 0) << name << "\n" << r.out;
    EXPECT_EQ(count(r.out, "\n"), 1u) << name << "\n" << r.out;
    EXPECT_NE(r.out.find("*** " + variable + "='"), std::string::npos) << name << "\n" << r.out;
}

} // namespace

TEST(Pipelines, HostilePathsAndParametersAreRefusedBeforeAnythingRuns) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const std::string concrete =
        "cd " + test::shell_quote(dir.string()) + " && PIPELINE_LOG=" + bin.log.string() +
        " SYNTHETIC_RESULT=" + synthetic + " make --no-print-directory -f " +
        (test::source_dir() / "pipelines" / "concrete.mk").string() + " BIN=" + bin.dir.string() +
        " SPHERES=300 CUBE_EDGE=0.012 TESTS=uc ";
    const std::string curves = "cd " + test::shell_quote(dir.string()) +
                               " && make --no-print-directory -f " +
                               (test::source_dir() / "pipelines" / "curves.mk").string() +
                               " BIN=" + std::string(TOMODEM_BIN_DIR) + " ";
    const auto results = make_results(dir);
    for (const auto& name : hostile_names) {
        const fs::path hostile = dir / name;
        const std::string quoted =
            test::shell_quote(name == "-leading-dash" ? name : hostile.string());
        for (const char* variable : {"OUT", "SCAN", "LABELS"})
            expect_one_refusal(sh(concrete + variable + "=" + quoted), variable, name);
        expect_one_refusal(
            sh(curves + "RESULTS_DIR=" + quoted + " OUT=" + (dir / "c").string() + " curves"),
            "RESULTS_DIR", name);
        // A blank separates the words of a parameter, which reach recipes only (where : % =
        // and a leading - are plain text).
        if (name.find_first_of(" :%=") == std::string::npos && name[0] != '-')
            expect_one_refusal(sh(concrete + "OUT=" + (dir / "o").string() +
                                  " STRAIN_RATE=" + test::shell_quote(name)),
                               "STRAIN_RATE", name);
        EXPECT_FALSE(fs::exists(dir / "PWNED")) << name;
        EXPECT_FALSE(fs::exists(hostile)) << name;
    }
    EXPECT_EQ(bin.take(), ""); // no tool ran
    EXPECT_FALSE(fs::exists(dir / "o"));
    EXPECT_FALSE(fs::exists(dir / "c"));
}

TEST(CurvesPipeline, ResultFoldersMakeCannotReadAreRefusedNotRunOrDropped) {
    const auto dir = test::scratch_dir();
    const auto results = make_results(dir);
    const auto out = dir / "out";
    // A test name reaches $(shell) (the tests' order) and the rules: each of these ran a
    // command or split into names that matched no test, silently drawing fewer tests.
    for (const std::string name : {"tx1;>PWNED", "tx1`>PWNED`", "tx1$(>PWNED)", "tx1|>PWNED",
                                   "my test", "tx1 x", "txx", "tx1.2.3"}) {
        fs::create_directories(results / name);
        fs::copy_file(results / "uc" / "result.h5", results / name / "result.h5");
        const auto r = sh("cd " + test::shell_quote(dir.string()) + " && " +
                          curves_make(results, out, "curves"));
        EXPECT_NE(r.exit_code, 0) << name << "\n" << r.out;
        EXPECT_EQ(count(r.out, "\n"), 1u) << name << "\n" << r.out;
        EXPECT_NE(
            r.out.find(name.find(' ') != std::string::npos ? "has a blank" : "its name must be"),
            std::string::npos)
            << name << "\n"
            << r.out;
        EXPECT_FALSE(fs::exists(dir / "PWNED")) << name;
        EXPECT_FALSE(fs::exists(out)) << name;
        fs::remove_all(results / name);
    }
    ASSERT_EQ(sh(curves_make(results, out, "curves")).exit_code, 0); // the good ones still run
    EXPECT_TRUE(fs::exists(out / "07-curves" / "tx50" / "curves.csv"));
}

TEST(ConcretePipeline, SliceNamesMakeCannotReadAreRefused) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    for (const std::string name :
         {"slice 0001.tif", "slice;>PWNED.tif", "slice$(x).tif", "slice#1.tif", "slice:1.tif"}) {
        const auto scan = dir / "scan";
        fs::remove_all(scan);
        fs::copy(test::source_dir() / "sample_data" / "scan", scan);
        fs::copy_file(scan / "slice_0000.tif", scan / name);
        const auto r = sh("cd " + test::shell_quote(dir.string()) + " && " +
                          bin.make(dir / "out", "TESTS=uc SCAN=" + scan.string(), true));
        EXPECT_NE(r.exit_code, 0) << name << "\n" << r.out;
        EXPECT_EQ(count(r.out, "\n"), 1u) << name << "\n" << r.out;
        EXPECT_NE(r.out.find("*** the scan holds "), std::string::npos) << name << "\n" << r.out;
        EXPECT_FALSE(fs::exists(dir / "PWNED")) << name;
        EXPECT_FALSE(fs::exists(dir / "out")) << name;
    }
    EXPECT_EQ(bin.take(), "");
}

// Labels made elsewhere, as a TIFF with the aggregates' ids beside it (AGGREGATE_IDS): the
// specimen's aggregates are the ids', not the clusters of aggregate voxels. Here every aggregate
// voxel has id 1, so the specimen has one aggregate where the clusters give several.
TEST(ConcretePipeline, AggregateIdsBesideTiffLabelsNumberTheAggregates) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto labels =
        volume::read_vdb_labels(test::source_dir() / "sample_data" / "truth.vdb", "phases");
    volume::write_multipage_tiff(dir / "labels.tif", labels, "");
    volume::Volume<std::int32_t> ids(labels.dims, labels.voxel_size_m);
    for (std::size_t i = 0; i < ids.size(); ++i)
        ids.values[i] = labels.values[i] == 2;
    volume::write_multipage_tiff(dir / "ids.tif", ids, "");
    auto specimen = [&](const fs::path& out, const std::string& ids_arg) {
        const auto r =
            sh(bin.make(out, "specimen LABELS=" + (dir / "labels.tif").string() + ids_arg));
        EXPECT_EQ(r.exit_code, 0) << r.out;
        return nlohmann::json::parse(test::read_file(out / "05-specimen" / "report.json"));
    };
    const auto with_ids = specimen(dir / "with", " AGGREGATE_IDS=" + (dir / "ids.tif").string());
    EXPECT_NE(bin.take().find("--aggregate-ids " + (dir / "ids.tif").string()), std::string::npos);
    EXPECT_EQ(with_ids.at("aggregate_ids").get<int>(), 1);
    EXPECT_EQ(with_ids.at("aggregate_id_source"), (dir / "ids.tif").string());
    const auto clusters = specimen(dir / "without", "");
    EXPECT_GT(clusters.at("aggregate_ids").get<int>(), 1);
    EXPECT_EQ(clusters.at("aggregate_id_source"), "connected components");
}

// Every figure says under its title where its micro-parameters come from, and a caption given
// by hand reaches gnuplot and the tools as text, whatever quotes or substitutions it holds.
TEST(ConcretePipeline, EveryFigureSaysWhereItsParametersComeFrom) {
    const auto dir = test::scratch_dir();
    const ConcreteBin bin(dir);
    const auto out = dir / "out";
    auto r = sh(bin.make(out, "-j2 TESTS='uc tx50'"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (const char* f :
         {"triaxial.svg", "uniaxial_compression.svg", "limit-states.svg", "stress-paths.svg"})
        EXPECT_NE(test::read_file(out / "08-figures" / f).find("illustrative micro-parameters"),
                  std::string::npos)
            << f;
    const std::string caption = "calibrated by hand, run 3: see notes";
    r = sh(bin.make(out, "-j2 TESTS='uc tx50' FIGURE_CAPTION=" + test::shell_quote(caption)));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (const char* f : {"triaxial.svg", "limit-states.svg", "stress-paths.svg"})
        EXPECT_NE(test::read_file(out / "08-figures" / f).find(caption), std::string::npos) << f;
    // One with quotes or substitutions is refused before anything runs.
    r = sh("cd " + test::shell_quote(dir.string()) + " && " +
           bin.make(out, "TESTS='uc tx50' FIGURE_CAPTION=" +
                             test::shell_quote("by `touch PWNED1` $(touch PWNED2) 'a'")));
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("FIGURE_CAPTION="), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "PWNED1"));
    EXPECT_FALSE(fs::exists(dir / "PWNED2"));
}

TEST(ConcretePipeline, FolderNamesInAnyScriptWork) {
    const auto dir = test::scratch_dir() / "béton-Бетон-混凝土";
    fs::create_directories(dir);
    const ConcreteBin bin(dir);
    const auto labels = dir / "étiquettes.vdb";
    fs::copy_file(test::source_dir() / "sample_data" / "truth.vdb", labels);
    const auto out = dir / "résultats";
    const auto r = sh(bin.make(out, "-j2 TESTS='uc tx50' LABELS=" + labels.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (const char* f :
         {"05-specimen/specimen.h5", "06-tests/tx50/result.h5", "07-curves/uc/curves.csv",
          "08-figures/triaxial.png", "08-figures/limit-states.png"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_EQ(calls_of(bin.take(), "dem-run"), 2u);
}

TEST(SegmentationReportPipeline, ScoresEveryRunAndDrawsItsFigureAsPngAndSvg) {
    const auto dir = test::scratch_dir();
    const auto out = dir / "report";
    const auto r = sh("make --no-print-directory -f " +
                      (test::source_dir() / "pipelines" / "segmentation-report.mk").string() +
                      " BIN=" + TOMODEM_BIN_DIR + " OUT=" + out.string() +
                      " SIZE=48 CASES='n600-s6101 n600-s6104-r2500' WINDOWS='3 5'");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    // Per case two windows with either boundary rule and the default window in volume mode, and
    // for the case with rings the default window on the scan with its rings removed; every line
    // a comment, the header or a row of as many fields.
    const std::string csv = test::read_file(out / "runs.csv");
    std::istringstream runs(csv);
    std::size_t rows = 0, fields = 0;
    for (std::string line; std::getline(runs, line);) {
        if (line.empty() || line[0] == '#')
            continue;
        if (line.rfind("case,", 0) == 0)
            fields = count(line, ",");
        else
            ++rows;
        EXPECT_EQ(count(line, ","), fields) << line;
    }
    EXPECT_GT(fields, 10u) << csv;
    EXPECT_EQ(rows, 11u) << csv;
    const std::string summary = test::read_file(out / "summary.txt");
    EXPECT_NE(summary.find("n600-s6101 "), std::string::npos) << summary;
    // Measured: aggregate Dice 0.63 with the rings, 0.89 with them removed.
    auto dice = [&](const std::string& mode) {
        std::istringstream in(csv);
        for (std::string line; std::getline(in, line);)
            if (line.rfind("n600-s6104-r2500,", 0) == 0 &&
                line.find("," + mode + ",5,restore,") != std::string::npos) {
                std::vector<std::string> f;
                std::istringstream cells(line);
                for (std::string c; std::getline(cells, c, ',');)
                    f.push_back(c);
                return std::stod(f.at(7));
            }
        ADD_FAILURE() << "no " << mode << " row\n" << csv;
        return 0.0;
    };
    EXPECT_GT(dice("rings"), dice("slice") + 0.1);
    EXPECT_NE(summary.find("n600-s6104-r2500 rings out"), std::string::npos) << summary;
    const std::string png = test::read_file(out / "accuracy-vs-time.png");
    EXPECT_EQ(png.substr(1, 3), "PNG");
    const std::string svg = test::read_file(out / "accuracy-vs-time.svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << "a whole SVG";
    EXPECT_NE(svg.find("target 0.90"), std::string::npos) << "the figure's own key";
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

// bench/campaign/compare_campaigns on two hand-made campaign outputs.
namespace {

const std::string compare_campaigns = std::string(TOMODEM_BENCH_DIR) + "/compare_campaigns";

void write_campaign(const fs::path& out, const std::string& limit_rows, double wall_s) {
    fs::create_directories(out / "08-figures");
    fs::create_directories(out / "06-tests" / "tx100");
    std::ofstream(out / "08-figures" / "limit-states.csv")
        << "# provenance: made by the test\n"
        << "test,limit_kind,poisson_ratio,q_limit_MPa,eps_a_limit,eps_v_limit\n"
        << limit_rows;
    std::ofstream(out / "06-tests" / "tx100" / "report.json")
        << nlohmann::json{{"wall_time_s", wall_s}, {"steps", 1000}}.dump();
}

} // namespace

TEST(CompareCampaigns, ErrorsAreRelativeExceptPoissonsRatioAndTheVolumetricStrain) {
    const auto dir = test::scratch_dir();
    // q +2 % of 300; ε_v by 0.0005 against the reference's ε_a of 0.05: +1 %; ν by 0.01.
    write_campaign(dir / "run", "tx100,peak,0.21,306,0.051,0.0015\n", 10);
    write_campaign(dir / "reference", "tx100,plateau,0.20,300,0.050,0.0010\n", 80);
    const auto r =
        sh(compare_campaigns + " " + (dir / "run").string() + " " + (dir / "reference").string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("q_limit_MPa +2.00%"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("eps_a_limit +2.00%"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("eps_v_limit +1.00%"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("poisson_ratio +1.00%"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(limit peak, reference plateau)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("largest error: 2.00 %"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("tx100            10.0      80.0"), std::string::npos) << r.out;
}

TEST(CompareCampaigns, ALimitStrainIsPlacedInOrOutsideTheReferencesTop) {
    const auto dir = test::scratch_dir();
    for (const char* run : {"run", "reference"}) {
        fs::create_directories(dir / run / "08-figures");
        std::ofstream(dir / run / "08-figures" / "limit-states.csv")
            << "test,limit_kind,q_limit_MPa,eps_a_limit,eps_a_limit_from,eps_a_limit_to\n"
            << (std::string(run) == "run" ? "tx50,peak,171,0.0402,0.035,0.0445\n"
                                            "tx100,peak,280,0.060,0.050,0.061\n"
                                          : "tx50,peak,170,0.0381,0.035,0.0444\n"
                                            "tx100,peak,280,0.050,0.045,0.055\n");
    }
    const auto r =
        sh(compare_campaigns + " " + (dir / "run").string() + " " + (dir / "reference").string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("eps_a_limit +5.51% [inside the reference band 3.50-4.44 %]"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("eps_a_limit +20.00% [outside the reference band 4.50-5.50 %]"),
              std::string::npos)
        << r.out;
}

TEST(CompareCampaigns, RefusesAnUnfinishedCampaign) {
    const auto dir = test::scratch_dir();
    write_campaign(dir / "run", "tx100,peak,0.21,306,0.051,0.0015\n", 10);
    fs::create_directories(dir / "reference" / "06-tests");
    const auto r =
        sh(compare_campaigns + " " + (dir / "run").string() + " " + (dir / "reference").string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("not a finished campaign"), std::string::npos) << r.out;
    EXPECT_EQ(count(r.out, "\n"), 1u) << r.out;
}

// bench_campaign goes on with the run a --work holds only if it can still time it.
TEST(BenchCampaign, AWorkDirectoryWithAnUnfinishedFastRunOrOtherSettingsIsRefused) {
    const auto work = test::scratch_dir() / "work";
    fs::create_directories(work / "fast");
    const std::string bench = std::string(TOMODEM_BENCH_DIR) + "/bench_campaign --work " +
                              test::shell_quote(work.string()) + " TESTS=uc";
    auto r = sh(bench);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("holds a fast run that did not finish"), std::string::npos) << r.out;
    EXPECT_EQ(count(r.out, "\n"), 1u) << r.out;
    std::ofstream(work / "fast.timed") << "0123 12.5\n";
    r = sh(bench);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("holds a run with other settings"), std::string::npos) << r.out;
    EXPECT_EQ(count(r.out, "\n"), 1u) << r.out;
    EXPECT_FALSE(fs::exists(work / "fast.log")) << "nothing ran";
}

// pipelines/checkpoint-launch, around a stand-in for dem-run that logs its arguments, writes the
// checkpoint it is given and, with KILL set, fails as a killed job does.
TEST(CheckpointLaunch, AKilledRunResumesFromItsCheckpointWhichGoesOnceTheRunHasFinished) {
    const auto dir = test::scratch_dir() / "a dir";
    fs::create_directories(dir);
    const auto fake = dir / "dem-run";
    std::ofstream(fake) << "#!/usr/bin/env bash\n"
                           "echo \"$*\" >> \"$LOG\"\n"
                           "while [ $# -gt 0 ]; do\n"
                           "  [ \"$1\" = --checkpoint ] && echo state > \"$2\"; shift\n"
                           "done\n"
                           "[ -z \"${KILL:-}\" ]\n";
    fs::permissions(fake, fs::perms::owner_all, fs::perm_options::add);
    const auto log = dir / "calls.log";
    const auto result = dir / "result.h5", checkpoint = dir / "result.ckpt.h5";
    const std::string launch =
        "LOG=" + test::shell_quote(log.string()) + " " +
        test::shell_quote((test::source_dir() / "pipelines" / "checkpoint-launch").string());
    const std::string run = test::shell_quote(fake.string()) + " scene.toml -o " +
                            test::shell_quote(result.string()) + " --threads 1";
    const auto take = [&] {
        const std::string calls = test::read_file(log);
        fs::remove(log);
        return calls;
    };

    ASSERT_EQ(sh(launch + " " + run).exit_code, 0);
    EXPECT_EQ(take(), "scene.toml -o " + result.string() + " --threads 1 --checkpoint " +
                          checkpoint.string() + " --checkpoint-minutes 10\n");
    EXPECT_FALSE(fs::exists(checkpoint));

    EXPECT_NE(sh("KILL=1 " + launch + " --minutes 0.5 " + run).exit_code, 0);
    EXPECT_TRUE(fs::exists(checkpoint));
    take();
    ASSERT_EQ(sh(launch + " --minutes 0.5 " + run).exit_code, 0);
    EXPECT_NE(take().find(" --checkpoint-minutes 0.5 --resume " + checkpoint.string() + "\n"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(checkpoint));

    for (const std::string& bad : std::vector<std::string>{
             test::shell_quote(fake.string()) + " scene.toml", run + " --resume x.h5",
             "--minutes -1 " + run, "--minutes x " + run}) {
        const auto r = sh(launch + " " + bad);
        EXPECT_EQ(r.exit_code, 2) << bad;
        EXPECT_EQ(r.out.rfind("checkpoint-launch: ", 0), 0u) << r.out;
        EXPECT_EQ(count(r.out, "\n"), 1u) << r.out;
    }
    EXPECT_FALSE(fs::exists(log)) << "a refused command line is not run";
}
