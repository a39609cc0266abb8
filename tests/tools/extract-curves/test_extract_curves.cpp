// SPDX-License-Identifier: GPL-3.0-or-later
// extract-curves as a user runs it: outputs, warnings and errors on synthetic dem-run results.
#include "synthetic_result.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace tomodem;
using tomodem::curves::Loading;
using tomodem::test::CurveShape;
using tomodem::test::SyntheticTest;

namespace fs = std::filesystem;

namespace {

nlohmann::json json_of(const fs::path& p) {
    return nlohmann::json::parse(test::read_file(p));
}

fs::path result(const fs::path& dir, const std::string& name, const SyntheticTest& spec) {
    const auto path = dir / name;
    test::write_synthetic_result(path, spec);
    return path;
}

SyntheticTest uniaxial() {
    SyntheticTest s = test::uniaxial_compression();
    s.loading_samples = 400;
    return s;
}

SyntheticTest triaxial(double sc_mpa, double peak_mpa, CurveShape shape = CurveShape::peak) {
    SyntheticTest s;
    s.confining_pressure_pa = sc_mpa * 1e6;
    s.peak_q_pa = peak_mpa * 1e6;
    s.shape = shape;
    s.loading_samples = 400;
    return s;
}

std::size_t lines_with(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        n += line.find(what) != std::string::npos;
    return n;
}

/// The rows of the gnuplot datablock $name in a script, '#' lines and comments skipped.
std::vector<std::vector<double>> datablock(const std::string& gnu, const std::string& name) {
    std::vector<std::vector<double>> rows;
    const auto start = gnu.find("\n$" + name + " << EOD\n");
    if (start == std::string::npos)
        return rows;
    std::istringstream in(gnu.substr(start + name.size() + 10));
    std::string line;
    while (std::getline(in, line) && line != "EOD") {
        line = line.substr(0, line.find('#'));
        std::istringstream fields(line);
        std::vector<double> row;
        for (double v = 0; fields >> v;)
            row.push_back(v);
        if (!row.empty())
            rows.push_back(row);
    }
    return rows;
}

} // namespace

TEST(ExtractCurves, HelpAndVersion) {
    const auto h = test::run_tool("extract-curves", {"--help"});
    EXPECT_EQ(h.exit_code, 0);
    for (const char* opt : {"--output", "--limits", "--plot", "--stress-paths", "--summary",
                            "--experimental", "--fit-range", "--stress", "--smoothing"})
        EXPECT_NE(h.out.find(opt), std::string::npos) << opt;
    const auto v = test::run_tool("extract-curves", {"--version"});
    EXPECT_EQ(v.exit_code, 0);
    EXPECT_NE(v.out.find("extract-curves (tomodem)"), std::string::npos);
}

