// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Rigid frictionless planar walls normal to the axes (docs/model.md, "Loading"). A sphere touching
// wall w (axis a, side s = −1 low or +1 high, position P) overlaps it by R − s (P − x_a) and is
// pushed back by k_w · overlap, where k_w is the sphere's wall stiffness. The engine computes
// contacts and moves walls at the velocity the loading sets; servo control lives in loading/.
#include <array>

namespace tomodem::dem::engine {

struct Wall {
    bool active = false;
    int axis = 0;
    int side = 1;         // −1: the wall bounds the low face, +1: the high face
    double position = 0;  // m
    double velocity = 0;  // m/s, set by the loading before each step
    double force = 0;     // compressive force the spheres exert on the wall at this step, N
    double stiffness = 0; // sum of k_w over the spheres touching it, N/m (servo gain)
    double energy = 0;    // elastic energy of its contacts, J
};

/// Walls indexed 2·axis + (side > 0): x−, x+, y−, y+, z−, z+.
using WallSet = std::array<Wall, 6>;

inline int wall_index(int axis, int side) {
    return 2 * axis + (side > 0 ? 1 : 0);
}

} // namespace tomodem::dem::engine
