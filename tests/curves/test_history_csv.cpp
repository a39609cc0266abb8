// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "curves/history_csv.hpp"
#include "curves/limit_states.hpp"
#include "synthetic_result.hpp"
#include "test_support.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>

using namespace tomodem;
using namespace tomodem::curves;
using tomodem::test::CurveShape;
using tomodem::test::SyntheticTest;
namespace fs = std::filesystem;

namespace {

/// The history as another code would report it: compression-positive axial and lateral
/// strains and stresses, every digit kept, the test in metadata lines.
void write_as_csv(const fs::path& path, const TestHistory& h, bool with_stage) {
    std::ofstream out(path);
    out << "# from another code\n# loading: " << loading_name(h.loading) << '\n'
        << fmt::format("# confining_pressure_MPa: {:.17g}\n", h.confining_pressure_pa / 1e6)
        << "# sign_convention: compression positive\n"
        << "step,time_s," << (with_stage ? "stage," : "")
        << "eps_a,eps_t,sigma_a_Pa,sigma_l_Pa,other\n";
    const int a = h.axial_axis, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    // Stage 1 from the row the axial loading starts on: the one before dem-run's phase 1.
    std::size_t loading_start = h.size();
    for (std::size_t i = 0; with_stage && i < h.size() && loading_start == h.size(); ++i)
        if (h.phase[i] == 1)
            loading_start = i > 0 ? i - 1 : 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
        const auto& e = h.strain[i];
        const auto& s = h.stress_pa[i];
        out << h.step[i] << ',' << fmt::format("{:.17g}", h.time_s[i]) << ','
            << (with_stage ? (i >= loading_start ? "1," : "0,") : "")
            << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},x\n", -e[a], -0.5 * (e[t1] + e[t2]),
                           -s[a], -0.5 * (s[t1] + s[t2]));
    }
}

/// Numbers agree to `rel` (relative, or absolute near zero); everything else exactly.
void expect_close(const nlohmann::json& a, const nlohmann::json& b, double rel,
                  const std::string& where) {
    if (a.is_number_float() || b.is_number_float()) {
        ASSERT_TRUE(a.is_number() && b.is_number()) << where;
        const double x = a.get<double>(), y = b.get<double>();
        EXPECT_LE(std::abs(x - y), rel * std::max({1e-12, std::abs(x), std::abs(y)}))
            << where << ": " << x << " vs " << y;
    } else if (a.is_object()) {
        ASSERT_TRUE(b.is_object()) << where;
        EXPECT_EQ(a.size(), b.size()) << where;
        for (const auto& [key, value] : a.items())
            expect_close(value, b.at(key), rel, where + "/" + key);
    } else if (a.is_array()) {
        ASSERT_EQ(a.size(), b.size()) << where;
        for (std::size_t i = 0; i < a.size(); ++i)
            expect_close(a[i], b[i], rel, where + "/" + std::to_string(i));
    } else {
        EXPECT_EQ(a, b) << where;
    }
}

nlohmann::json limit_states_of(const TestHistory& h) {
    LimitStateOptions o;
    if (h.loading == Loading::hydrostatic)
        o.fit_range = parse_fit_range("5MPa:40MPa");
    return to_json(find_limit_states(h, to_compression_positive(h), o), o.fit_range);
}

