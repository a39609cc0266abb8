// SPDX-License-Identifier: GPL-3.0-or-later
// Whether the gauges' elastic constants depend on the apparatus, against specimen size: on
// random packings of 1500, 4000 and 9000 spheres (radius ratio 3, the same mean size), E and ν
// from quasi-static uniaxial compressions between walls of stiffness factor 1 and 40 and between
// clamped layers, the exact static solution of the clamped network (model/linear_network), and
// K from hydrostatic ramps between walls of factor 1 and 40; then walls against clamped layers
// by gauge margin. The paper's specimen has 9113 spheres.
#include "calibrate/measure.hpp"
#include "dem/model/linear_network.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

Scene elastic_scene() {
    auto m = test::unbreakable_mortar();
    m.shear_normal_stiffness_ratio = 0.2;
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    Scene s = test::uniform_scene(m);
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.stop_axial_strain = 2e-4;
    s.output.history_interval = 50;
    return s;
}

struct Constants {
    double young = 0, poisson = 0, seconds = 0;
};

Constants measured(Scene s, const packing::Packing& pk, std::int64_t steps) {
    curves::LimitStateOptions fit;
    fit.fit_range = {0.3, 1.0, false};
    const auto m = calibrate::measure_uniaxial(std::move(s), pk, steps, fit);
    return {m.states.elastic->young_modulus_pa, m.states.elastic->poisson_ratio, m.wall_time_s};
}

/// K = dp/dε_v of the gauges over the upper half of a hydrostatic ramp to 20 MPa.
double bulk_modulus(Scene s, const packing::Packing& pk, std::int64_t steps) {
    s.loading.type = loading::LoadingType::hydrostatic;
    s.loading.confining_pressure = 20e6;
    curves::LimitStateOptions fit;
    fit.fit_range = {0.5, 0.95, false};
    return calibrate::measure_hydrostatic(std::move(s), pk, steps, fit)
        .states.elastic->bulk_modulus_pa;
}

} // namespace

int main() {
    std::printf("gauge E and nu against the apparatus and the specimen size (K_S/K_N 0.2, "
                "quasi-static uniaxial compression to 2e-4)\n\n");
    std::printf("%7s %9s %9s %9s %9s %8s %8s %8s %8s %9s %9s %9s %9s\n", "spheres", "E w1 GPa",
                "E w40 GPa", "E cl GPa", "E static", "nu w1", "nu w40", "nu cl", "nu stat",
                "dnu w/cl%", "dnu 1/40%", "K w1 GPa", "dK 1/40%");
    for (double n : {1500.0, 4000.0, 9000.0}) {
        const double scale = std::cbrt(n / 1500);
        const auto pk = test::random_packing(n, 0.010 * scale, 3);
        // A quasi-static run as long in wave transits whatever the size.
        const auto steps = static_cast<std::int64_t>(5000 * scale);
        Scene walls = elastic_scene();
        walls.specimen.wall_stiffness_factor = 1;
        Scene stiff = walls;
        stiff.specimen.wall_stiffness_factor = 40;
        Scene clamped = walls;
        clamped.loading.platens = loading::Platens::clamped;
        const auto w1 = measured(walls, pk, steps);
        const auto w40 = measured(stiff, pk, steps);
        const auto cl = measured(clamped, pk, steps);
        auto sim = prepare(clamped, pk);
        sim.engine->prepare();
        const auto exact = static_uniaxial_response(
            sim, model::linear_network(sim.engine->particles(), *sim.model));
        const double k1 = bulk_modulus(walls, pk, 2 * steps);
        const double k40 = bulk_modulus(stiff, pk, 2 * steps);
        std::printf(
            "%7zu %9.3f %9.3f %9.3f %9.3f %8.4f %8.4f %8.4f %8.4f %9.2f %9.2f %9.3f %9.2f\n",
            pk.size(), w1.young / 1e9, w40.young / 1e9, cl.young / 1e9, exact.young_modulus / 1e9,
            w1.poisson, w40.poisson, cl.poisson, exact.poisson_ratio,
            100 * (w1.poisson / cl.poisson - 1), 100 * (w40.poisson / w1.poisson - 1), k1 / 1e9,
            100 * (k40 / k1 - 1));
        std::fflush(stdout);
    }

    std::printf("\nwalls (factor 1) against clamped layers, by gauge margin (mean diameters)\n");
    std::printf("%7s %7s %8s %8s %9s %9s\n", "spheres", "margin", "nu w1", "nu cl", "dnu w/cl%",
                "gauges");
    for (double n : {4000.0, 9000.0}) {
        const double scale = std::cbrt(n / 1500);
        const auto pk = test::random_packing(n, 0.010 * scale, 3);
        const auto steps = static_cast<std::int64_t>(5000 * scale);
        for (double margin : {1.0, 2.0, 3.0, 4.0}) {
            Scene walls = elastic_scene();
            walls.loading.gauge_margin = margin;
            Scene clamped = walls;
            clamped.loading.platens = loading::Platens::clamped;
            const auto w = measured(walls, pk, steps);
            const auto c = measured(clamped, pk, steps);
            auto sim = prepare(walls, pk);
            std::printf("%7zu %7.1f %8.4f %8.4f %9.2f %9zu\n", pk.size(), margin, w.poisson,
                        c.poisson, 100 * (w.poisson / c.poisson - 1),
                        sim.protocol->cell().gauge_count());
            std::fflush(stdout);
        }
    }
    return 0;
}
