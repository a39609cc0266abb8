// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/curve.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace tomodem::curves {

Curve to_compression_positive(const TestHistory& h) {
    const int a = h.axial_axis;
    const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    const std::size_t n = h.size();
    Curve c;
    for (auto* v : {&c.eps_a, &c.eps_t, &c.eps_v, &c.sigma_a, &c.sigma_l, &c.p, &c.q})
        v->resize(n);
    const Voigt& e0 = h.strain.front();
    for (std::size_t i = 0; i < n; ++i) {
        const Voigt& e = h.strain[i];
        const Voigt& s = h.stress_pa[i];
        c.eps_a[i] = -(e[a] - e0[a]);
        c.eps_t[i] = -0.5 * ((e[t1] - e0[t1]) + (e[t2] - e0[t2]));
        c.eps_v[i] = c.eps_a[i] + 2 * c.eps_t[i];
        c.sigma_a[i] = -s[a];
        c.sigma_l[i] = -0.5 * (s[t1] + s[t2]);
        c.p[i] = (c.sigma_a[i] + 2 * c.sigma_l[i]) / 3;
        c.q[i] = c.sigma_a[i] - c.sigma_l[i];
    }
    return c;
}

Curve slice_from(const Curve& c, std::size_t start, std::size_t end) {
    end = std::min(end, c.size());
    const auto cut = [&](const std::vector<double>& v, bool shift) {
        std::vector<double> out(v.begin() + static_cast<long>(start),
                                v.begin() + static_cast<long>(end));
        if (shift)
            for (double& x : out)
                x -= v[start];
        return out;
    };
    return {cut(c.eps_a, true),    cut(c.eps_t, true), cut(c.eps_v, true), cut(c.sigma_a, false),
            cut(c.sigma_l, false), cut(c.p, false),    cut(c.q, false)};
}

std::size_t axial_loading_start(const TestHistory& h, const Curve& c, double tolerance) {
    if (h.loading != Loading::triaxial)
        return 0;
    if (!h.phase.empty()) {
        const auto first = std::find(h.phase.begin(), h.phase.end(), 1);
        if (first == h.phase.end())
            throw InputError(fmt::format("'{}': /history/phase never reaches 1: the run {} "
                                         "before the axial loading",
                                         h.source, h.interrupted ? "was interrupted" : "ended"));
        // The last row of the ramp and hold is the state the axial loading starts from.
        const auto row = static_cast<std::size_t>(first - h.phase.begin());
        return row > 0 ? row - 1 : 0;
    }
    const double reached = (1 - tolerance) * h.confining_pressure_pa;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.sigma_l[i] >= reached && c.sigma_a[i] >= reached)
            return i;
    const double max_lateral = *std::max_element(c.sigma_l.begin(), c.sigma_l.end());
    throw InputError(fmt::format(
        "'{}': the confining pressure {:.4g} MPa is never reached (largest lateral stress "
        "{:.4g} MPa{}): no deviatoric stage to analyse",
        h.source, h.confining_pressure_pa / 1e6, max_lateral / 1e6,
        h.interrupted ? ", the run was interrupted" : ""));
}

} // namespace tomodem::curves
