// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the engine knows of interactions: which two spheres, and the force and moment the force
// pass wrote. Laws and their state live in the interaction model (model/), which owns this list
// and keeps its own arrays parallel to it.
#include "dem/engine/particles.hpp"

#include <cstdint>
#include <vector>

namespace tomodem::dem::engine {

struct InteractionList {
    std::vector<std::int32_t> first, second; // sphere indices, first < second, sorted
    std::vector<Vec3> force; // on `second`, from `first` (first receives −force), N
    // (D / (R_first + R_second)) n × F_s: the torque on sphere s is −R_s · moment, N·m/m.
    std::vector<Vec3> moment;
    // A couple on `second` (first receives −couple), N·m: rolling resistance. Empty when no
    // interaction can carry one.
    std::vector<Vec3> couple;

    std::size_t size() const { return first.size(); }
};

} // namespace tomodem::dem::engine
