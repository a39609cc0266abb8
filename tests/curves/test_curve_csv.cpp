// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "core/text.hpp"
#include "curves/curve_csv.hpp"
#include "synthetic_result.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;
using namespace tomodem::curves;
using tomodem::test::SyntheticTest;

namespace {

std::string csv_error(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p) << text;
    try {
        read_reference_csv(p);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

struct Written {
    TestHistory history;
    Curve curve;
    LimitStates states;
    std::string csv;
};

Written write_one(const SyntheticTest& spec) {
    const auto path = test::scratch_dir() / "result.h5";
    test::write_synthetic_result(path, spec);
    Written w;
    w.history = read_result(path, StressSource::walls);
    w.curve = to_compression_positive(w.history);
    w.states = find_limit_states(w.history, w.curve, {});
    std::ostringstream out;
    write_curve_csv(out, w.history, w.curve, w.states.loading_start_row, "{\"tool\":\"test\"}");
    w.csv = out.str();
    return w;
}

} // namespace

TEST(CurveCsv, HasMetadataCommentsOneHeaderRowAndCompressionPositiveMegapascals) {
    SyntheticTest spec;
    spec.loading_samples = 100;
    const auto w = write_one(spec);
    std::istringstream in(w.csv);
    std::string line;
    std::vector<std::string> comments, data;
    std::string header;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) == 0)
            comments.push_back(line);
        else if (header.empty())
            header = line;
        else
            data.push_back(line);
    }
    EXPECT_EQ(header, curve_csv_columns);
    EXPECT_EQ(data.size(), w.history.size());
    const auto has_comment = [&](const std::string& s) {
        for (const auto& c : comments)
            if (c.find(s) != std::string::npos)
                return true;
        return false;
    };
    EXPECT_TRUE(has_comment("# source: "));
    EXPECT_TRUE(has_comment("# provenance: {\"tool\":\"test\"}"));
    EXPECT_TRUE(has_comment("compression positive"));
    EXPECT_TRUE(has_comment("stresses MPa"));
    EXPECT_TRUE(has_comment("# confining_pressure_MPa: 50"));
    // The last row: axial loading, q in MPa equal to the curve's.
    const auto fields = split_fields(data.back(), ",");
    ASSERT_EQ(fields.size(), 10u);
    EXPECT_EQ(fields[2], "1");
    double q = 0;
    ASSERT_TRUE(parse_double(fields[9], q));
    EXPECT_NEAR(q, w.curve.q.back() / 1e6, 1e-6);
    EXPECT_GT(q, 0);
    EXPECT_EQ(split_fields(data.front(), ",")[2], "0"); // the ramp
}

TEST(CurveCsv, OurOwnCsvReadsBackAsAReferenceCurveOfTheAxialLoading) {
    SyntheticTest spec;
    spec.loading_samples = 100;
    const auto w = write_one(spec);
    const auto path = test::scratch_dir() / "curves.csv";
    std::ofstream(path) << w.csv;
    const auto r = read_reference_csv(path);
    const std::size_t start = w.states.loading_start_row;
    ASSERT_EQ(r.q.size(), w.history.size() - start);
    EXPECT_DOUBLE_EQ(r.eps_a.front(), 0);
    EXPECT_NEAR(r.eps_a.back(), w.curve.eps_a.back() - w.curve.eps_a[start], 1e-8);
    EXPECT_NEAR(r.q.back(), w.curve.q.back(), 1e-8 * w.curve.q.back()); // 9 digits in MPa
    ASSERT_TRUE(r.confining_pressure_pa);
    EXPECT_DOUBLE_EQ(*r.confining_pressure_pa, 50e6);
}

TEST(ReferenceCsv, ConvertsUnitSuffixesAndReadsTheMetadata) {
    const auto path = test::scratch_dir() / "gabet.csv";
    std::ofstream(path) << "# label: Gabet 2008, 50 MPa\n# confining_pressure_MPa: 50\n"
                           "eps_a_pct,eps_t_pct,q_kPa,note\n"
                           "0,0,0,start\n0.1,-0.02,30000,x\n\n0.2,-0.05,55000,y\n";
    const auto r = read_reference_csv(path);
    EXPECT_EQ(r.label, "Gabet 2008, 50 MPa");
    EXPECT_DOUBLE_EQ(*r.confining_pressure_pa, 50e6);
    ASSERT_EQ(r.q.size(), 3u);
    EXPECT_DOUBLE_EQ(r.eps_a[2], 0.002);
    EXPECT_DOUBLE_EQ(r.eps_t[1], -0.0002);
    EXPECT_DOUBLE_EQ(r.q[2], 55e6);
    EXPECT_TRUE(r.eps_v.empty());
}

