// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The 3-vector of positions, sizes and normals shared by the mesh, packer and tag modules, and
// the few operations on it they need. The dem module keeps Eigen::Vector3d (dem/engine): its
// integrator needs Eigen's arithmetic and fixed-size vectorisation, which std::array lacks.
#include <array>
#include <cmath>

namespace tomodem {

using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline double dot(const Vec3& a, const Vec3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) {
    return std::sqrt(dot(a, a));
}
inline double distance(const Vec3& a, const Vec3& b) {
    return norm(sub(a, b));
}

} // namespace tomodem
