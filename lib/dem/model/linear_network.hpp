// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The exact static response of the cohesive-link network in its linear elastic range, the
// oracle the dynamic runs are checked against (and a fast elastic estimate for calibration):
// every link is a normal spring K_N and a shear spring K_S acting at the contact point (arms
// D R_a/(R_a + R_b) and D R_b/(R_a + R_b), as in the engine's kinematics), the spheres are rigid
// with three translations and three rotations, and the system K u = f is solved directly
// (Eigen's sparse Cholesky), with no dynamics, damping or time step.
#include "dem/engine/particles.hpp"
#include "dem/model/concrete_model.hpp"

#include <cstdint>
#include <vector>

namespace tomodem::dem::model {

struct LinearNetwork {
    std::vector<engine::Vec3> position; // m
    std::vector<double> radius;         // m
    std::vector<engine::Pair> pairs;    // linked spheres
    std::vector<double> kn, ks;         // N/m, per pair
};

/// The intact links of a model (its current tangent K_N and K_S) at the spheres' positions.
LinearNetwork linear_network(const engine::Particles& p, const ConcreteModel& model);

/// Uniaxial compression between clamped layers, as dem-run's clamped platens: the spheres
/// marked engine::clamped_low stay put along `axis`, those marked clamped_high move by
/// −shortening along it; both are free across it and in rotation, every other sphere is free.
struct StaticResponse {
    std::vector<engine::Vec3> displacement, rotation; // m, rad
    double axial_force = 0; // the compressive force the high layer carries, N
};

/// Throws InputError if a layer is empty.
StaticResponse clamped_compression(const LinearNetwork& network,
                                   const std::vector<std::uint8_t>& clamp, int axis,
                                   double shortening);

} // namespace tomodem::dem::model
