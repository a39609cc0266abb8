#pragma once
// Kinematics of a sphere pair over one step, shared by every law: normal, contact point arms,
// relative tangential displacement at the contact point, and the rotation that carries a shear
// force into the current tangent plane (physics.md §4, pitfall 6). Positions are at step n,
// velocities and spins at n − ½, so x_n − v dt is the previous position.
// The arms a + b = D put the contact point on the centre line and conserve angular momentum.
// The tangential displacement uses the mid-step normal, which makes a rigid rotation of the pair
// produce no shear (to third order in the rotation per step), and the rotations are exactly
// norm-preserving (Rodrigues for the swing, Cayley for the twist).
#include "dem/engine/particles.hpp"

#include <cmath>

namespace tomodem::dem::engine {

struct PairGeometry {
    Vec3 normal;     // unit, from a to b
    double distance; // D, m
};

inline PairGeometry pair_geometry(const Vec3& xa, const Vec3& xb) {
    const Vec3 d = xb - xa;
    const double D = d.norm();
    return {d / D, D};
}

struct ShearKinematics {
    Vec3 previous_normal;
    Vec3 mid_normal;
    Vec3 displacement; // relative tangential displacement of b with respect to a, m
};

/// ω may be null (no rotations).
inline ShearKinematics shear_kinematics(const PairGeometry& g, double ra, double rb, const Vec3& va,
                                        const Vec3& vb, const Vec3* wa, const Vec3* wb, double dt) {
    const Vec3 dv = vb - va;
    const Vec3 previous = (g.normal * g.distance - dv * dt).normalized();
    const Vec3 mid = (previous + g.normal).normalized();
    Vec3 v = dv;
    if (wa) {
        const double arm_a = g.distance * ra / (ra + rb), arm_b = g.distance - arm_a;
        v -= (arm_a * *wa + arm_b * *wb).cross(mid);
    }
    Vec3 du = (v - v.dot(mid) * mid) * dt;
    du -= du.dot(g.normal) * g.normal;
    return {previous, mid, du};
}

/// Carries a shear force from the previous tangent plane into the current one: the swing
/// previous → current normal, then the twist by the mean spin about the normal.
inline Vec3 rotate_shear_force(const Vec3& fs, const Vec3& previous, const Vec3& normal,
                               const Vec3& mid, const Vec3* wa, const Vec3* wb, double dt) {
    const Vec3 axis = previous.cross(normal);
    const double c = previous.dot(normal);
    Vec3 f = c * fs + axis.cross(fs) + axis * (axis.dot(fs) / (1.0 + c));
    if (wa) {
        const double t = 0.25 * (*wa + *wb).dot(mid) * dt; // half the twist angle
        f = ((1 - t * t) * f + 2 * t * normal.cross(f)) / (1 + t * t);
    }
    return f - f.dot(normal) * normal;
}

} // namespace tomodem::dem::engine
