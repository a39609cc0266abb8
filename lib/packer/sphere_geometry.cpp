// SPDX-License-Identifier: GPL-3.0-or-later
#include "packer/sphere_geometry.hpp"

#include "core/constants.hpp"

#include <algorithm>
#include <cmath>

namespace tomodem::packer {

int tangent_spheres(const std::array<Constraint, 4>& con, std::array<TangentSphere, 2>& out) {
    int ref = -1;
    for (int i = 0; i < 4 && ref < 0; ++i)
        if (!con[i].is_plane)
            ref = i;
    if (ref < 0)
        return 0;
    // Work relative to the reference centre: the equations stay well scaled whatever the
    // absolute position of the packing.
    const Vec3 c0 = con[ref].point;
    const double r0 = con[ref].value;
    double scale = r0;
    // Rows m . y = e + f r, with y = x - c0.
    std::array<Vec3, 3> m;
    std::array<double, 3> e{}, f{};
    int row = 0;
    for (int i = 0; i < 4; ++i) {
        if (i == ref)
            continue;
        const Constraint& c = con[i];
        if (c.is_plane) {
            m[row] = c.point;
            e[row] = c.value - dot(c.point, c0);
            f[row] = 1;
        } else {
            const Vec3 d = sub(c.point, c0);
            const double ri = c.value;
            m[row] = {2 * d[0], 2 * d[1], 2 * d[2]};
            e[row] = dot(d, d) - ri * ri + r0 * r0;
            f[row] = -2 * (ri - r0);
            scale = std::max({scale, ri, norm(d)});
        }
        ++row;
    }
    // Cramer's rule on the columns of m.
    const Vec3 k0 = cross(m[1], m[2]), k1 = cross(m[2], m[0]), k2 = cross(m[0], m[1]);
    const double det = dot(m[0], k0);
    const double row_norm = std::sqrt(dot(m[0], m[0]) * dot(m[1], m[1]) * dot(m[2], m[2]));
    if (!(std::abs(det) > 1e-10 * row_norm))
        return 0; // coplanar centres or parallel planes: no isolated solution
    Vec3 u{}, v{};
    for (int a = 0; a < 3; ++a) {
        u[a] = (e[0] * k0[a] + e[1] * k1[a] + e[2] * k2[a]) / det;
        v[a] = (f[0] * k0[a] + f[1] * k1[a] + f[2] * k2[a]) / det;
    }
    // |u + v r|^2 = (r + r0)^2
    const double qa = dot(v, v) - 1;
    const double qb = 2 * (dot(u, v) - r0);
    const double qc = dot(u, u) - r0 * r0;
    double roots[2];
    int n = 0;
    if (std::abs(qa) < 1e-12) {
        if (std::abs(qb) < 1e-14 * scale)
            return 0;
        roots[n++] = -qc / qb;
    } else {
        const double disc = qb * qb - 4 * qa * qc;
        if (disc < 0)
            return 0;
        // The numerically stable pair of roots.
        const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
        roots[n++] = q / qa;
        if (q != 0)
            roots[n++] = qc / q;
    }
    int count = 0;
    std::sort(roots, roots + n);
    for (int i = 0; i < n; ++i) {
        const double r = roots[i];
        if (!(r > 0) || !std::isfinite(r))
            continue;
        TangentSphere s;
        s.radius = r;
        for (int a = 0; a < 3; ++a)
            s.centre[a] = c0[a] + u[a] + v[a] * r;
        if (count == 1 && s.radius == out[0].radius)
            continue;
        out[count++] = s;
    }
    return count;
}

double solid_angle(const Vec3& apex, const Vec3& pa, const Vec3& pb, const Vec3& pc) {
    const Vec3 a = sub(pa, apex), b = sub(pb, apex), c = sub(pc, apex);
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double num = std::abs(dot(a, cross(b, c)));
    const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    double omega = 2 * std::atan2(num, den);
    if (omega < 0)
        omega += 2 * pi;
    return omega;
}

double tetrahedron_void_volume(const std::array<Vec3, 4>& p, const std::array<double, 4>& r) {
    const double volume =
        std::abs(dot(sub(p[3], p[0]), cross(sub(p[1], p[0]), sub(p[2], p[0])))) / 6.0;
    double solid = 0;
    for (int i = 0; i < 4; ++i) {
        const double omega = solid_angle(p[i], p[(i + 1) % 4], p[(i + 2) % 4], p[(i + 3) % 4]);
        solid += r[i] * r[i] * r[i] * omega / 3.0;
    }
    return volume - solid;
}

double lens_volume(double r1, double r2, double d) {
    if (d >= r1 + r2)
        return 0;
    if (d <= std::abs(r1 - r2))
        return sphere_volume(std::min(r1, r2));
    const double s = r1 + r2 - d;
    return pi * s * s * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) / (12 * d);
}

} // namespace tomodem::packer
