// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/smoothing.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tomodem::curves {

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<std::size_t>& rows) {
    LinearFit f;
    f.points = rows.size();
    double mx = 0, my = 0;
    for (auto i : rows) {
        mx += x[i];
        my += y[i];
    }
    mx /= static_cast<double>(rows.size());
    my /= static_cast<double>(rows.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (auto i : rows) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (rows.size() < 2 || !(sxx > 0))
        throw std::invalid_argument("a line needs at least two points with distinct x");
    f.slope = sxy / sxx;
    f.intercept = my - f.slope * mx;
    f.r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
    return f;
}

std::vector<double> savitzky_golay(const std::vector<double>& y, std::size_t window) {
    if (window <= 1)
        return y;
    if (window % 2 == 0 || window > y.size())
        throw std::invalid_argument("the smoothing window must be odd and fit in the data");
    const long m = static_cast<long>(window / 2);
    const long n = static_cast<long>(y.size());
    // Interior weights of the quadratic/cubic smoother (Savitzky & Golay 1964):
    //   c_k = 3 (3m^2 + 3m - 1 - 5k^2) / ((2m - 1)(2m + 1)(2m + 3)),  k = -m..m.
    const double den = static_cast<double>((2 * m - 1) * (2 * m + 1) * (2 * m + 3));
    std::vector<double> c(window);
    for (long k = -m; k <= m; ++k)
        c[static_cast<std::size_t>(k + m)] =
            3.0 * static_cast<double>(3 * m * m + 3 * m - 1 - 5 * k * k) / den;
    std::vector<double> out(y.size());
    for (long i = m; i < n - m; ++i) {
        double s = 0;
        for (long k = -m; k <= m; ++k)
            s += c[static_cast<std::size_t>(k + m)] * y[static_cast<std::size_t>(i + k)];
        out[static_cast<std::size_t>(i)] = s;
    }
    // Ends: evaluate the quadratic fitted to the first (last) window at each end sample.
    const auto fit_end = [&](long first) {
        Eigen::MatrixXd a(window, 3);
        Eigen::VectorXd b(window);
        for (long k = 0; k < static_cast<long>(window); ++k) {
            const double t = static_cast<double>(k - m);
            a.row(k) << 1.0, t, t * t;
            b(k) = y[static_cast<std::size_t>(first + k)];
        }
        return Eigen::Vector3d(a.colPivHouseholderQr().solve(b));
    };
    const Eigen::Vector3d head = fit_end(0), tail = fit_end(n - static_cast<long>(window));
    for (long k = 0; k < m; ++k) {
        const double th = static_cast<double>(k - m);
        out[static_cast<std::size_t>(k)] = head(0) + head(1) * th + head(2) * th * th;
        const double tt = static_cast<double>(k + 1);
        out[static_cast<std::size_t>(n - m + k)] = tail(0) + tail(1) * tt + tail(2) * tt * tt;
    }
    return out;
}

double noise_level(const std::vector<double>& y) {
    if (y.size() < 3)
        return 0;
    std::vector<double> d(y.size() - 2);
    for (std::size_t i = 1; i + 1 < y.size(); ++i)
        d[i - 1] = std::abs(y[i + 1] - 2 * y[i] + y[i - 1]);
    auto mid = d.begin() + static_cast<long>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    // For white noise of deviation s the second difference has deviation s sqrt(6); 1.4826
    // turns a median absolute value into a standard deviation.
    return 1.4826 * *mid / std::sqrt(6.0);
}

} // namespace tomodem::curves