TEST(ExtractCurves, OneTestGivesCsvLimitsSummaryAndFigure) {
    const auto dir = test::scratch_dir();
    const auto in = result(dir, "uc.h5", uniaxial());
    const auto r = test::run_tool("extract-curves",
                                  {in.string(), "-o", (dir / "curves.csv").string(), "--limits",
                                   (dir / "limits.json").string(), "--summary",
                                   (dir / "summary.csv").string(), "--plot", (dir / "fig").string(),
                                   "--report", (dir / "report.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(lines_with(r.err, "warning"), 0u) << r.err;
    const std::string csv = test::read_file(dir / "curves.csv");
    EXPECT_NE(
        csv.find("\nstep,time_s,stage,eps_a,eps_t,eps_v,sigma_a_MPa,sigma_l_MPa,p_MPa,q_MPa\n"),
        std::string::npos);
    EXPECT_EQ(lines_with(csv, ",1,"), 401u); // every row is axial loading
    const auto limits = json_of(dir / "limits.json");
    ASSERT_EQ(limits["tests"].size(), 1u);
    const auto& t = limits["tests"][0];
    EXPECT_EQ(t["limit"]["kind"], "peak");
    EXPECT_NEAR(t["limit"]["q_MPa"].get<double>(), 30, 0.01);
    EXPECT_NEAR(t["elastic"]["young_modulus_GPa"].get<double>(), 30, 0.01);
    EXPECT_NEAR(t["elastic"]["poisson_ratio"].get<double>(), 0.2, 1e-4);
    EXPECT_TRUE(limits["provenance"].contains("inputs"));
    EXPECT_EQ(json_of(dir / "report.json")["tests"].size(), 1u);
    EXPECT_NE(test::read_file(dir / "summary.csv").find("\nuc,uniaxial_compression,0,completed,30"),
              std::string::npos);
    EXPECT_EQ(test::read_file(dir / "fig.png").substr(1, 3), "PNG");
    EXPECT_NE(test::read_file(dir / "fig.svg").find("<svg"), std::string::npos);
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());

    // The script beside the figure redraws it on its own.
    fs::remove(dir / "fig.png");
    const std::string redraw = "cd '" + dir.string() + "' && gnuplot fig.gnu 2>/dev/null";
    ASSERT_EQ(std::system(redraw.c_str()), 0);
    EXPECT_TRUE(fs::exists(dir / "fig.png"));
}

TEST(ExtractCurves, SeveralConfinementsShareOneFigureWithAMeasuredCurve) {
    const auto dir = test::scratch_dir();
    std::vector<std::string> args;
    for (const auto& [sc, peak] : {std::pair{50.0, 150.0}, {100.0, 280.0}, {200.0, 450.0}})
        args.push_back(
            result(dir, "tx" + std::to_string(static_cast<int>(sc)) + ".h5", triaxial(sc, peak))
                .string());
    std::ofstream(dir / "exp100.csv")
        << "# label: measured, 100 MPa\n# confining_pressure_MPa: 100\n"
           "eps_a,eps_t,eps_v,q_MPa\n0,0,0,0\n0.005,-0.001,0.003,200\n"
           "0.01,-0.004,0.002,270\n";
    args.insert(args.end(),
                {"--plot", (dir / "triaxial").string(), "--summary", (dir / "summary.csv").string(),
                 "--experimental", (dir / "exp100.csv").string()});
    const auto r = test::run_tool("extract-curves", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string gnu = test::read_file(dir / "triaxial.gnu");
    EXPECT_NE(gnu.find("σc = 50 MPa"), std::string::npos);
    EXPECT_NE(gnu.find("σc = 200 MPa"), std::string::npos);
    EXPECT_NE(gnu.find("measured, 100 MPa"), std::string::npos);
    EXPECT_EQ(test::read_file(dir / "triaxial.png").substr(1, 3), "PNG");
    const std::string summary = test::read_file(dir / "summary.csv");
    EXPECT_EQ(lines_with(summary, ",triaxial,"), 3u);
    EXPECT_NE(summary.find("tx100,triaxial,100,completed,30"), std::string::npos) << summary;
    // The paper's findings on them, with their numbers, in the table and on the terminal.
    EXPECT_NE(summary.find("# finding: the strength rises with the confinement (q at the limit "
                           "state 150 MPa at 50 MPa, 280 MPa at 100 MPa, 450 MPa at 200 MPa): "),
              std::string::npos)
        << summary;
    EXPECT_EQ(lines_with(summary, "# finding: "), 4u) << summary;
    EXPECT_EQ(lines_with(r.err, "extract-curves: finding: "), 4u) << r.err;
}

TEST(ExtractCurves, AnInterruptedRunGivesCurvesAndAWarning) {
    const auto dir = test::scratch_dir();
    auto spec = uniaxial();
    spec.status = "interrupted";
    spec.stop_reason = "wall-clock limit";
    spec.keep_fraction = 0.6; // past the peak
    const auto in = result(dir, "uc.h5", spec);
    const auto r =
        test::run_tool("extract-curves", {in.string(), "--limits", (dir / "limits.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(lines_with(r.err, "extract-curves: warning: "), lines_with(r.err, "warning"));
    EXPECT_EQ(lines_with(r.err, "interrupted (wall-clock limit)"), 1u) << r.err;
    const auto t = json_of(dir / "limits.json")["tests"][0];
    EXPECT_EQ(t["status"], "interrupted");
    EXPECT_EQ(t["limit"]["kind"], "peak");
    EXPECT_FALSE(t["warnings"].empty());
}

TEST(ExtractCurves, ARunInterruptedBeforeTheDeviatoricStageIsAnError) {
    const auto dir = test::scratch_dir();
    auto spec = triaxial(200, 450);
    spec.status = "interrupted";
    spec.keep_fraction = 0.03;
    const auto in = result(dir, "tx.h5", spec);
    const auto r = test::run_tool("extract-curves", {in.string(), "-o", (dir / "c.csv").string(),
                                                     "--plot", (dir / "fig").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lines_with(r.err, "extract-curves: error: "), 1u) << r.err;
    EXPECT_NE(r.err.find("confining pressure 200 MPa is never reached"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "c.csv"));
    EXPECT_FALSE(fs::exists(dir / "fig.png"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(ExtractCurves, AHistoryWithoutAPeakWarnsAndReportsTheLastPoint) {
    const auto dir = test::scratch_dir();
    const auto in = result(dir, "tx.h5", triaxial(650, 900, CurveShape::hardening));
    const auto r =
        test::run_tool("extract-curves", {in.string(), "--limits", (dir / "limits.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("warning: "), std::string::npos);
    EXPECT_NE(r.err.find("no peak or plateau"), std::string::npos) << r.err;
    EXPECT_EQ(json_of(dir / "limits.json")["tests"][0]["limit"]["kind"], "end_of_history");
}

TEST(ExtractCurves, TheStressPathFigureMarksATestEndedBeforeItsPeakAsALowerBound) {
    const auto dir = test::scratch_dir();
    auto early = triaxial(100, 280);
    early.status = "interrupted";
    early.keep_fraction = 0.3; // on the rising branch, before the peak
    const std::vector<std::string> inputs = {result(dir, "tx50.h5", triaxial(50, 150)).string(),
                                             result(dir, "tx100.h5", early).string()};
    auto args = inputs;
    args.insert(args.end(), {"--stress-paths", (dir / "paths").string(), "--limits",
                             (dir / "l.json").string(), "-q"});
    const auto r = test::run_tool("extract-curves", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto tests = json_of(dir / "l.json")["tests"];
    ASSERT_EQ(tests[0]["limit"]["kind"], "peak");
    ASSERT_EQ(tests[1]["limit"]["kind"], "end_of_history");
    const std::string gnu = test::read_file(dir / "paths.gnu");
    const auto point_of = [](const nlohmann::json& t) {
        return std::vector<double>{t["limit"]["p_MPa"].get<double>(),
                                   t["limit"]["q_MPa"].get<double>()};
    };
    const auto near = [](const std::vector<double>& a, const std::vector<double>& b) {
        return a.size() == 2 && b.size() == 2 && std::abs(a[0] - b[0]) < 1e-5 * std::abs(b[0]) &&
               std::abs(a[1] - b[1]) < 1e-5 * std::abs(b[1]);
    };
    const auto limits = datablock(gnu, "limits"), lower = datablock(gnu, "lower_bounds");
    ASSERT_EQ(limits.size(), 1u) << gnu;
    ASSERT_EQ(lower.size(), 1u) << gnu;
    EXPECT_TRUE(near(limits[0], point_of(tests[0])));
    EXPECT_TRUE(near(lower[0], point_of(tests[1])));
    // Each path is the whole history: from the unloaded specimen up the hydrostatic ramp
    // (q = 0 up to sigma_c) to the last sample, the lower bound for the interrupted test.
    for (const char* block : {"s0", "s1"}) {
        const auto path = datablock(gnu, block);
        ASSERT_GT(path.size(), 10u) << block;
        EXPECT_NEAR(path.front()[0], 0, 1e-9) << block;
        EXPECT_NEAR(path.front()[1], 0, 1e-9) << block;
    }
    EXPECT_TRUE(near(datablock(gnu, "s1").back(), point_of(tests[1])));
    EXPECT_EQ(test::read_file(dir / "paths.png").substr(1, 3), "PNG");
    EXPECT_EQ(test::xml_error(dir / "paths.svg"), "");
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(ExtractCurves, EachLoadingIsDrawnOnItsOwnAxes) {
    const auto dir = test::scratch_dir();
    auto tension = uniaxial();
    tension.loading = Loading::uniaxial_tension;
    tension.peak_q_pa = 3e6;
    auto hydrostatic = uniaxial();
    hydrostatic.loading = Loading::hydrostatic;
    const std::vector<std::pair<std::string, SyntheticTest>> cases = {
        {"ut", tension}, {"hydro", hydrostatic}, {"uc", uniaxial()}};
    for (const auto& [name, spec] : cases) {
        const auto r =
            test::run_tool("extract-curves", {result(dir, name + ".h5", spec).string(), "--plot",
                                              (dir / name).string(), "--limits",
                                              (dir / (name + ".json")).string(), "-q"});
        ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
        EXPECT_EQ(test::xml_error(dir / (name + ".svg")), "") << name;
    }
    const std::string ut = test::read_file(dir / "ut.gnu"),
                      hydro = test::read_file(dir / "hydro.gnu"),
                      uc = test::read_file(dir / "uc.gnu");
    EXPECT_NE(ut.find("axial stress σ_a, tension positive"), std::string::npos);
    EXPECT_NE(ut.find("axial strain ε_a, tension positive"), std::string::npos);
    EXPECT_NE(hydro.find("set ylabel \"mean stress p"), std::string::npos);
    EXPECT_NE(hydro.find("set xlabel \"volumetric strain"), std::string::npos);
    for (const auto* g : {&ut, &hydro})
        EXPECT_EQ(g->find("ε_t (left)"), std::string::npos);
    EXPECT_NE(uc.find("ε_t (left)   ε_a (right)"), std::string::npos);
    EXPECT_NE(uc.find("deviatoric stress q"), std::string::npos);
    // The tension figure's largest stress is the tensile strength, positive.
    double top = 0;
    for (const auto& row : datablock(ut, "s0"))
        top = std::max(top, row.at(3));
    EXPECT_NEAR(top, -json_of(dir / "ut.json")["tests"][0]["limit"]["q_MPa"].get<double>(), 0.01);
    EXPECT_NEAR(top, 3, 0.01);
}

TEST(ExtractCurves, MixedUnitsAreConvertedWithAWarning) {
    const auto dir = test::scratch_dir();
    auto spec = uniaxial();
    spec.stress_unit = "MPa"; // stress_internal stays in Pa
    const auto in = result(dir, "uc.h5", spec);
    const auto r =
        test::run_tool("extract-curves", {in.string(), "--limits", (dir / "limits.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("/history/stress_walls is in MPa, not Pa; converted"), std::string::npos)
        << r.err;
    const auto t = json_of(dir / "limits.json")["tests"][0];
    EXPECT_NEAR(t["elastic"]["young_modulus_GPa"].get<double>(), 30, 0.01);
    EXPECT_NEAR(t["limit"]["q_MPa"].get<double>(), 30, 0.01);
}

TEST(ExtractCurves, AnExperimentalCsvWithWrongColumnsIsRefusedBeforeAnythingIsWritten) {
    const auto dir = test::scratch_dir();
    const auto in = result(dir, "uc.h5", uniaxial());
    std::ofstream(dir / "exp.csv") << "strain,stress_MPa\n0,0\n0.001,20\n";
    const auto r = test::run_tool("extract-curves", {in.string(), "-o", (dir / "c.csv").string(),
                                                     "--plot", (dir / "fig").string(),
                                                     "--experimental", (dir / "exp.csv").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("columns [strain, stress_MPa] give no curve"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "c.csv"));
    EXPECT_FALSE(fs::exists(dir / "fig.svg"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(ExtractCurves, UsageErrorsExitWithTwo) {
    const auto dir = test::scratch_dir();
    const auto uc = result(dir, "uc.h5", uniaxial());
    auto hydro_spec = uniaxial();
    hydro_spec.loading = Loading::hydrostatic;
    const auto hydro = result(dir, "hydro.h5", hydro_spec);
    const auto tx = result(dir, "tx.h5", triaxial(50, 150));
    std::ofstream(dir / "exp.csv") << "eps_a,q_MPa\n0,0\n0.001,20\n";
    const std::string out = (dir / "x").string();
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{uc.string()}, "nothing to write"},
        {{uc.string(), tx.string(), "-o", out + ".csv"}, "-o writes the curves of one result"},
        {{hydro.string(), tx.string(), "--plot", out}, "cannot share a figure"},
        {{uc.string(), "--limits", out + ".json", "--experimental", (dir / "exp.csv").string()},
         "give --plot too"},
        {{uc.string(), "--limits", out + ".json", "--fit-range", "0.4:0.1"}, "fit range"},
        {{uc.string(), "--limits", out + ".json", "--smoothing", "4"}, "must be odd"},
        {{uc.string(), "--limits", out + ".json", "--stress", "membrane"}, "--stress"},
        {{uc.string(), "--limits", out + ".json", "--label", "a", "--label", "b"}, "--label"},
        {{(dir / "missing.h5").string(), "--limits", out + ".json"}, "missing.h5"},
        {{(dir / "exp.csv").string(), "--limits", out + ".json"}, "no '# loading: ...' line"},
        {{(dir / "exp.csv").string(), "--limits", out + ".json", "--input-format", "result"},
         "not an HDF5 file"},
        {{uc.string(), "--limits", (dir / "no" / "such" / "dir.json").string()}, "dir.json"},
        {{uc.string(), tx.string(), "--limits", out + ".json", "--weakened-mortar", uc.string()},
         "--weakened-mortar needs a uniaxial compression and a triaxial test"},
    };
    for (const auto& [args, message] : cases) {
        const auto r = test::run_tool("extract-curves", args);
        EXPECT_EQ(r.exit_code, 2) << args.front() << " ... " << message;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_EQ(lines_with(r.err, "error"), 1u) << r.err;
    }
    EXPECT_FALSE(fs::exists(out + ".json"));
}

TEST(ExtractCurves, AWeakenedMortarCampaignAddsTheMortarStrengthFinding) {
    const auto dir = test::scratch_dir();
    auto weak_uc = uniaxial();
    weak_uc.peak_q_pa = 15e6;
    const std::vector<std::string> args = {result(dir, "uc.h5", uniaxial()).string(),
                                           result(dir, "tx.h5", triaxial(50, 150)).string(),
                                           "--summary",
                                           (dir / "summary.csv").string(),
                                           "--weakened-mortar",
                                           result(dir, "uc-weak.h5", weak_uc).string(),
                                           result(dir, "tx-weak.h5", triaxial(50, 147)).string()};
    const auto r = test::run_tool("extract-curves", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto summary = test::read_file(dir / "summary.csv");
    EXPECT_NE(summary.find("# finding: at high confinement the limit state depends little on the "
                           "mortar's strength"),
              std::string::npos)
        << summary;
    EXPECT_NE(summary.find("-50.0 %"), std::string::npos) << summary;
    EXPECT_NE(summary.find("): holds"), std::string::npos) << summary;
}

TEST(ExtractCurves, HydrostaticFiguresShowTheMeanStress) {
    const auto dir = test::scratch_dir();
    auto spec = uniaxial();
    spec.loading = Loading::hydrostatic;
    const auto in = result(dir, "hydro.h5", spec);
    // The bulk modulus comes from its own range (default 5 to 40 MPa, below pore collapse);
    // --fit-range, for the deviatoric tests, does not touch it.
    const auto r = test::run_tool("extract-curves",
                                  {in.string(), "--plot", (dir / "h").string(), "--fit-range",
                                   "0.2:0.3", "--limits", (dir / "l.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(test::read_file(dir / "h.gnu").find("mean stress p"), std::string::npos);
    const auto t = json_of(dir / "l.json")["tests"][0];
    EXPECT_NEAR(t["elastic"]["bulk_modulus_GPa"].get<double>(), 15, 0.02);
    EXPECT_EQ(t["elastic"]["fit_range"]["from_MPa"], 5);
    EXPECT_EQ(t["elastic"]["fit_range"]["to_MPa"], 40);
    const auto wide =
        test::run_tool("extract-curves", {in.string(), "--hydrostatic-fit-range", "0.1:0.4",
                                          "--limits", (dir / "w.json").string()});
    ASSERT_EQ(wide.exit_code, 0) << wide.err;
    // 40 to 160 MPa spans the collapse: a much softer secant.
    EXPECT_LT(json_of(dir / "w.json")["tests"][0]["elastic"]["bulk_modulus_GPa"].get<double>(), 8);
}

namespace {

/// The "Curves" section of docs/formats.md.
std::string curves_section() {
    const std::string doc = test::read_file(test::source_dir() / "docs" / "formats.md");
    const auto start = doc.find("## Curves");
    const auto end = doc.find("\n## ", start + 1);
    return doc.substr(start, end - start);
}

/// Backticked names at the start of table rows (`| `name` |`) or in a paragraph starting with
/// `lead`.
std::vector<std::string> documented(const std::string& section, const std::string& lead) {
    std::vector<std::string> names;
    if (lead.empty()) {
        std::istringstream in(section);
        std::string line;
        while (std::getline(in, line))
            if (line.rfind("| `", 0) == 0)
                names.push_back(line.substr(3, line.find('`', 3) - 3));
        return names;
    }
    const auto start = section.find(lead);
    const std::string para = section.substr(start, section.find("\n\n", start) - start);
    for (auto p = para.find('`'); p != std::string::npos; p = para.find('`', p + 1)) {
        const auto q = para.find('`', p + 1);
        names.push_back(para.substr(p + 1, q - p - 1));
        p = q;
    }
    return names;
}

} // namespace

TEST(ExtractCurves, FormatsDocNamesEveryColumnAndKeyItWrites) {
    const auto dir = test::scratch_dir();
    const auto in = result(dir, "tx.h5", triaxial(50, 150));
    const auto r = test::run_tool("extract-curves", {in.string(), "-o", (dir / "c.csv").string(),
                                                     "--limits", (dir / "l.json").string(),
                                                     "--summary", (dir / "s.csv").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string section = curves_section();
    const auto header_of = [&](const fs::path& p) {
        std::istringstream csv(test::read_file(p));
        std::string line;
        while (std::getline(csv, line) && line.rfind("#", 0) == 0) {
        }
        return line;
    };
    const auto table = documented(section.substr(section.find("| name | unit |")), "");
    std::string table_columns;
    for (std::size_t i = 0; i < table.size() && table[i] != "source"; ++i)
        table_columns += (table_columns.empty() ? "" : ",") + table[i];
    EXPECT_EQ(table_columns, header_of(dir / "c.csv"));
    // Every metadata key of the curve CSV is documented.
    for (const auto& key : {"source", "provenance", "loading", "confining_pressure_MPa", "status",
                            "stress", "sign_convention", "units", "stage"})
        EXPECT_NE(test::read_file(dir / "c.csv").find("# " + std::string(key) + ": "),
                  std::string::npos)
            << key;
    std::string summary_columns;
    for (const auto& name : documented(section, "**Summary**"))
        if (name != "--summary FILE" && name != "nan")
            summary_columns += (summary_columns.empty() ? "" : ",") + name;
    EXPECT_EQ(summary_columns, header_of(dir / "s.csv"));
    const auto t = json_of(dir / "l.json")["tests"][0];
    for (const char* key :
         {"source", "test", "status", "stop_reason", "stress", "samples", "loading",
          "confining_pressure_MPa", "loading_start_row", "elastic", "limit", "transition",
          "residual", "lateral_stress_deviation", "warnings", "smoothing_window_samples"}) {
        EXPECT_TRUE(t.contains(key)) << key;
        EXPECT_NE(section.find(std::string("`") + key + "`"), std::string::npos) << key;
    }
}

TEST(ExtractCurves, FolderAndFileNamesInTheFigureRunNoCommand) {
    // Two uniaxial tests share a default label, so their folder names join it in the legend;
    // the measured curve's label is its file name. Each name tries to leave its string to touch
    // ran-<n> in gnuplot's working directory (names hold no '/').
    const auto dir = test::scratch_dir();
    const std::vector<std::string> folders = {"a\n! touch ran-1", "b `touch ran-2` 'c' \"d\" \\"};
    std::vector<std::string> args;
    for (const auto& f : folders) {
        fs::create_directories(dir / f);
        args.push_back(result(dir / f, "result.h5", uniaxial()).string());
    }
    const fs::path measured = dir / "e\nsystem \"touch ran-3\".csv";
    std::ofstream(measured) << "eps_a,eps_t,eps_v,q_MPa\n0,0,0,0\n0.001,-0.0002,0.0006,30\n";
    args.insert(args.end(),
                {"--plot", (dir / "fig").string(), "--experimental", measured.string()});
    const auto ran = [&](const fs::path& where) {
        for (const char* f : {"ran-1", "ran-2", "ran-3"})
            if (fs::exists(where / f))
                return true;
        return false;
    };
    const auto r = test::run_tool("extract-curves", args);
    EXPECT_FALSE(ran(fs::current_path()));
    EXPECT_FALSE(ran(dir));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string gnu = test::read_file(dir / "fig.gnu");
    EXPECT_NE(gnu.find("title 'uniaxial compression (b `touch ran-2` ''c'' \"d\" \\)' noenhanced"),
              std::string::npos)
        << gnu;
    // A redraw from the script alone, in its folder, runs nothing either.
    ASSERT_EQ(
        test::run_shell("cd " + test::shell_quote(dir.string()) + " && gnuplot fig.gnu").exit_code,
        0);
    EXPECT_FALSE(ran(dir));
}