TEST(ReferenceCsv, DerivesQAndPFromPrincipalStresses) {
    const auto path = test::scratch_dir() / "hydro.csv";
    std::ofstream(path) << "eps_a,eps_v,sigma_a_MPa,sigma_l_MPa\n0,0,0,0\n0.001,0.003,45,45\n";
    const auto r = read_reference_csv(path);
    EXPECT_DOUBLE_EQ(r.q[1], 0);
    EXPECT_DOUBLE_EQ(r.p[1], 45e6);
    EXPECT_EQ(r.label, "hydro");
}

TEST(ReferenceCsv, WrongColumnsAreClearErrors) {
    const auto dir = test::scratch_dir();
    auto e = csv_error(dir / "a.csv", "strain,stress\n0,0\n1,2\n");
    EXPECT_NE(e.find("columns [strain, stress] give no curve"), std::string::npos) << e;
    EXPECT_NE(e.find("expected eps_a and q_<unit>"), std::string::npos) << e;
    e = csv_error(dir / "b.csv", "eps_a,q\n0,0\n");
    EXPECT_NE(e.find("'q' needs a stress unit suffix"), std::string::npos) << e;
    e = csv_error(dir / "c.csv", "eps_a,q_psi\n0,0\n");
    EXPECT_NE(e.find("'q_psi' needs a stress unit suffix"), std::string::npos) << e;
    e = csv_error(dir / "d.csv", "eps_a_permil,q_MPa\n0,0\n");
    EXPECT_NE(e.find("unknown strain unit 'permil'"), std::string::npos) << e;
    e = csv_error(dir / "e.csv", "eps_a,q_MPa,q_kPa\n0,0,0\n");
    EXPECT_NE(e.find("give the same quantity"), std::string::npos) << e;
    e = csv_error(dir / "f.csv", "eps_a,q_MPa\n0,0\n0.1\n");
    EXPECT_NE(e.find("line 3: 1 fields, but the header has 2"), std::string::npos) << e;
    e = csv_error(dir / "g.csv", "eps_a,q_MPa\n0,0\n0.1,abc\n");
    EXPECT_NE(e.find("line 3: 'abc' in column 'q_MPa'"), std::string::npos) << e;
    e = csv_error(dir / "h.csv", "# nothing\n");
    EXPECT_NE(e.find("columns [none]"), std::string::npos) << e;
}

TEST(SummaryCsv, OneRowPerTestWithNanWhereAStateDoesNotApply) {
    SyntheticTest spec;
    spec.loading = Loading::hydrostatic;
    spec.loading_samples = 200;
    const auto w = write_one(spec);
    std::ostringstream out;
    write_summary_csv(out, {{"hydro", &w.history, &w.states}}, {}, "{}");
    std::istringstream in(out.str());
    std::string line, header, row;
    while (std::getline(in, line))
        if (line.rfind("#", 0) != 0)
            (header.empty() ? header : row) = line;
    const auto h = split_fields(header, ",");
    const auto r = split_fields(row, ",");
    ASSERT_EQ(h.size(), r.size());
    const auto field = [&](const std::string& name) {
        for (std::size_t i = 0; i < h.size(); ++i)
            if (h[i] == name)
                return std::string(r[i]);
        return std::string("<missing>");
    };
    EXPECT_EQ(field("test"), "hydro");
    EXPECT_EQ(field("loading"), "hydrostatic");
    EXPECT_EQ(field("young_modulus_GPa"), "nan");
    EXPECT_EQ(field("q_transition_MPa"), "nan");
    EXPECT_EQ(field("limit_kind"), "maximum_pressure");
    EXPECT_EQ(field("p_limit_MPa"), "400");
}
