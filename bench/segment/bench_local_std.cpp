// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of the cubic standard-deviation filter (voxels per second, one core and all cores),
// beside the naive per-voxel window loop, in the same run. Usage: bench_local_std [size]
#include "segment/local_std.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <omp.h>
#include <random>

using namespace tomodem;

namespace {

volume::Volume<std::uint16_t> random_scan(std::int64_t n) {
    volume::Volume<std::uint16_t> v({n, n, n}, {2.5e-4, 2.5e-4, 2.5e-4});
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> level(0, 65535);
    for (auto& x : v.values)
        x = static_cast<std::uint16_t>(level(rng));
    return v;
}

volume::Volume<std::uint8_t> random_mask(const volume::Dims& d) {
    volume::Volume<std::uint8_t> m(d, {1, 1, 1});
    std::mt19937 rng(8);
    for (auto& x : m.values)
        x = (rng() % 10) != 0; // 90 % support, as in a specimen with its pores removed
    return m;
}

struct Timing {
    double wall_s, cpu_s;
};

/// Best of `repeats` runs. CPU time (of all threads) says what the code costs on a machine
/// shared with other jobs, where wall time mostly says how busy the machine was.
Timing best_time(const std::function<void()>& f, int repeats) {
    Timing best{1e300, 1e300};
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        f();
        best.cpu_s = std::min(best.cpu_s, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
        best.wall_s =
            std::min(best.wall_s,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

} // namespace

int main(int argc, char** argv) {
    const std::int64_t n = argc > 1 ? std::atoll(argv[1]) : 256;
    const std::int64_t naive_n = std::max<std::int64_t>(16, n / 4);
    const int cores = omp_get_num_procs();
    const auto scan = random_scan(n), small = random_scan(naive_n);
    const auto mask = random_mask(scan.dims), small_mask = random_mask(small.dims);
    std::printf("# local standard deviation: fast = separable running sums (exact integers), "
                "naive = loop over every window voxel\n");
    std::printf("# fast on %lld^3 voxels (output volume reused), naive on %lld^3; rates in "
                "million voxels per second of wall time and per CPU-second\n",
                static_cast<long long>(n), static_cast<long long>(naive_n));
    std::printf("%-7s %-8s %-8s %12s %14s %14s %12s %10s\n", "window", "support", "threads",
                "fast Mvox/s", "fast Mvox/s/core", "fast Mvox/cpu-s", "naive Mvox/s", "speed-up");
    volume::Volume<float> out;
    for (int side : {3, 5, 9, 15, 31}) {
        const auto w = segment::BoxWindow::cubic(side / 2);
        for (bool masked : {false, true})
            for (int threads : {1, cores}) {
                omp_set_num_threads(threads);
                const auto* m = masked ? &mask : nullptr;
                const auto* sm = masked ? &small_mask : nullptr;
                segment::local_std(scan, w, m, out); // allocates and first touches the output
                const Timing fast = best_time([&] { segment::local_std(scan, w, m, out); }, 3);
                const double voxels = static_cast<double>(scan.size());
                const double fast_rate = voxels / fast.wall_s / 1e6;
                // The naive loop costs side^3 per voxel: only the smaller windows are timed.
                double naive_rate = 0;
                if (side <= 15)
                    naive_rate =
                        static_cast<double>(small.size()) /
                        best_time([&] { segment::local_std_naive(small, w, sm); }, 1).wall_s / 1e6;
                std::printf("%-7d %-8s %-8d %12.1f %14.1f %14.1f ", side, masked ? "mask" : "all",
                            threads, fast_rate, fast_rate / threads, voxels / fast.cpu_s / 1e6);
                if (naive_rate > 0)
                    std::printf("%12.2f %9.0fx\n", naive_rate, fast_rate / naive_rate);
                else
                    std::printf("%12s %10s\n", "-", "-");
            }
    }
}
