// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "curves/history.hpp"
#include "h5/file.hpp"
#include "synthetic_result.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <limits>

using namespace tomodem;
using namespace tomodem::curves;
using tomodem::test::SyntheticTest;

namespace {

std::string error_of(const std::filesystem::path& p, StressSource s = StressSource::walls) {
    try {
        read_result(p, s);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(ReadResult, ReadsTheAttributesAndEveryRow) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 100;
    test::write_synthetic_result(dir / "r.h5", spec);
    const auto h = read_result(dir / "r.h5", StressSource::walls);
    EXPECT_EQ(h.loading, Loading::triaxial);
    EXPECT_DOUBLE_EQ(h.confining_pressure_pa, 50e6);
    EXPECT_EQ(h.axial_axis, 2);
    EXPECT_EQ(h.status, "completed");
    EXPECT_FALSE(h.interrupted);
    EXPECT_EQ(h.size(), spec.ramp_samples + spec.loading_samples);
    EXPECT_EQ(h.strain.size(), h.size());
    EXPECT_TRUE(h.warnings.empty());
}

TEST(ReadResult, ReadsTheGaugeStrainsByDefaultAndThePlatensOnRequest) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 100;
    spec.platen_scale = 1.25; // the platens also see the spheres' penetration into the walls
    test::write_synthetic_result(dir / "r.h5", spec);
    const auto gauges = read_result(dir / "r.h5", StressSource::walls);
    const auto platens = read_result(dir / "r.h5", StressSource::walls, StrainSource::platens);
    EXPECT_EQ(gauges.strain_source, StrainSource::gauges);
    EXPECT_EQ(gauges.strain_dataset, "/history/strain_gauges");
    EXPECT_EQ(platens.strain_dataset, "/history/strain_platens");
    const std::size_t i = gauges.size() - 1;
    ASSERT_NE(gauges.strain[i][2], 0.0);
    EXPECT_DOUBLE_EQ(platens.strain[i][2], 1.25 * gauges.strain[i][2]);
    EXPECT_TRUE(gauges.warnings.empty());
}

TEST(ReadResult, AVersionOneResultFallsBackToThePlatenStrainsWithAWarning) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 100;
    spec.format_version = 1;
    test::write_synthetic_result(dir / "r.h5", spec);
    const auto h = read_result(dir / "r.h5", StressSource::walls);
    EXPECT_EQ(h.strain_source, StrainSource::platens);
    EXPECT_EQ(h.strain_dataset, "/history/strain");
    ASSERT_EQ(h.warnings.size(), 1u);
    EXPECT_NE(h.warnings[0].find("no gauge strains"), std::string::npos) << h.warnings[0];
    EXPECT_TRUE(
        read_result(dir / "r.h5", StressSource::walls, StrainSource::platens).warnings.empty());
}

TEST(ReadResult, ConvertsToCompressionPositiveWithTheInvariantsOfTheConvention) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading = Loading::uniaxial_compression;
    spec.loading_samples = 100;
    test::write_synthetic_result(dir / "r.h5", spec);
    const auto h = read_result(dir / "r.h5", StressSource::walls);
    const auto c = to_compression_positive(h);
    const std::size_t i = 20;
    // Tension-positive storage: an axially compressed, laterally swelling specimen.
    ASSERT_LT(h.stress_pa[i][2], 0);
    EXPECT_DOUBLE_EQ(c.sigma_a[i], -h.stress_pa[i][2]);
    EXPECT_GT(c.eps_a[i], 0);
    EXPECT_LT(c.eps_t[i], 0);
    EXPECT_DOUBLE_EQ(c.eps_v[i], c.eps_a[i] + 2 * c.eps_t[i]);
    EXPECT_DOUBLE_EQ(c.p[i], (c.sigma_a[i] + 2 * c.sigma_l[i]) / 3);
    EXPECT_DOUBLE_EQ(c.q[i], c.sigma_a[i] - c.sigma_l[i]);
    EXPECT_NEAR(c.sigma_l[i], 0, 1e-9);
}

TEST(ReadResult, AnyAxisCanBeTheLoadingAxis) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 50;
    test::write_synthetic_result(dir / "z.h5", spec);
    spec.axial_axis = 0;
    test::write_synthetic_result(dir / "x.h5", spec);
    const auto cz = to_compression_positive(read_result(dir / "z.h5", StressSource::walls));
    const auto cx = to_compression_positive(read_result(dir / "x.h5", StressSource::walls));
    EXPECT_EQ(cz.q, cx.q);
    EXPECT_EQ(cz.eps_t, cx.eps_t);
}

