// SPDX-License-Identifier: GPL-3.0-or-later
#include "synthetic_result.hpp"

#include "curves/curve.hpp"
#include "curves/units.hpp"
#include "h5/file.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace tomodem::test {

using curves::Loading;

namespace {

// Hydrostatic law p(eps_v): K, then K/4 above 60 MPa, then 2K above 200 MPa.
constexpr double p_collapse = 60e6, p_stiffen = 200e6;

double hydrostatic_strain(double p, double k) {
    const double e1 = p_collapse / k;
    const double e2 = e1 + (p_stiffen - p_collapse) / (k / 4);
    if (p <= p_collapse)
        return p / k;
    if (p <= p_stiffen)
        return e1 + (p - p_collapse) / (k / 4);
    return e2 + (p - p_stiffen) / (2 * k);
}

struct Shape {
    const SyntheticTest& s;
    double q_peak, e, x1, xp, xs, xd, c, x_end;

    explicit Shape(const SyntheticTest& spec)
        : s(spec), q_peak(spec.peak_q_pa), e(spec.young_modulus_pa), x1(q_peak / (2 * e)),
          xp(1.5 * q_peak / e), xs(0.5 * xp), xd(spec.dilatancy_onset * xp),
          c(spec.loading == Loading::uniaxial_tension
                ? 0.0
                : (1 - 2 * spec.poisson_ratio) /
                      (4 * (spec.transition - spec.dilatancy_onset) * xp)),
          x_end(spec.final_strain * xp) {}

    double q(double x) const {
        const bool dip = x >= s.dip_from * xp && x <= s.dip_to * xp;
        return curve(x) - (dip ? s.dip_depth * q_peak : 0);
    }
    double curve(double x) const {
        if (x <= x1)
            return e * x;
        switch (s.shape) {
        case CurveShape::peak:
            if (x <= xp) {
                const double u = (xp - x) / (xp - x1);
                return q_peak - 0.5 * q_peak * u * u;
            }
            return q_peak -
                   (1 - s.residual_fraction) * q_peak * (1 - std::exp(-std::pow((x - xp) / xs, 2)));
        case CurveShape::plateau:
            return q_peak - 0.5 * q_peak * std::exp(-2 * e * (x - x1) / q_peak);
        case CurveShape::hardening:
            return 0.5 * q_peak + 0.3 * e * (x - x1);
        }
        return 0;
    }
    double eps_t(double x) const {
        const double d = std::max(0.0, x - xd);
        return -s.poisson_ratio * x - c * d * d;
    }
};

} // namespace

SyntheticTruth expected(const SyntheticTest& spec) {
    const Shape sh(spec);
    const double sign = curves::loading_sign(spec.loading);
    SyntheticTruth t;
    t.peak_eps_a = sign * sh.xp;
    t.peak_q = sign * sh.q_peak;
    const double xt = spec.transition * sh.xp;
    t.transition_eps_a = xt;
    t.transition_eps_v = xt + 2 * sh.eps_t(xt);
    t.residual_q = sign * sh.q(sh.x_end);
    t.plateau_onset_eps_a = sh.x1 + sh.q_peak / (2 * sh.e) * std::log(25.0);
    t.plateau_q = sign * sh.q_peak;
    t.loading_start_row = spec.loading == Loading::triaxial ? spec.ramp_samples - 1 : 0;
    return t;
}

