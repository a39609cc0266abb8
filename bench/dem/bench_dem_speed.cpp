// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of the discrete model: interaction updates per second (interactions × steps ÷ wall
// seconds) on a 10,000-sphere packing with about 12 links per sphere, on one and two threads,
// against YADE's concrete model (Law2_ScGeom_CpmPhys_Cpm) run in the same process on the same
// packing and links (yade_cpm_speed.py, when `yade` is on PATH), interleaved and repeated; what
// leaving out unneeded machinery saves (purely elastic scene against the full one); peak
// memory per sphere; and the cost per step from 10k to 200k spheres (to 1M with --max-spheres).
//   bench_dem_speed [--steps N] [--repeats N] [--max-spheres N] [--packing FILE.h5]
//                   [--skip-peer] [--only-peer]
// --packing replaces the 10,000-sphere jittered lattice of the first two tables (e.g. by a
// pack-spheres specimen); the scaling table always uses jittered lattices.
#include "core/constants.hpp"
#include "dem/simulation.hpp"
#include "packing/text_packing.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <omp.h>
#include <optional>
#include <string>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>
#include <vector>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

using Clock = std::chrono::steady_clock;

/// Unbreakable, no compaction; `shear` keeps the shear springs (and so the rotations).
model::InteractionMaterial elastic_material(bool shear) {
    model::InteractionMaterial m;
    m.micro_young_modulus = 18e9;
    m.shear_normal_stiffness_ratio = shear ? 0.2 : 0.0;
    return m;
}

Scene scene_for(const model::InteractionMaterial& m) {
    Scene s = test::uniform_scene(m);
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.axial_strain_rate = 20; // fast: the benchmark measures cost, not a test
    s.loading.stop_axial_strain = 0.4;
    return s;
}

double resident_mb() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0)
            return std::stod(line.substr(6)) / 1024.0;
    return 0;
}

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timing {
    double seconds_per_step = 0;
    double updates_per_second = 0;
    double updates_per_cpu_second = 0; // all threads' CPU time: immune to other load
    double cpu_seconds_per_step = 0;
    std::size_t interactions = 0;
    double resident_mb_per_kilo_sphere = 0;
};

/// Runs `steps` steps after a warm-up through the loading driver's step loop.
Timing time_steps(const Scene& s, const packing::Packing& pk, int steps, int threads) {
    omp_set_num_threads(threads);
    const double before = resident_mb();
    auto sim = prepare(s, pk);
    sim.engine->prepare();
    for (int i = 0; i < 20; ++i)
        sim.engine->step(false);
    Timing t;
    t.resident_mb_per_kilo_sphere = (resident_mb() - before) / (pk.size() / 1000.0);
    Scene timed = s;
    timed.loading.max_steps = sim.engine->steps() + steps;
    loading::LoadingProtocol test(*sim.engine, timed.loading, sim.specimen.mean_radius);
    const auto start = Clock::now();
    const double cpu_start = cpu_seconds();
    test.run(timed.output, {});
    t.seconds_per_step = std::chrono::duration<double>(Clock::now() - start).count() / steps;
    t.cpu_seconds_per_step = (cpu_seconds() - cpu_start) / steps;
    t.interactions = sim.engine->model().list().size();
    t.updates_per_second = static_cast<double>(t.interactions) / t.seconds_per_step;
    t.updates_per_cpu_second = static_cast<double>(t.interactions) / t.cpu_seconds_per_step;
    return t;
}

bool yade_on_path() {
    return std::system("command -v yade >/dev/null 2>&1") == 0;
}

struct PeerTiming {
    double updates_per_second = 0;
    long interactions = 0;
};

/// YADE CPM's interaction updates per second on `threads` threads (yade -j), on the packing
/// exported to `text` with links of interaction radius `lambda`; nothing if the run failed.
std::optional<PeerTiming> yade_updates_per_second(const std::filesystem::path& text, double lambda,
                                                  const model::InteractionMaterial& m, int steps,
                                                  int threads) {
    char numbers[512];
    std::snprintf(numbers, sizeof numbers, "%.17g %d 20 %.17g %.17g %.17g %.17g %.17g", lambda,
                  steps, m.micro_young_modulus, m.shear_normal_stiffness_ratio, m.tensile_strength,
                  1 + m.softening, m.link_friction_angle * 180 / pi);
    const std::string command = "OMP_NUM_THREADS=" + std::to_string(threads) + " yade -j " +
                                std::to_string(threads) + " -n -x '" + TOMODEM_YADE_SCRIPT + "' '" +
                                text.string() + "' " + numbers + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return std::nullopt;
    std::optional<PeerTiming> result;
    char line[4096];
    while (std::fgets(line, sizeof line, pipe)) {
        const char* rate = std::strstr(line, "updates_per_second=");
        const char* count = std::strstr(line, "interactions=");
        if (std::strncmp(line, "yade_cpm ", 9) == 0 && rate && count)
            result = PeerTiming{std::atof(rate + std::strlen("updates_per_second=")),
                                std::atol(count + std::strlen("interactions="))};
    }
    if (pclose(pipe) != 0)
        return std::nullopt;
    return result;
}

