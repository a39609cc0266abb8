// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Kinematics of a sphere pair over one step, shared by every law: normal, contact point arms,
// relative tangential displacement at the contact point, and the rotation that carries a shear
// force into the current tangent plane (docs/model.md, "Shear law"). Positions are at step n,
// velocities and spins at n − ½, so x_n − v dt is the previous position.
// The arms a + b = D put the contact point on the centre line and conserve angular momentum.
// The tangential displacement uses the mid-step normal, which makes a rigid rotation of the pair
// produce no shear (to third order in the rotation per step), and the rotations are exactly
// norm-preserving (Rodrigues for the swing, Cayley for the twist). These run once per
// interaction and step: written for few divisions and square roots, and always inlined.
#include "dem/engine/particles.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace tomodem::dem::engine {

#define TOMODEM_HOT [[gnu::always_inline]] inline

struct PairGeometry {
    Vec3 branch;             // x_b − x_a, m
    Vec3 normal;             // unit, from a to b
    double distance;         // D, m
    double inverse_distance; // 1/D, 1/m
};

TOMODEM_HOT PairGeometry pair_geometry(const Vec3& xa, const Vec3& xb) {
    const Vec3 d = xb - xa;
    const double d2 = d.squaredNorm();
    const double inv = 1.0 / std::sqrt(d2);
    return {d, d * inv, d2 * inv, inv};
}

/// 1/√(1 + x): the series below |x| = 1e-6 (exact to rounding), the division otherwise. Per-step
/// changes of a pair's geometry are far smaller, so the square root is rarely taken.
TOMODEM_HOT double inverse_sqrt_one_plus(double x) {
    return std::abs(x) < 1e-6 ? 1 - x * (0.5 - 0.375 * x) : 1.0 / std::sqrt(1 + x);
}

/// The shear kinematics of `shear_lanes` interactions at once, one array per component (SoA), so
/// that the compiler runs them as vector instructions; the laws then run per interaction on the
/// results. Every lane runs the same instructions, so an interaction's result does not depend
/// on which lanes it shares a block with (nor on the thread count), and a padded lane is
/// computed and ignored.
inline constexpr int shear_lanes = 8;

/// The per-sphere arrays the kinematics read, as flat doubles (three per Vec3): positions,
/// velocities, spins and radii.
struct ShearSources {
    const double *x, *v, *w, *radius;
};

struct alignas(64) ShearLanes {
    // Inputs: the lanes' spheres a and b and their shear forces of the previous step (three
    // doubles a lane), read in place from the interaction arrays. The kinematics load the
    // spheres' values straight into vector registers: copying them into lanes first cost a store
    // per value, the gather's bottleneck.
    const std::int32_t *a, *b;
    const double* shear_force;
    // Outputs: 1 / (R_a + R_b), the geometry at step n, the relative tangential displacement of
    // b with respect to a at the contact point (m), and the previous shear force carried into
    // the current tangent plane (N).
    double inv_radius_sum[shear_lanes];
    double branch[3][shear_lanes], normal[3][shear_lanes], distance[shear_lanes];
    double displacement[3][shear_lanes], rotated[3][shear_lanes];
};