TEST(ReadResult, ConvertsOtherUnitsWithAWarning) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 50;
    test::write_synthetic_result(dir / "si.h5", spec);
    spec.stress_unit = "MPa";
    spec.strain_unit = "%";
    test::write_synthetic_result(dir / "mixed.h5", spec);
    const auto si = read_result(dir / "si.h5", StressSource::walls);
    const auto mixed = read_result(dir / "mixed.h5", StressSource::walls);
    ASSERT_EQ(mixed.warnings.size(), 2u);
    EXPECT_NE(mixed.warnings[0].find("converted"), std::string::npos);
    for (std::size_t i = 0; i < si.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(mixed.stress_pa[i][c], si.stress_pa[i][c], 1e-6 * 1e8);
            EXPECT_NEAR(mixed.strain[i][c], si.strain[i][c], 1e-15);
        }
}

TEST(ReadResult, RefusesUnknownOrMissingUnits) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 20;
    test::write_synthetic_result(dir / "r.h5", spec);
    // Rewrite the stress with an unknown unit, then with none.
    auto rewrite = [&](const std::string& unit) {
        const auto src = h5::File::open_read(dir / "r.h5");
        std::vector<std::size_t> dims;
        const auto walls = src.read<double>("/history/stress_walls", &dims);
        auto f = h5::File::create(dir / "bad.h5");
        for (const char* a : {"format", "loading", "status", "stop_reason"})
            f.set_attribute("/", a, src.string_attribute("/", a));
        for (const char* a : {"format_version", "axial_axis", "confining_pressure", "strain_rate"})
            f.set_attribute("/", a, src.double_attribute("/", a));
        f.write("/history/step", src.read<std::int64_t>("/history/step"));
        f.write("/history/time", src.read<double>("/history/time"), "s");
        f.write("/history/strain_gauges", src.read<double>("/history/strain_gauges"), dims, "1");
        f.write("/history/stress_walls", walls, dims, unit);
    };
    rewrite("psi");
    EXPECT_NE(error_of(dir / "bad.h5").find("unit 'psi'"), std::string::npos)
        << error_of(dir / "bad.h5");
    rewrite("");
    EXPECT_NE(error_of(dir / "bad.h5").find("no 'unit' attribute"), std::string::npos);
    // stress_internal was not written: asking for it names the dataset.
    EXPECT_NE(error_of(dir / "bad.h5", StressSource::internal).find("stress_internal"),
              std::string::npos);
}

TEST(ReadResult, RefusesFilesThatAreNotResults) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "text.h5") << "not hdf5\n";
    EXPECT_NE(error_of(dir / "text.h5").find("not an HDF5 file"), std::string::npos);
    {
        auto f = h5::File::create(dir / "packing.h5");
        f.set_attribute("/", "format", std::string("tomodem-packing"));
    }
    EXPECT_NE(error_of(dir / "packing.h5").find("not a dem-run result"), std::string::npos);
    EXPECT_NE(error_of(dir / "missing.h5").find("does not exist"), std::string::npos);
}

TEST(ReadResult, RefusesAHistoryOfTwoSamples) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading = Loading::uniaxial_compression;
    spec.loading_samples = 100;
    spec.keep_fraction = 0.01; // 2 rows
    test::write_synthetic_result(dir / "short.h5", spec);
    EXPECT_NE(error_of(dir / "short.h5").find("at least 3"), std::string::npos);
}

TEST(ReadResult, WarnsAboutAnInterruptedRun) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 100;
    spec.keep_fraction = 0.5;
    spec.status = "interrupted";
    spec.stop_reason = "wall-clock limit";
    test::write_synthetic_result(dir / "r.h5", spec);
    const auto h = read_result(dir / "r.h5", StressSource::walls);
    EXPECT_TRUE(h.interrupted);
    ASSERT_EQ(h.warnings.size(), 1u);
    EXPECT_NE(h.warnings[0].find("interrupted (wall-clock limit)"), std::string::npos);
}

TEST(ReadResult, RefusesATriaxialTestWithoutConfinement) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.confining_pressure_pa = 0;
    spec.loading_samples = 20;
    test::write_synthetic_result(dir / "r.h5", spec);
    EXPECT_NE(error_of(dir / "r.h5").find("positive confining_pressure"), std::string::npos);
}

TEST(ReadResult, RefusesNonFiniteValuesByRow) {
    const auto dir = test::scratch_dir();
    SyntheticTest spec;
    spec.loading_samples = 20;
    spec.stress_noise_pa = std::numeric_limits<double>::quiet_NaN();
    test::write_synthetic_result(dir / "r.h5", spec);
    EXPECT_NE(error_of(dir / "r.h5").find("/history/stress_walls row 0 is not finite"),
              std::string::npos)
        << error_of(dir / "r.h5");
}