packing::Packing packing_of(std::size_t spheres) {
    const int cells = static_cast<int>(std::lround(std::cbrt(spheres / 4.0)));
    return test::jittered_fcc(cells, 1e-3, 0.2, 0.25, 7);
}

} // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0); // each table row as it is measured
    int steps = 300, repeats = 3;
    std::size_t max_spheres = 200000;
    std::string packing_file;
    bool peer = true, only_peer = false;
    constexpr const char* usage_text =
        "usage: bench_dem_speed [--steps N] [--repeats N] [--max-spheres N] [--packing FILE.h5] "
        "[--skip-peer] [--only-peer]\n";
    for (int i = 1; i < argc; ++i) {
        const bool valued = i + 1 < argc;
        if (!std::strcmp(argv[i], "--skip-peer")) {
            peer = false;
        } else if (!std::strcmp(argv[i], "--only-peer")) {
            only_peer = true;
        } else if (valued && !std::strcmp(argv[i], "--steps")) {
            steps = std::atoi(argv[++i]);
        } else if (valued && !std::strcmp(argv[i], "--repeats")) {
            repeats = std::max(1, std::atoi(argv[++i]));
        } else if (valued && !std::strcmp(argv[i], "--max-spheres")) {
            max_spheres = static_cast<std::size_t>(std::atoll(argv[++i]));
        } else if (valued && !std::strcmp(argv[i], "--packing")) {
            packing_file = argv[++i];
        } else {
            // --help, a typo or a missing value: say how, rather than run for minutes.
            std::fputs(usage_text, std::strcmp(argv[i], "--help") ? stderr : stdout);
            return std::strcmp(argv[i], "--help") ? 2 : 0;
        }
    }
    const auto pk = packing_file.empty() ? packing_of(10000) : packing::read_packing(packing_file);
    const auto mortar = test::illustrative_mortar();
    const auto full = scene_for(mortar);
    double lambda = 1;
    {
        auto sim = prepare(full, pk);
        lambda = sim.links.cohesive_radius_factor;
        std::printf(
            "packing: %s, %zu spheres, %zu cohesive links (%.2f per sphere, factor %.4f)\n\n",
            packing_file.empty() ? "jittered FCC lattice" : packing_file.c_str(), pk.size(),
            sim.links.pairs.size(), sim.links.links_per_sphere, lambda);
    }

    // The peer: YADE's CPM on the same spheres and the same link radius, timed the same way
    // (interactions × steps ÷ wall seconds after 20 warm-up steps), interleaved with ours so
    // that both see the same load on a shared machine.
    const bool yade = peer && yade_on_path();
    const auto text = std::filesystem::temp_directory_path() /
                      ("bench_dem_speed_" + std::to_string(getpid()) + ".txt");
    if (yade) {
        packing::TextExportOptions eo;
        eo.format = packing::TextFormat::yade;
        packing::write_text_packing(text, pk, "{}", eo);
    }
    std::printf("== interaction updates per second, full model (links, contacts, shear, "
                "compaction, breakage), uniaxial compression, %d steps, %d repeats\n",
                steps, repeats);
    std::printf("%6s %8s %14s %14s %14s %10s %10s %16s %8s %8s\n", "repeat", "threads", "updates/s",
                "YADE CPM", "s/step", "vs YADE", "speed-up", "updates/CPU-s", "inter.", "YADE's");
    std::vector<double> ratio[2], ours[2], theirs[2], scaling;
    for (int r = 0; r < repeats; ++r) {
        double one = 0;
        for (int threads : {1, 2}) {
            const auto th = static_cast<std::size_t>(threads - 1);
            const auto t = time_steps(full, pk, steps, threads);
            if (threads == 1)
                one = t.updates_per_second;
            else
                scaling.push_back(t.updates_per_second / one);
            ours[th].push_back(t.updates_per_second);
            const auto y =
                yade ? yade_updates_per_second(text, lambda, mortar, steps, threads) : std::nullopt;
            if (y) {
                theirs[th].push_back(y->updates_per_second);
                ratio[th].push_back(t.updates_per_second / y->updates_per_second);
                std::printf("%6d %8d %14.3e %14.3e %14.3e %9.2fx %9.2fx %16.3e %8zu %8ld\n", r + 1,
                            threads, t.updates_per_second, y->updates_per_second,
                            t.seconds_per_step, ratio[th].back(), t.updates_per_second / one,
                            t.updates_per_cpu_second, t.interactions, y->interactions);
            } else {
                std::printf("%6d %8d %14.3e %14s %14.3e %10s %9.2fx %16.3e %8zu %8s\n", r + 1,
                            threads, t.updates_per_second, "-", t.seconds_per_step, "-",
                            t.updates_per_second / one, t.updates_per_cpu_second, t.interactions,
                            "-");
            }
        }
        if (only_peer && r + 1 == repeats)
            break;
    }
    if (yade)
        std::filesystem::remove(text);
    const auto summary = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return std::array<double, 3>{v.front(), v[v.size() / 2], v.back()};
    };
    for (std::size_t th = 0; th < 2; ++th) {
        const auto o = summary(ours[th]);
        std::printf("%zu thread%s: ours %.3e (%.3e-%.3e)", th + 1, th ? "s" : " ", o[1], o[0],
                    o[2]);
        if (ratio[th].size() == ours[th].size()) {
            const auto y = summary(theirs[th]);
            const auto q = summary(ratio[th]);
            std::printf(", YADE CPM %.3e (%.3e-%.3e), ratio %.2fx (%.2f-%.2f)\n", y[1], y[0], y[2],
                        q[1], q[0], q[2]);
        } else {
            std::printf(", ratio to YADE not measured (%s)\n", !peer  ? "--skip-peer"
                                                               : yade ? "the yade run failed"
                                                                      : "yade is not on PATH");
        }
    }
    const auto sc = summary(scaling);
    std::printf("two threads against one: %.2fx (%.2f-%.2f); medians (min-max) over %d repeats.\n"
                "(target: 10x YADE CPM on 1 and 2 threads, 1.85x on two threads. Wall-clock "
                "figures on a shared machine:\n compare the ratios, measured interleaved in this "
                "run, and updates/CPU-s, which other processes do not change.)\n\n",
                sc[1], sc[0], sc[2], repeats);
    if (only_peer)
        return 0;

    std::printf("== leave out what the scene does not need (1 thread, same packing)\n");
    std::printf("%-44s %12s %14s %10s %14s\n", "scene", "s/step", "updates/s", "vs full",
                "CPU vs full");
    const auto reference = time_steps(full, pk, steps, 1);
    struct Variant {
        const char* name;
        Scene scene;
    };
    const Variant variants[] = {
        {"full (shear, rotations, breakage, compaction)", full},
        {"elastic links with shear (rotations)", scene_for(elastic_material(true))},
        {"elastic normal springs only (no rotations)", scene_for(elastic_material(false))},
    };
    for (const auto& v : variants) {
        const auto t = &v == variants ? reference : time_steps(v.scene, pk, steps, 1);
        std::printf("%-44s %12.3e %14.3e %9.2fx %13.2fx\n", v.name, t.seconds_per_step,
                    t.updates_per_second, reference.seconds_per_step / t.seconds_per_step,
                    reference.cpu_seconds_per_step / t.cpu_seconds_per_step);
    }
    std::printf("\n");

    std::printf("== cost per step against the number of spheres (full model, 1 thread)\n");
    std::printf("%10s %12s %12s %14s %16s %14s\n", "spheres", "interactions", "CPU s/step",
                "ns/sphere/step", "vs smallest", "RSS KB/sphere");
    double first = 0;
    for (std::size_t n : {10000, 25000, 50000, 100000, 200000, 500000, 1000000}) {
        if (n > max_spheres)
            break;
        const auto p = packing_of(n);
        const auto t = time_steps(full, p, std::max(20, steps * 10000 / static_cast<int>(n)), 1);
        const double per = 1e9 * t.cpu_seconds_per_step / static_cast<double>(p.size());
        if (first == 0)
            first = per;
        std::printf("%10zu %12zu %12.3e %14.1f %15.2fx %14.2f\n", p.size(), t.interactions,
                    t.cpu_seconds_per_step, per, per / first, t.resident_mb_per_kilo_sphere);
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("\npeak resident memory of this process: %.1f MB\n", usage.ru_maxrss / 1024.0);
}
