// SPDX-License-Identifier: GPL-3.0-or-later
// How the approximations of dem-run trade accuracy against cost, on a uniaxial compression test
// that breaks links (500 spheres): the time-step safety factor, the strain rate (quasi-static
// error) and the numerical damping. For each: CPU time, steps, peak stress and its deviation
// from the most careful run, and the energy-balance error. Then the safety factor on a stiff
// case (a random packing, K_N3 = 100 K_N, hydrostatic to 1 GPa): the worst energy-balance error
// and the links it breaks, which measure the stable range that the scene keys allow. And density
// scaling against the strain rate on a random packing.
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <omp.h>
#include <time.h>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Scene base() {
    Scene s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.axial_strain_rate = 2.0;
    s.loading.stop_axial_strain = 0.006;
    s.loading.stop_post_peak_fraction = 0.7;
    s.loading.post_peak_min_strain = 5e-4;
    return s;
}

struct Result {
    double cpu = 0, peak = 0, balance = 0;
    std::int64_t steps = 0;
};

Result run(const Scene& s, const packing::Packing& pk) {
    auto sim = prepare(s, pk);
    const double t0 = cpu_seconds();
    loading::HistoryRecord last;
    loading::RunCallbacks cb;
    cb.history = [&](const loading::HistoryRecord& h) { last = h; };
    const auto sum = sim.protocol->run(s.output, cb);
    Result r;
    r.cpu = cpu_seconds() - t0;
    r.steps = sum.steps;
    r.peak = sum.peak_stress;
    const double out = last.elastic + last.kinetic + last.damping + last.friction + last.fracture +
                       last.compaction;
    r.balance = (last.boundary_work - out) / last.boundary_work;
    return r;
}

void table(const char* title, const char* parameter, const std::vector<double>& values,
           const std::function<void(Scene&, double)>& set, const packing::Packing& pk) {
    std::printf("== %s\n%12s %10s %10s %12s %14s %14s\n", title, parameter, "CPU s", "steps",
                "peak MPa", "peak dev. %", "energy err. %");
    std::vector<Result> rs;
    for (double v : values) {
        Scene s = base();
        set(s, v);
        rs.push_back(run(s, pk));
    }
    if (rs.empty())
        return;
    const double reference = rs[0].peak; // the first value is the most careful
    for (std::size_t i = 0; i < values.size(); ++i)
        std::printf("%12g %10.2f %10lld %12.3f %14.3f %14.3f\n", values[i], rs[i].cpu,
                    static_cast<long long>(rs[i].steps), 1e-6 * rs[i].peak,
                    100 * (rs[i].peak - reference) / reference, 100 * rs[i].balance);
    std::printf("\n");
}

void stiff_table(const packing::Packing& pk) {
    auto m = test::illustrative_mortar();
    m.consolidation_strain = 0.02;
    m.consolidation_stiffness_ratio = 100;
    std::printf(
        "== stiff case: %zu spheres (random packing), K_N3 = 100 K_N, hydrostatic to 1 GPa\n"
        "%12s %10s %10s %16s %14s\n",
        pk.size(), "s", "CPU s", "steps", "energy err. max %", "links broken");
    for (double safety : {0.4, 0.6, 0.8, 0.9, 0.95, 1.0}) {
        Scene s = test::uniform_scene(m);
        s.loading.type = loading::LoadingType::hydrostatic;
        s.loading.confining_pressure = 1e9;
        s.loading.max_hold_fraction = 0.2;
        s.numerics.time_step_safety = 0.4;
        auto probe = prepare(s, pk);
        probe.engine->prepare();
        s.loading.pressure_rate = 1e9 / (20000 * probe.engine->time_step());
        s.numerics.time_step_safety = safety;
        auto sim = prepare(s, pk);
        const double t0 = cpu_seconds();
        const auto sum = sim.protocol->run(s.output, {});
        std::printf(
            "%12g %10.2f %10lld %16.3g %14lld\n", safety, cpu_seconds() - t0,
            static_cast<long long>(sum.steps), 100 * sum.guards.energy_balance_error,
            static_cast<long long>(sum.last.links_broken_tension + sum.last.links_broken_shear));
    }
    std::printf("\n");
}

// Density scaling against the strain rate, the two ways to spend fewer steps on a quasi-static
// test, on a packing whose radius ratio (3) lets the smallest spheres set the step.
void density_table(const packing::Packing& pk) {
    std::printf("== density scaling: %zu spheres (random packing, radius ratio 3); deviations "
                "against the first row\n%12s %10s %10s %10s %12s %14s %14s\n",
                pk.size(), "scaling", "rate 1/s", "CPU s", "steps", "peak MPa", "peak dev. %",
                "energy err. %");
    double reference = 0;
    for (const auto& [scaled, rate] : std::vector<std::pair<bool, double>>{
             {false, 0.5}, {false, 1}, {false, 2}, {true, 0.5}, {true, 1}, {true, 2}}) {
        Scene s = base();
        s.numerics.density_scaling = scaled;
        s.loading.axial_strain_rate = rate;
        const auto r = run(s, pk);
        if (reference == 0)
            reference = r.peak;
        std::printf("%12s %10g %10.2f %10lld %12.3f %14.3f %14.3f\n", scaled ? "on" : "off", rate,
                    r.cpu, static_cast<long long>(r.steps), 1e-6 * r.peak,
                    100 * (r.peak - reference) / reference, 100 * r.balance);
    }
    std::printf("\n");
}

} // namespace

int main() {
    omp_set_num_threads(1);
    const auto pk = test::jittered_fcc(5, 1e-3, 0.2, 0.25, 3);
    std::printf("uniaxial compression, %zu spheres, illustrative mortar; deviations against the "
                "first row\n\n",
                pk.size());
    table(
        "time-step safety factor (dt = s √2 min √(m/K))", "s", {0.1, 0.2, 0.4, 0.6, 0.8, 1.0},
        [](Scene& s, double v) { s.numerics.time_step_safety = v; }, pk);
    table(
        "axial strain rate (quasi-static error)", "rate 1/s", {0.25, 0.5, 1, 2, 4, 8, 16},
        [](Scene& s, double v) { s.loading.axial_strain_rate = v; }, pk);
    table(
        "Cundall damping", "lambda_d", {0.1, 0.2, 0.3, 0.4, 0.6},
        [](Scene& s, double v) { s.numerics.damping = v; }, pk);
    density_table(test::random_packing(1500, 0.010, 3));
    stiff_table(test::random_packing(600, 0.010, 3));
}
