// SPDX-License-Identifier: GPL-3.0-or-later
// A loading path read and analysed stage by stage, on a synthetic result with known moduli: a
// hydrostatic ramp at K1, an unload at K2 > K1 that leaves a known residual volumetric strain, a
// triaxial compression at E, nu to a peak, an unload at E_u and an oedometric stage at M. Bad
// stage records are one-line InputErrors.
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "curves/curve_csv.hpp"
#include "curves/history.hpp"
#include "curves/path_stages.hpp"
#include "h5/file.hpp"
#include "test_support.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;
using namespace tomodem::curves;

namespace {

constexpr double k1 = 10e9, k2 = 25e9;        // hydrostatic loading, unloading
constexpr double p_top = 100e6, p_low = 20e6; // the ramp's top, the unload's end
constexpr double young = 30e9, nu = 0.2;      // triaxial loading
constexpr double q_peak = 80e6;               // its peak
constexpr double e_unload = 45e9, nu_unload = 0.15, q_low = 10e6;
constexpr double m_oedo = 50e9, k0 = 0.4; // oedometric: constrained modulus, dsigma_l/dsigma_a
constexpr int samples = 40;               // per stage

/// A compression-positive state of the synthetic path.
struct Row {
    std::int64_t stage = 0;
    double eps_a = 0, eps_t = 0, sigma_a = 0, sigma_l = 0;
};

/// The path's rows: every stage takes `samples` rows after the state it starts from.
std::vector<Row> path_rows() {
    std::vector<Row> rows{{0, 0, 0, 0, 0}};
    const auto ramp = [&](std::int64_t stage, auto&& state) {
        const Row from = rows.back();
        for (int k = 1; k <= samples; ++k) {
            Row r = state(from, static_cast<double>(k) / samples);
            r.stage = stage;
            rows.push_back(r);
        }
    };
    const auto isotropic = [](double eps_v, double p) {
        return Row{0, eps_v / 3, eps_v / 3, p, p};
    };
    ramp(0, [&](const Row&, double u) { return isotropic(u * p_top / k1, u * p_top); });
    ramp(1, [&](const Row&, double u) {
        const double p = p_top - u * (p_top - p_low);
        return isotropic(p_top / k1 - (p_top - p) / k2, p);
    });
    // Linear to q_peak/2, a parabola to q_peak with zero slope, then a fall to 0.7 q_peak.
    const double x1 = q_peak / (2 * young), xp = 3 * x1, x_end = 1.6 * xp;
    ramp(2, [&](const Row& from, double u) {
        const double x = u * x_end;
        double q = young * x;
        if (x > x1 && x <= xp)
            q = q_peak - 0.5 * q_peak * std::pow((xp - x) / (xp - x1), 2);
        else if (x > xp)
            q = q_peak - 0.3 * q_peak * (x - xp) / (x_end - xp);
        return Row{0, from.eps_a + x, from.eps_t - nu * x, p_low + q, p_low};
    });
    ramp(3, [&](const Row& from, double u) {
        const double dq = u * (from.sigma_a - from.sigma_l - q_low);
        return Row{0, from.eps_a - dq / e_unload, from.eps_t + nu_unload * dq / e_unload,
                   from.sigma_a - dq, from.sigma_l};
    });
    ramp(4, [&](const Row& from, double u) {
        const double x = u * 1e-3;
        return Row{0, from.eps_a + x, from.eps_t, from.sigma_a + m_oedo * x,
                   from.sigma_l + k0 * m_oedo * x};
    });
    return rows;
}

const char* kinds = "hydrostatic; hydrostatic; triaxial_compression; triaxial_compression "
                    "(unload); oedometric";
const char* ends = "pressure_reached; pressure_reached; post_peak_stress_fraction; deviator; "
                   "axial_strain";

/// Writes the path as dem-run does (tension positive); `stage_shift` moves every stage index.
void write_path(const std::filesystem::path& file, const std::vector<Row>& rows,
                const char* stage_kinds = kinds, const char* stage_ends = ends,
                std::int64_t stage_shift = 0) {
    const std::size_t n = rows.size();
    std::vector<double> strain(6 * n, 0.0), stress(6 * n, 0.0), time(n);
    std::vector<std::int64_t> step(n), stage(n);
    for (std::size_t i = 0; i < n; ++i) {
        step[i] = static_cast<std::int64_t>(50 * i);
        time[i] = 1e-6 * static_cast<double>(i);
        stage[i] = rows[i].stage + stage_shift;
        strain[6 * i] = strain[6 * i + 1] = -rows[i].eps_t;
        strain[6 * i + 2] = -rows[i].eps_a;
        stress[6 * i] = stress[6 * i + 1] = -rows[i].sigma_l;
        stress[6 * i + 2] = -rows[i].sigma_a;
    }
    auto f = h5::File::create(file);
    f.set_attribute("/", "format", std::string("tomodem-result"));
    f.set_attribute("/", "format_version", std::int64_t{2});
    f.set_attribute("/", "loading", std::string("path"));
    f.set_attribute("/", "axial_axis", std::int64_t{2});
    f.set_attribute("/", "confining_pressure", 0.0);
    f.set_attribute("/", "strain_rate", 0.0);
    f.set_attribute("/", "status", std::string("completed"));
    f.set_attribute("/", "stop_reason", std::string("axial_strain"));
    f.write("/history/step", step);
    f.write("/history/time", time, "s");
    f.write("/history/strain_gauges", strain, {n, 6}, "1");
    f.write("/history/strain_platens", strain, {n, 6}, "1");
    f.write("/history/stress_walls", stress, {n, 6}, "Pa");
    f.write("/history/stress_internal", stress, {n, 6}, "Pa");
    f.write("/history/stage", stage);
    if (stage_kinds)
        f.set_attribute("/history/stage", "kinds", std::string(stage_kinds));
    if (stage_ends)
        f.set_attribute("/history/stage", "ends", std::string(stage_ends));
}

std::string error_of(const std::filesystem::path& p) {
    try {
        read_result(p, StressSource::walls);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

PathAnalysis analysed(const TestHistory& h) {
    return analyse_path(h, to_compression_positive(h), FitRange{}, LimitStateOptions{});
}

} // namespace

TEST(PathStages, ReadsEachStagesKindUnloadAndEnd) {
    const auto dir = test::scratch_dir();
    write_path(dir / "path.h5", path_rows());
    const auto h = read_result(dir / "path.h5", StressSource::walls);
    EXPECT_EQ(h.loading, Loading::path);
    ASSERT_EQ(h.stages.size(), 5u);
    EXPECT_EQ(h.stages[3].kind, StageKind::triaxial_compression);
    EXPECT_TRUE(h.stages[3].unload);
    EXPECT_FALSE(h.stages[2].unload);
    EXPECT_EQ(h.stages[4].kind, StageKind::oedometric);
    EXPECT_EQ(h.stages[2].end, "post_peak_stress_fraction");
    EXPECT_EQ(h.stage.size(), h.size());
    EXPECT_TRUE(h.warnings.empty());
}

TEST(PathStages, RecoverTheModuliOfEachStageAndTheResidualStrain) {
    const auto dir = test::scratch_dir();
    write_path(dir / "path.h5", path_rows());
    const auto a = analysed(read_result(dir / "path.h5", StressSource::walls));
    ASSERT_EQ(a.stages.size(), 5u);
    for (const auto& s : a.stages)
        ASSERT_TRUE(s.modulus) << s.index;
    const auto& load = a.stages[0];
    const auto& unload = a.stages[1];
    EXPECT_EQ(load.ramp, Ramp::loading);
    EXPECT_EQ(unload.ramp, Ramp::unloading);
    EXPECT_EQ(load.first_row, 0u);
    EXPECT_EQ(load.last_row, static_cast<std::size_t>(samples));
    EXPECT_EQ(unload.first_row, static_cast<std::size_t>(samples + 1));
    EXPECT_EQ(unload.start.row, load.end.row); // a stage starts where the previous one ended
    EXPECT_NEAR(load.modulus->modulus_pa, k1, 1e-6 * k1);
    EXPECT_NEAR(unload.modulus->modulus_pa, k2, 1e-6 * k2);
    EXPECT_FALSE(load.modulus->poisson_ratio);
    // The unload leaves eps_v = p_top/K1 - (p_top - p_low)/K2 at p_low.
    EXPECT_NEAR(unload.end.eps_v, p_top / k1 - (p_top - p_low) / k2, 1e-12);
    EXPECT_NEAR(unload.end.p, p_low, 1.0);

    const auto& triaxial = a.stages[2];
    EXPECT_NEAR(triaxial.modulus->modulus_pa, young, 1e-6 * young);
    ASSERT_TRUE(triaxial.modulus->poisson_ratio);
    EXPECT_NEAR(*triaxial.modulus->poisson_ratio, nu, 1e-9);
    EXPECT_NEAR(triaxial.start.sigma_l, p_low, 1.0);
    ASSERT_TRUE(triaxial.limit_states);
    EXPECT_EQ(triaxial.limit_states->limit_kind, LimitKind::peak);
    EXPECT_NEAR(triaxial.limit_states->limit.q, q_peak, 0.01 * q_peak);
    // The limit in the test's rows, on the stage's own rows.
    EXPECT_GT(triaxial.limit_states->limit.row, triaxial.first_row);
    EXPECT_LT(triaxial.limit_states->limit.row, triaxial.last_row);

    const auto& back = a.stages[3];
    EXPECT_EQ(back.ramp, Ramp::unloading);
    EXPECT_NEAR(back.modulus->modulus_pa, e_unload, 1e-6 * e_unload);
    EXPECT_NEAR(*back.modulus->poisson_ratio, nu_unload, 1e-9);
    EXPECT_FALSE(back.limit_states);

    const auto& oedometric = a.stages[4];
    EXPECT_NEAR(oedometric.modulus->modulus_pa, m_oedo, 1e-6 * m_oedo);
    EXPECT_FALSE(oedometric.modulus->poisson_ratio); // the lateral strain is held
    EXPECT_STREQ(modulus_name(StageKind::oedometric), "constrained_modulus_GPa");
}

TEST(PathStages, TheJsonNamesEachModulusAndTheResidualStrain) {
    const auto dir = test::scratch_dir();
    write_path(dir / "path.h5", path_rows());
    const auto j = to_json(analysed(read_result(dir / "path.h5", StressSource::walls)), FitRange{});
    const auto& s = j.at("stages");
    ASSERT_EQ(s.size(), 5u);
    EXPECT_NEAR(s[0]["elastic"]["bulk_modulus_GPa"].get<double>(), k1 / 1e9, 1e-6);
    EXPECT_TRUE(s[0]["residual_eps_v"].is_null());
    EXPECT_EQ(s[1]["ramp"], "unloading");
    EXPECT_NEAR(s[1]["residual_eps_v"].get<double>(), p_top / k1 - (p_top - p_low) / k2, 1e-12);
    EXPECT_NEAR(s[2]["elastic"]["young_modulus_GPa"].get<double>(), young / 1e9, 1e-6);
    EXPECT_EQ(s[2]["limit"]["kind"], "peak");
    EXPECT_TRUE(s[3]["limit"].is_null());
    EXPECT_EQ(s[3]["unload"], true);
    EXPECT_NEAR(s[4]["elastic"]["constrained_modulus_GPa"].get<double>(), m_oedo / 1e9, 1e-6);
    EXPECT_EQ(s[4]["end_reason"], "axial_strain");
    EXPECT_TRUE(j.at("elastic").is_null());
}

TEST(PathStages, TheCurveCsvNamesEachStage) {
    const auto dir = test::scratch_dir();
    write_path(dir / "path.h5", path_rows());
    const auto h = read_result(dir / "path.h5", StressSource::walls);
    std::ostringstream out;
    write_curve_csv(out, h, to_compression_positive(h), 0, "{}");
    const std::string csv = out.str();
    EXPECT_NE(csv.find(std::string("\n# stage_kinds: ") + kinds + "\n"), std::string::npos) << csv;
    EXPECT_NE(csv.find(std::string("\n# stage_ends: ") + ends + "\n"), std::string::npos);
    // The last row is in the oedometric stage, 4.
    const auto last = csv.rfind('\n', csv.size() - 2);
    EXPECT_EQ(csv.substr(last + 1).find(std::to_string(50 * 5 * samples) + ",0.0002,4,"), 0u)
        << csv.substr(last + 1);
}

TEST(PathStages, BadStageRecordsAreOneLineErrors) {
    const auto dir = test::scratch_dir();
    const auto rows = path_rows();
    write_path(dir / "shifted.h5", rows, kinds, ends, 1);
    EXPECT_NE(error_of(dir / "shifted.h5").find("stage 1 at row 0"), std::string::npos)
        << error_of(dir / "shifted.h5");
    write_path(dir / "few_kinds.h5", rows, "hydrostatic; hydrostatic", "pressure_reached");
    EXPECT_NE(error_of(dir / "few_kinds.h5").find("is stage 2, but 'kinds' lists 2 stage(s)"),
              std::string::npos)
        << error_of(dir / "few_kinds.h5");
    write_path(dir / "no_ends.h5", rows, kinds, nullptr);
    EXPECT_NE(error_of(dir / "no_ends.h5").find("/history/stage has no 'ends' attribute"),
              std::string::npos)
        << error_of(dir / "no_ends.h5");
    write_path(dir / "bad_kind.h5", rows,
               "hydrostatic; hydrostatic; torsion; triaxial_compression (unload); oedometric");
    EXPECT_NE(error_of(dir / "bad_kind.h5").find("stage 2 has kind 'torsion'"), std::string::npos)
        << error_of(dir / "bad_kind.h5");
    for (const char* f : {"shifted.h5", "few_kinds.h5", "no_ends.h5", "bad_kind.h5"})
        EXPECT_EQ(error_of(dir / f).find('\n'), std::string::npos) << f;
}
