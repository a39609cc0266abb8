// SPDX-License-Identifier: GPL-3.0-or-later
// How calibrate's accuracy trades against its cost, on a 3000-sphere random packing: for each
// step, the loading rate of its runs (steps per ramp, steps per unit strain) against the wall
// time and the error of the material it finds, measured by reference runs at a slower rate
// than any calibration used (elastic: 20000 steps to 2e-4; strengths: 3e7 steps per strain).
#include "calibrate/elastic.hpp"
#include "calibrate/measure.hpp"
#include "calibrate/strength.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <cstdio>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

Scene mortar_scene() {
    auto m = test::illustrative_mortar();
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    return test::uniform_scene(m);
}

/// The peak of a uniaxial run of `s` at `steps_per_strain`, as the calibration measures it.
double reference_peak(Scene s, const packing::Packing& pk, loading::LoadingType type, double strain,
                      double steps_per_strain) {
    s.loading.type = type;
    if (type == loading::LoadingType::uniaxial_tension)
        s.loading.platens = loading::Platens::clamped;
    s.loading.stop_axial_strain = strain;
    s.loading.stop_post_peak_fraction = 0.9;
    const auto m = calibrate::measure_uniaxial(
        s, pk, static_cast<std::int64_t>(steps_per_strain * strain), curves::LimitStateOptions{});
    return std::abs(m.states.limit.sigma_a);
}

} // namespace

int main() {
    const auto pk = test::random_packing(3000, 0.012, 3);
    const Scene scene = mortar_scene();
    std::printf("calibrate on %zu spheres (random packing, radius ratio 3), 2 threads\n\n",
                pk.size());

    std::printf("step 1, targets E 30 GPa, nu 0.20; reference: a run of 20000 steps to 2e-4\n");
    std::printf("%10s %8s %6s %12s %10s %10s %10s\n", "run steps", "wall s", "runs", "E_micro GPa",
                "K_S/K_N", "E err %", "nu err");
    for (std::int64_t steps : {1000, 5000}) {
        calibrate::ElasticTargets t;
        t.young_modulus = 30e9;
        t.poisson_ratio = 0.2;
        t.run_steps = steps;
        const auto c = calibrate::calibrate_elastic(scene, pk, t);
        Scene s = calibrate::homogeneous(
            scene,
            calibrate::elastic_material(scene.parameters.pair[model::mortar_mortar], c.result));
        s.loading.type = loading::LoadingType::uniaxial_compression;
        s.loading.stop_axial_strain = 2e-4;
        curves::LimitStateOptions fit;
        fit.fit_range = {0.3, 1.0, false};
        const auto ref = calibrate::measure_uniaxial(s, pk, 20000, fit);
        std::printf("%10lld %8.1f %6zu %12.4f %10.5f %+10.2f %+10.4f\n",
                    static_cast<long long>(steps), c.wall_time_s, c.runs,
                    c.result.micro_young_modulus / 1e9, c.result.shear_normal_stiffness_ratio,
                    100 * (ref.states.elastic->young_modulus_pa / t.young_modulus - 1),
                    ref.states.elastic->poisson_ratio - t.poisson_ratio);
    }

    std::printf("\nstep 2, targets sigma_c 25 MPa, sigma_t 5 MPa (tolerance 2 %%); reference: runs "
                "at 3e7 steps per strain\n");
    std::printf("%14s %8s %6s %8s %8s %12s %12s\n", "steps/strain", "wall s", "pairs", "T MPa",
                "C0 MPa", "sig_c err %", "sig_t err %");
    const double young = 25e9;
    for (double rate : {1e6, 3e6, 1e7}) {
        calibrate::StrengthTargets t;
        t.compressive_strength = 25e6;
        t.tensile_strength = 5e6;
        t.steps_per_strain = rate;
        try {
            const auto c = calibrate::calibrate_strength(scene, pk, young, t);
            auto m = scene.parameters.pair[model::mortar_mortar];
            m.tensile_strength = c.tensile_link_strength;
            m.cohesion = c.cohesion;
            const Scene s = calibrate::homogeneous(scene, m);
            const double sc = reference_peak(s, pk, loading::LoadingType::uniaxial_compression,
                                             3 * 25e6 / young, 3e7);
            const double st =
                reference_peak(s, pk, loading::LoadingType::uniaxial_tension, 3 * 5e6 / young, 3e7);
            std::printf("%14.3g %8.1f %6zu %8.4f %8.4f %+12.2f %+12.2f\n", rate, c.wall_time_s,
                        c.evaluations.size(), c.tensile_link_strength / 1e6, c.cohesion / 1e6,
                        100 * (sc / 25e6 - 1), 100 * (st / 5e6 - 1));
        } catch (const std::exception& e) {
            std::printf("%14.3g  failed: %s\n", rate, e.what());
        }
    }
    return 0;
}
