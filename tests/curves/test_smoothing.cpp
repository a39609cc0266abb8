// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/smoothing.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numeric>
#include <random>

using namespace tomodem::curves;

namespace {

std::vector<std::size_t> all_rows(std::size_t n) {
    std::vector<std::size_t> rows(n);
    std::iota(rows.begin(), rows.end(), 0);
    return rows;
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s / static_cast<double>(a.size()));
}

} // namespace

TEST(FitLine, RecoversAnExactLine) {
    std::vector<double> x, y;
    for (int i = 0; i < 10; ++i) {
        x.push_back(0.1 * i);
        y.push_back(3.5 * x.back() - 2);
    }
    const auto f = fit_line(x, y, all_rows(10));
    EXPECT_NEAR(f.slope, 3.5, 1e-12);
    EXPECT_NEAR(f.intercept, -2, 1e-12);
    EXPECT_NEAR(f.r2, 1, 1e-12);
    EXPECT_EQ(f.points, 10u);
}

TEST(FitLine, UsesOnlyTheGivenRowsAndRefusesADegenerateSet) {
    std::vector<double> x = {0, 1, 2, 3}, y = {0, 1, 100, 3};
    EXPECT_NEAR(fit_line(x, y, {0, 1, 3}).slope, 1, 1e-12);
    EXPECT_THROW(fit_line(x, y, {2}), std::invalid_argument);
    EXPECT_THROW(fit_line({1, 1, 1}, {0, 1, 2}, {0, 1, 2}), std::invalid_argument);
}

TEST(SavitzkyGolay, ReproducesAQuadraticEverywhereIncludingTheEnds) {
    std::vector<double> y;
    for (int i = 0; i < 50; ++i)
        y.push_back(2 + 0.3 * i - 0.01 * i * i);
    const auto s = savitzky_golay(y, 11);
    ASSERT_EQ(s.size(), y.size());
    for (std::size_t i = 0; i < y.size(); ++i)
        EXPECT_NEAR(s[i], y[i], 1e-9) << "sample " << i;
}

TEST(SavitzkyGolay, ReducesWhiteNoiseAsItsWeightsPredict) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0, 1);
    const std::size_t n = 20000, w = 21;
    std::vector<double> clean(n), noisy(n);
    for (std::size_t i = 0; i < n; ++i) {
        clean[i] = std::sin(1e-3 * static_cast<double>(i));
        noisy[i] = clean[i] + noise(rng);
    }
    const auto s = savitzky_golay(noisy, w);
    // Interior variance factor of the quadratic smoother: c_0 = 3(3m^2+3m-1)/((2m-1)(2m+1)(2m+3)).
    const double m = 10;
    const double c0 = 3 * (3 * m * m + 3 * m - 1) / ((2 * m - 1) * (2 * m + 1) * (2 * m + 3));
    EXPECT_NEAR(rms(s, clean), std::sqrt(c0), 0.05 * std::sqrt(c0));
}

TEST(SavitzkyGolay, WindowOneIsTheIdentityAndBadWindowsAreRefused) {
    const std::vector<double> y = {1, 5, 2, 8};
    EXPECT_EQ(savitzky_golay(y, 1), y);
    EXPECT_THROW(savitzky_golay(y, 2), std::invalid_argument);
    EXPECT_THROW(savitzky_golay(y, 5), std::invalid_argument);
}

TEST(NoiseLevel, EstimatesTheDeviationOnACurvedSignalWithAJump) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0, 0.02);
    std::vector<double> y;
    for (int i = 0; i < 5000; ++i)
        y.push_back(std::sin(2e-3 * i) * 10 + (i > 2500 ? -5.0 : 0.0) + noise(rng));
    EXPECT_NEAR(noise_level(y), 0.02, 0.002);
    std::vector<double> smooth;
    for (int i = 0; i < 5000; ++i)
        smooth.push_back(std::sin(2e-3 * i) * 10);
    EXPECT_LT(noise_level(smooth), 1e-4);
}
