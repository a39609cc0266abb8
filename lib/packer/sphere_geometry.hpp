// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Small geometric kernels of the Jerier packer, pure functions on doubles:
//   the sphere tangent to four constraints (spheres it touches from outside, or box planes it
//   touches from inside), solid angles and the void volume of a tetrahedron of sphere centres,
//   and the volume of the lens shared by two spheres.
#include "core/vec3.hpp"

#include <array>
#include <optional>

namespace tomodem::packer {

/// A constraint for the tangent sphere: a sphere (centre, radius) touched from outside, or a
/// plane n.x = offset (n a unit normal pointing into the packed region) touched from inside.
struct Constraint {
    bool is_plane = false;
    Vec3 point{0, 0, 0}; // sphere centre, or plane normal
    double value = 0;    // sphere radius, or plane offset
    static Constraint sphere(const Vec3& c, double r) { return {false, c, r}; }
    static Constraint plane(const Vec3& n, double offset) { return {true, n, offset}; }
};

struct TangentSphere {
    Vec3 centre{0, 0, 0};
    double radius = 0;
};

/// The (at most two) spheres of positive radius tangent to four constraints, smallest radius
/// first. Jerier et al. 2009, eq. (1)-(4): subtracting the sphere equations
/// |x - c_i|^2 = (r + r_i)^2 pairwise (and writing each plane as n.x - r = offset) leaves a 3x3
/// linear system for x(r); substituted into one sphere equation it gives a quadratic in r.
/// At least one constraint must be a sphere. Returns the number of solutions written.
int tangent_spheres(const std::array<Constraint, 4>& constraints,
                    std::array<TangentSphere, 2>& solutions);

/// Solid angle (steradians) subtended at `apex` by the triangle (a, b, c): the formula of
/// Van Oosterom and Strackee (1983), tan(omega/2) = |det| / (abc + (a.b)c + (a.c)b + (b.c)a).
double solid_angle(const Vec3& apex, const Vec3& a, const Vec3& b, const Vec3& c);

/// Volume of the tetrahedron of four centres not covered by the four sphere sectors inside it
/// (sum of r_i^3 omega_i / 3); negative when the sectors overflow a small tetrahedron.
double tetrahedron_void_volume(const std::array<Vec3, 4>& centres, const std::array<double, 4>& r);

/// Volume shared by two spheres of radii r1, r2 whose centres are d apart.
double lens_volume(double r1, double r2, double d);

} // namespace tomodem::packer
