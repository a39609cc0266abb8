#pragma once
// tomodem::dem — the discrete model of the paper (§3) and its loading tests. A Scene says what
// to run (materials, loading, numerics, output); prepare() turns it and a packing into a ready
// Simulation: spheres, cohesive links (eq. 1), the concrete interaction model, the engine and the
// loading test.
#include "dem/engine/engine.hpp"
#include "dem/loading/loading_test.hpp"
#include "dem/model/cohesive_links.hpp"
#include "dem/model/concrete_model.hpp"
#include "dem/model/specimen.hpp"

#include <memory>
#include <optional>
#include <string>

namespace tomodem::dem {

struct Numerics {
    double damping = 0.3;
    double time_step_safety = 0.4;
    std::optional<double> forced_time_step; // s
    int time_step_interval = 10;
    double verlet_skin = 0.3; // mean radii
    int threads = 0;          // 0: OpenMP default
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

struct Simulation {
    model::Specimen specimen;
    model::CohesiveLinks links;
    std::unique_ptr<engine::Engine> engine;
    std::unique_ptr<loading::LoadingTest> test;
    const model::ConcreteModel* model = nullptr; // owned by the engine
};

Simulation prepare(const Scene& scene, const packing::Packing& packing);

} // namespace tomodem::dem
