// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What dem-run simulates, as read from a scene file (docs/scene.md): the packing, the materials,
// the loading and its stop rules, the numerics and the output. The defaults written here are the
// only ones: the scene parser, docs/scene.md (io/scene_keys.hpp) and the pipelines use them.
#include "dem/engine/engine.hpp"
#include "dem/loading/protocol.hpp"
#include "dem/model/parameters.hpp"
#include "dem/model/specimen.hpp"

#include <optional>
#include <string>

namespace tomodem::dem {

struct Numerics : engine::IntegrationSettings {
    double verlet_skin = 0.3; // mean radii
    std::int64_t threads = 0; // 0: OpenMP default
};

struct Scene {
    std::string packing_file;
    model::ModelParameters parameters;
    std::optional<double> cohesive_radius_factor; // unset: "auto" (12 links per sphere)
    model::SpecimenOptions specimen;
    Numerics numerics;
    loading::LoadingSpec loading;
    loading::OutputSpec output;
};

} // namespace tomodem::dem
