// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The rigid spheres as a structure of arrays: one flat array per quantity, indexed by sphere.
// Angular velocities exist only when some law transmits a shear force (rotations are left out
// otherwise).
#include <Eigen/Core>
#include <Eigen/Geometry> // cross products
#include <cstdint>
#include <vector>

namespace tomodem::dem::engine {

using Vec3 = Eigen::Vector3d;

/// Loops shorter than this run on one thread: below it, waking threads costs more than it saves.
inline constexpr std::size_t min_parallel_items = 2048;

/// How a sphere moves: free, or clamped to the platen on the low or high face of the loading axis
/// (the axial velocity is imposed; see loading/cell.hpp).
enum Clamp : std::uint8_t { free_motion = 0, clamped_low = 1, clamped_high = 2 };

struct Particles {
    std::vector<Vec3> position;          // m
    std::vector<Vec3> velocity;          // m/s, at the half step
    std::vector<Vec3> angular_velocity;  // rad/s, at the half step (empty without rotations)
    std::vector<Vec3> initial_position;  // m
    std::vector<double> radius;          // m
    std::vector<double> mass;            // kg
    std::vector<double> inverse_mass;    // 1/kg
    std::vector<double> inverse_inertia; // 1/(kg m²), I = 2/5 m R²
    std::vector<double> wall_stiffness;  // N/m, stiffness of a contact with a wall
    std::vector<double> damping_work;    // J dissipated by numerical damping, cumulative
    std::vector<std::uint8_t> phase;     // packing phase code
    std::vector<std::int32_t> aggregate_id;
    std::vector<std::int64_t> id;    // packing ids
    std::vector<std::uint8_t> clamp; // Clamp

    std::size_t size() const { return radius.size(); }
    bool has_rotations() const { return !angular_velocity.empty(); }
};

} // namespace tomodem::dem::engine