std::string error_of(const std::string& text) {
    const auto file = test::scratch_dir() / "h.csv";
    std::ofstream(file) << text;
    try {
        read_history_csv(file);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(HistoryCsv, GivesTheLimitStatesOfTheSameHistoryReadFromAResult) {
    std::vector<std::pair<std::string, SyntheticTest>> specs;
    specs.emplace_back("uniaxial compression", test::uniaxial_compression());
    SyntheticTest s;
    s.write_phase = true;
    specs.emplace_back("triaxial, with stages", s);
    s.write_phase = false;
    s.shape = CurveShape::plateau;
    s.confining_pressure_pa = 400e6;
    s.peak_q_pa = 600e6;
    specs.emplace_back("triaxial plateau, no stages", s);
    s = test::uniaxial_compression();
    s.loading = Loading::uniaxial_tension;
    s.peak_q_pa = 3e6;
    specs.emplace_back("uniaxial tension", s);
    s = SyntheticTest{};
    s.loading = Loading::hydrostatic;
    s.confining_pressure_pa = 0;
    specs.emplace_back("hydrostatic", s);
    s = test::uniaxial_compression();
    s.stress_noise_pa = 0.2e6;
    s.strain_noise = 2e-6;
    specs.emplace_back("noisy uniaxial compression", s);

    const auto dir = test::scratch_dir();
    for (const auto& [name, spec] : specs) {
        test::write_synthetic_result(dir / "r.h5", spec);
        const auto from_result = read_result(dir / "r.h5", StressSource::walls);
        write_as_csv(dir / "h.csv", from_result, spec.write_phase);
        const auto from_csv = read_history(dir / "h.csv", StressSource::walls, StrainSource::gauges,
                                           HistoryFormat::automatic);
        EXPECT_EQ(from_csv.loading, from_result.loading) << name;
        EXPECT_EQ(from_csv.size(), from_result.size()) << name;
        EXPECT_EQ(from_csv.phase, from_result.phase) << name;
        EXPECT_EQ(from_csv.step, from_result.step) << name;
        // Identical where the lateral axes agree exactly; the noisy case averages two noisy
        // axes in another order, so it agrees to rounding.
        const double tolerance = spec.stress_noise_pa > 0 ? 1e-9 : 0.0;
        expect_close(limit_states_of(from_csv), limit_states_of(from_result), tolerance, name);
    }
}

TEST(HistoryCsv, DerivesMissingColumnsAndConvertsUnitsAndSigns) {
    const auto dir = test::scratch_dir();
    // q and p in kPa, eps_v and eps_a in percent, tension positive.
    std::ofstream(dir / "a.csv") << "# loading: uniaxial_compression\n"
                                    "# sign_convention: tension positive\n"
                                    "eps_a_pct,eps_v_pct,q_kPa,p_kPa\n"
                                    "0,0,0,0\n-0.1,-0.05,-3000,-1000\n-0.2,-0.1,-6000,-2000\n";
    auto h = read_history_csv(dir / "a.csv");
    auto c = to_compression_positive(h);
    EXPECT_DOUBLE_EQ(c.eps_a[2], 2e-3);
    EXPECT_DOUBLE_EQ(c.eps_t[2], -0.5e-3);
    EXPECT_DOUBLE_EQ(c.q[2], 6e6);
    EXPECT_DOUBLE_EQ(c.p[2], 2e6);
    EXPECT_DOUBLE_EQ(c.sigma_l[2], 0.0);
    // A hydrostatic press: p and eps_v alone, unsuffixed with a stated unit.
    std::ofstream(dir / "b.csv") << "# loading: hydrostatic\n# stress_unit: MPa\n"
                                    "eps_v,p\n0,0\n0.003,30\n0.006,60\n";
    h = read_history_csv(dir / "b.csv");
    c = to_compression_positive(h);
    EXPECT_DOUBLE_EQ(c.p[2], 60e6);
    EXPECT_DOUBLE_EQ(c.q[2], 0.0);
    EXPECT_NEAR(c.eps_v[2], 0.006, 1e-15);
    EXPECT_EQ(h.status, "completed");
}

TEST(HistoryCsvErrors, NameWhatToAdd) {
    const std::string rows = "eps_a,eps_t,sigma_a_MPa,sigma_l_MPa\n0,0,0,0\n1e-3,-2e-4,30,0\n"
                             "2e-3,-4e-4,60,0\n";
    const std::pair<std::string, const char*> cases[] = {
        {rows, "no '# loading: ...' line"},
        {"# loading: compression\n" + rows, "loading 'compression' is not"},
        {"# loading: triaxial\n" + rows, "needs a '# confining_pressure_MPa"},
        {"# loading: triaxial\n# confining_pressure_MPa: fifty\n" + rows, "not a finite number"},
        {"# loading: uniaxial_compression\n# sign_convention: up\n" + rows, "sign_convention"},
        {"# loading: uniaxial_compression\neps_a,sigma_a_MPa,sigma_l_MPa\n0,0,0\n",
         "give no strains"},
        {"# loading: uniaxial_compression\neps_a,eps_t,q_MPa\n0,0,0\n", "give no stresses"},
        {"# loading: uniaxial_compression\neps_a,eps_t,sigma_a,sigma_l\n0,0,0,0\n",
         "needs a stress unit"},
        {"# loading: uniaxial_compression\n" + rows.substr(0, rows.find("1e-3")),
         "at least 3 are needed"},
        {"# loading: uniaxial_compression\n# status: crashed\n" + rows, "status 'crashed'"},
    };
    for (const auto& [text, fragment] : cases) {
        const auto e = error_of(text);
        EXPECT_NE(e.find(fragment), std::string::npos) << text << " -> " << e;
    }
    EXPECT_EQ(parse_history_format("csv"), HistoryFormat::csv);
    EXPECT_THROW(parse_history_format("xlsx"), InputError);
}
