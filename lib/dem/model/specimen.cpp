// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/model/specimen.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tomodem::dem::model {

namespace {

/// Interleaves the bits of three 21-bit cell coordinates (Morton order).
std::uint64_t morton(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
    auto spread = [](std::uint64_t v) {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    };
    return spread(x) | spread(y) << 1 | spread(z) << 2;
}

} // namespace

Specimen build_specimen(const packing::Packing& pk, const ModelParameters& params,
                        const SpecimenOptions& o) {
    const std::size_t n = pk.size();
    if (n < 2)
        throw InputError("the packing has fewer than two spheres");
    Specimen s;
    double solid_volume = 0, radius_sum = 0;
    engine::Vec3 lo = engine::Vec3::Constant(INFINITY), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
        const engine::Vec3 x(pk.position[i][0], pk.position[i][1], pk.position[i][2]);
        lo = lo.cwiseMin(x - engine::Vec3::Constant(pk.radius[i]));
        hi = hi.cwiseMax(x + engine::Vec3::Constant(pk.radius[i]));
        solid_volume += sphere_volume(pk.radius[i]);
        radius_sum += pk.radius[i];
    }
    s.low = lo;
    s.high = hi;
    s.mean_radius = radius_sum / static_cast<double>(n);
    const double box_volume = std::max(pk.box.volume(), (hi - lo).prod());
    s.solid_fraction = solid_volume / box_volume;

    // Morton order of cells about one sphere wide.
    const double cell = 2 * s.mean_radius;
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::array<std::uint64_t, 3> c;
        for (int a = 0; a < 3; ++a)
            c[static_cast<std::size_t>(a)] = static_cast<std::uint64_t>(
                std::max(0.0, (pk.position[i][static_cast<std::size_t>(a)] - lo[a]) / cell));
        key[i] = morton(c[0], c[1], c[2]);
    }
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });

    auto& p = s.particles;
    p.position.resize(n);
    p.velocity.assign(n, engine::Vec3::Zero());
    p.radius.resize(n);
    p.mass.resize(n);
    p.inverse_mass.resize(n);
    p.inverse_inertia.resize(n);
    p.wall_stiffness.resize(n);
    p.damping_work.assign(n, 0.0);
    p.phase.resize(n);
    p.aggregate_id.resize(n);
    p.id.resize(n);
    p.clamp.assign(n, engine::free_motion);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = order[k];
        const double r = pk.radius[i];
        const std::uint8_t phase = pk.phase[i];
        p.position[k] = {pk.position[i][0], pk.position[i][1], pk.position[i][2]};
        p.radius[k] = r;
        p.phase[k] = phase;
        p.aggregate_id[k] = pk.aggregate_id.empty() ? -1 : pk.aggregate_id[i];
        p.id[k] = pk.id[i];
        const double density = o.density[phase] / s.solid_fraction;
        const double m = density * sphere_volume(r);
        p.mass[k] = m;
        p.inverse_mass[k] = 1.0 / m;
        p.inverse_inertia[k] = 1.0 / (0.4 * m * r * r);
        const auto& mat = own_material(params, phase);
        p.wall_stiffness[k] =
            o.wall_stiffness_factor.value_or(1.0) * mat.micro_young_modulus * pi * r;
    }
    p.initial_position = p.position;
    // Walls stiffen only where a material consolidates; otherwise one linear law serves all.
    std::vector<laws::WallContactLaw> by_phase;
    bool stiffens = false;
    for (std::uint8_t phase = 0; phase <= Phase::pore; ++phase) {
        const auto& m = own_material(params, phase);
        by_phase.push_back({m.consolidation_stiffness_ratio, m.consolidation_strain});
        stiffens = stiffens || by_phase.back().stiffens();
    }
    if (stiffens)
        s.wall_law_by_phase = std::move(by_phase);
    return s;
}

} // namespace tomodem::dem::model