SyntheticTruth write_synthetic_result(const std::filesystem::path& path,
                                      const SyntheticTest& spec) {
    const Shape sh(spec);
    const double sign = curves::loading_sign(spec.loading);
    // Compression-positive samples: axial and transverse strain and stress.
    std::vector<double> ea, et, sa, sl;
    const auto add = [&](double eps_a, double eps_t, double sigma_a, double sigma_l) {
        ea.push_back(eps_a);
        et.push_back(eps_t);
        sa.push_back(sigma_a);
        sl.push_back(sigma_l);
    };
    const std::size_t n_load = spec.loading_samples;
    if (spec.loading == Loading::hydrostatic) {
        for (std::size_t k = 0; k <= n_load; ++k) {
            const double p =
                spec.hydrostatic_max_pa * static_cast<double>(k) / static_cast<double>(n_load);
            const double ev = hydrostatic_strain(p, spec.bulk_modulus_pa);
            add(ev / 3, ev / 3, p, p);
        }
    } else {
        double e0 = 0, sc = 0;
        if (spec.loading == Loading::triaxial) {
            sc = spec.confining_pressure_pa;
            for (std::size_t k = 0; k < spec.ramp_samples; ++k) {
                const double p =
                    sc * static_cast<double>(k) / static_cast<double>(spec.ramp_samples - 1);
                const double ev = hydrostatic_strain(p, spec.bulk_modulus_pa);
                add(ev / 3, ev / 3, p, p);
            }
            e0 = ea.back();
        }
        for (std::size_t k = spec.loading == Loading::triaxial ? 1 : 0; k <= n_load; ++k) {
            const double x = sh.x_end * static_cast<double>(k) / static_cast<double>(n_load);
            add(e0 + sign * x, e0 + sign * sh.eps_t(x), sc + sign * sh.q(x), sc);
        }
    }
    const std::size_t rows = std::max<std::size_t>(
        1,
        static_cast<std::size_t>(std::ceil(spec.keep_fraction * static_cast<double>(ea.size()))));

    std::mt19937_64 rng(spec.seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    const double stress_factor = *curves::stress_unit_to_pa(spec.stress_unit);
    const double internal_factor = *curves::stress_unit_to_pa(spec.internal_stress_unit);
    const double strain_factor = *curves::strain_unit_to_ratio(spec.strain_unit);
    const int a = spec.axial_axis, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    std::vector<double> strain(6 * rows, 0.0), walls(6 * rows, 0.0), internal(6 * rows, 0.0);
    std::vector<double> time(rows), time_step(rows, 1e-7), unbalanced(rows, 1e-3);
    std::vector<std::int64_t> step(rows);
    for (std::size_t i = 0; i < rows; ++i) {
        step[i] = static_cast<std::int64_t>(100 * i);
        time[i] = 1e-5 * static_cast<double>(i);
        // Tension positive, as dem-run stores them.
        double* e = &strain[6 * i];
        double* s = &walls[6 * i];
        e[a] = -ea[i];
        e[t1] = e[t2] = -et[i];
        s[a] = -sa[i];
        s[t1] = s[t2] = -sl[i];
        for (int c = 0; c < 3; ++c) {
            e[c] += spec.strain_noise * noise(rng);
            s[c] += spec.stress_noise_pa * noise(rng);
        }
        for (int c = 0; c < 6; ++c) {
            internal[6 * i + c] = spec.internal_scale * s[c] / internal_factor;
            s[c] /= stress_factor;
            e[c] /= strain_factor;
        }
    }

    auto f = h5::File::create(path);
    f.set_attribute("/", "format", std::string("tomodem-result"));
    f.set_attribute("/", "format_version", std::int64_t{spec.format_version});
    f.set_attribute("/", "provenance", std::string(R"({"tool":"synthetic-result"})"));
    f.set_attribute("/", "scene", std::string("# synthetic history\n"));
    f.set_attribute("/", "loading", std::string(curves::loading_name(spec.loading)));
    f.set_attribute("/", "axial_axis", std::int64_t{spec.axial_axis});
    f.set_attribute("/", "confining_pressure", spec.confining_pressure_pa);
    f.set_attribute("/", "strain_rate", sh.x_end / (1e-5 * static_cast<double>(n_load)));
    f.set_attribute("/", "status", spec.status);
    f.set_attribute("/", "stop_reason", spec.stop_reason);
    f.write("/history/step", step);
    f.write("/history/time", time, "s");
    f.write("/history/time_step", time_step, "s");
    if (spec.format_version == 1) {
        f.write("/history/strain", strain, {rows, 6}, spec.strain_unit);
    } else {
        f.write("/history/strain_gauges", strain, {rows, 6}, spec.strain_unit);
        for (double& e : strain)
            e *= spec.platen_scale;
        f.write("/history/strain_platens", strain, {rows, 6}, spec.strain_unit);
    }
    f.write("/history/stress_walls", walls, {rows, 6}, spec.stress_unit);
    f.write("/history/stress_internal", internal, {rows, 6}, spec.internal_stress_unit);
    f.write("/history/unbalanced_force_ratio", unbalanced);
    if (spec.write_phase) {
        const std::size_t first_axial =
            spec.loading == Loading::triaxial ? spec.ramp_samples : std::size_t{0};
        std::vector<std::int64_t> phase(rows);
        for (std::size_t i = 0; i < rows; ++i)
            phase[i] = i >= first_axial ? 1 : 0;
        f.write("/history/phase", phase);
    }
    return expected(spec);
}

} // namespace tomodem::test
