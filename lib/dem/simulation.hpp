// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// tomodem::dem — the discrete model of the paper (§3) and its loading tests. prepare() turns a
// Scene (scene.hpp) and a packing into a ready Simulation: spheres, cohesive links (eq. 1), the
// concrete interaction model, the engine and the loading protocol.
#include "dem/engine/engine.hpp"
#include "dem/loading/protocol.hpp"
#include "dem/model/cohesive_links.hpp"
#include "dem/model/concrete_model.hpp"
#include "dem/model/linear_network.hpp"
#include "dem/model/specimen.hpp"
#include "dem/scene.hpp"

#include <memory>

namespace tomodem::dem {

struct Simulation {
    model::Specimen specimen;
    model::CohesiveLinks links;
    std::unique_ptr<engine::Engine> engine;
    std::unique_ptr<loading::LoadingProtocol> protocol;
    const model::ConcreteModel* model = nullptr; // owned by the engine
};

Simulation prepare(const Scene& scene, const packing::Packing& packing);

struct ElasticConstants {
    double young_modulus = 0; // Pa
    double poisson_ratio = 0;
};

/// E and ν of the exact static response (model/linear_network.hpp) of `network` under a clamped
/// uniaxial compression of `sim`, which must be prepared with clamped platens: the axial force
/// of the high layer over the initial section, against the strain of the run's gauges. The
/// network is the simulation's (model::linear_network), perhaps with other spring stiffnesses.
ElasticConstants static_uniaxial_response(const Simulation& sim,
                                          const model::LinearNetwork& network);

} // namespace tomodem::dem
