// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/simulation.hpp"

namespace tomodem::dem {

Simulation prepare(const Scene& scene, const packing::Packing& packing) {
    Simulation s;
    s.specimen = model::build_specimen(packing, scene.parameters, scene.specimen);
    auto& p = s.specimen.particles;
    s.links = model::create_cohesive_links(p.position, p.radius, scene.cohesive_radius_factor);
    auto concrete = std::make_unique<model::ConcreteModel>(scene.parameters, p, s.links.pairs);
    s.model = concrete.get();

    engine::EngineOptions o;
    static_cast<engine::IntegrationSettings&>(o) = scene.numerics;
    o.verlet_skin = scene.numerics.verlet_skin * s.specimen.mean_radius;
    o.loading_axis = scene.loading.axis;
    // A sphere more than one specimen size away from it has been thrown out by an instability.
    const engine::Vec3 size = s.specimen.high - s.specimen.low;
    o.escape_low = s.specimen.low - size;
    o.escape_high = s.specimen.high + size;
    o.wall_law_by_phase = s.specimen.wall_law_by_phase;
    s.engine = std::make_unique<engine::Engine>(std::move(p), std::move(concrete), o);
    s.protocol = std::make_unique<loading::LoadingProtocol>(*s.engine, scene.loading,
                                                            s.specimen.mean_radius);
    return s;
}

ElasticConstants static_uniaxial_response(const Simulation& sim,
                                          const model::LinearNetwork& network) {
    const auto& p = sim.engine->particles();
    const int axis = sim.protocol->cell().axis();
    // Any shortening: the response is linear; this one keeps the solve well scaled.
    const double shortening = 1e-7 * sim.protocol->cell().initial_length(axis);
    const auto st = model::clamped_compression(network, p.clamp, axis, shortening);
    std::vector<engine::Vec3> displaced = p.initial_position;
    for (std::size_t i = 0; i < displaced.size(); ++i)
        displaced[i] += st.displacement[i];
    const auto e = sim.engine->gauges().strain(p.initial_position, displaced);
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const double area =
        sim.protocol->cell().initial_length(a) * sim.protocol->cell().initial_length(b);
    return {st.axial_force / area / -e(axis, axis), -0.5 * (e(a, a) + e(b, b)) / e(axis, axis)};
}

} // namespace tomodem::dem
