// The Make pipelines as a user runs them: what each target builds, what a change rebuilds, and
// that a failure leaves no half-made output. The stages upstream of dem-run are stood in for
// by synthetic-result, so these run in seconds.
#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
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

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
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
    for (const char* f : {"uniaxial_compression.png", "hydrostatic.svg", "triaxial.gnu",
                          "limit-states.csv", "limit-states.json", "limit-states.png"})
        EXPECT_TRUE(fs::exists(out / "08-figures" / f)) << f;
    EXPECT_FALSE(fs::exists(out / "08-figures" / "uniaxial_tension.png")); // no such test
    // Triaxial curves in order of confinement, whatever the folder order.
    const std::string gnu = slurp(out / "08-figures" / "triaxial.gnu");
    EXPECT_LT(gnu.find("σc = 50 MPa"), gnu.find("σc = 200 MPa"));
    const std::string summary = slurp(out / "08-figures" / "limit-states.csv");
    EXPECT_LT(summary.find("\nuc,"), summary.find("\nhydro,"));
    EXPECT_LT(summary.find("\ntx50,"), summary.find("\ntx200,"));

    const auto again = sh(curves_make(results, out, "curves figures"));
    ASSERT_EQ(again.exit_code, 0) << again.out;
    EXPECT_EQ(count(again.out, "extract-curves"), 0u) << again.out;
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

TEST(Pipelines, HelpListsTargetsAndParameters) {
    for (const char* mk : {"curves.mk", "concrete.mk", "demo.mk"}) {
        const auto r = sh("make --no-print-directory -f " +
                          (test::source_dir() / "pipelines" / mk).string() + " help");
        ASSERT_EQ(r.exit_code, 0) << mk << ": " << r.out;
        for (const char* s : {"CURVES_FIT_RANGE", "EXPERIMENTAL_<type>", "figures", "BIN=", "help"})
            EXPECT_NE(r.out.find(s), std::string::npos) << mk << ": " << s;
        if (std::string(mk) != "curves.mk") {
            for (const char* s : {"CONFINEMENTS", "SCAN=", "status"})
                EXPECT_NE(r.out.find(s), std::string::npos) << mk << ": " << s;
        }
    }
}