/// The kinematics of every lane of `l`: the normal, the arms, the tangential displacement at the
/// contact point from the mid-step normal, and the shear force carried from the previous tangent
/// plane into the current one (the swing previous → current normal, then the twist by the mean
/// spin about the normal).
inline void shear_kinematics(ShearLanes& l, const ShearSources& s, double dt) {
#pragma omp simd
    for (int j = 0; j < shear_lanes; ++j) {
        const std::ptrdiff_t a = 3 * std::ptrdiff_t{l.a[j]}, b = 3 * std::ptrdiff_t{l.b[j]};
        const double d0 = s.x[b] - s.x[a], d1 = s.x[b + 1] - s.x[a + 1],
                     d2 = s.x[b + 2] - s.x[a + 2];
        const double dd = d0 * d0 + d1 * d1 + d2 * d2;
        const double inv = 1.0 / std::sqrt(dd);
        const double n0 = d0 * inv, n1 = d1 * inv, n2 = d2 * inv, D = dd * inv;
        const double dv0 = s.v[b] - s.v[a], dv1 = s.v[b + 1] - s.v[a + 1],
                     dv2 = s.v[b + 2] - s.v[a + 2];
        const double p0 = d0 - dv0 * dt, p1 = d1 - dv1 * dt, p2 = d2 - dv2 * dt;
        // |dp|² = D² (1 + x).
        const double x = (p0 * p0 + p1 * p1 + p2 * p2) * inv * inv - 1;
        const double sp = inv * inverse_sqrt_one_plus(x);
        const double q0 = p0 * sp, q1 = p1 * sp, q2 = p2 * sp; // previous normal
        const double c = q0 * n0 + q1 * n1 + q2 * n2;
        // |previous + normal|² = 2 + 2c = 4 (1 − (1 − c)/2).
        const double sm = 0.5 * inverse_sqrt_one_plus(-0.5 * (1 - c));
        const double m0 = (q0 + n0) * sm, m1 = (q1 + n1) * sm, m2 = (q2 + n2) * sm;
        const double ra = s.radius[l.a[j]], inv_radius_sum = 1.0 / (ra + s.radius[l.b[j]]);
        const double wa0 = s.w[a], wa1 = s.w[a + 1], wa2 = s.w[a + 2];
        const double wb0 = s.w[b], wb1 = s.w[b + 1], wb2 = s.w[b + 2];
        const double arm_a = D * ra * inv_radius_sum, arm_b = D - arm_a;
        const double s0 = arm_a * wa0 + arm_b * wb0;
        const double s1 = arm_a * wa1 + arm_b * wb1;
        const double s2 = arm_a * wa2 + arm_b * wb2;
        const double v0 = dv0 - (s1 * m2 - s2 * m1), v1 = dv1 - (s2 * m0 - s0 * m2),
                     v2 = dv2 - (s0 * m1 - s1 * m0);
        const double vm = v0 * m0 + v1 * m1 + v2 * m2;
        double u0 = (v0 - vm * m0) * dt, u1 = (v1 - vm * m1) * dt, u2 = (v2 - vm * m2) * dt;
        const double un = u0 * n0 + u1 * n1 + u2 * n2;
        u0 -= un * n0;
        u1 -= un * n1;
        u2 -= un * n2;

        const double f0 = l.shear_force[3 * j], f1 = l.shear_force[3 * j + 1],
                     f2 = l.shear_force[3 * j + 2];
        const double a0 = q1 * n2 - q2 * n1, a1 = q2 * n0 - q0 * n2, a2 = q0 * n1 - q1 * n0;
        // 1/(1 + c) with c = cos θ close to 1: the series is exact to rounding for θ < 0.02 rad.
        const double e = 1.0 - c;
        const double ipc = e < 2e-4 ? 0.5 * (1 + e * (0.5 + 0.25 * e)) : 1.0 / (1.0 + c);
        const double af = (a0 * f0 + a1 * f1 + a2 * f2) * ipc;
        double g0 = c * f0 + (a1 * f2 - a2 * f1) + a0 * af;
        double g1 = c * f1 + (a2 * f0 - a0 * f2) + a1 * af;
        double g2 = c * f2 + (a0 * f1 - a1 * f0) + a2 * af;
        // The twist, Cayley: t is half the twist angle.
        const double t = 0.25 * ((wa0 + wb0) * m0 + (wa1 + wb1) * m1 + (wa2 + wb2) * m2) * dt;
        const double t2 = t * t;
        const double it = t2 < 1e-6 ? 1 - t2 * (1 - t2) : 1.0 / (1 + t2);
        const double h0 = ((1 - t2) * g0 + 2 * t * (n1 * g2 - n2 * g1)) * it;
        const double h1 = ((1 - t2) * g1 + 2 * t * (n2 * g0 - n0 * g2)) * it;
        const double h2 = ((1 - t2) * g2 + 2 * t * (n0 * g1 - n1 * g0)) * it;
        const double hn = h0 * n0 + h1 * n1 + h2 * n2;

        l.inv_radius_sum[j] = inv_radius_sum;
        l.branch[0][j] = d0;
        l.branch[1][j] = d1;
        l.branch[2][j] = d2;
        l.normal[0][j] = n0;
        l.normal[1][j] = n1;
        l.normal[2][j] = n2;
        l.distance[j] = D;
        l.displacement[0][j] = u0;
        l.displacement[1][j] = u1;
        l.displacement[2][j] = u2;
        l.rotated[0][j] = h0 - hn * n0;
        l.rotated[1][j] = h1 - hn * n1;
        l.rotated[2][j] = h2 - hn * n2;
    }
}

#undef TOMODEM_HOT

} // namespace tomodem::dem::engine
