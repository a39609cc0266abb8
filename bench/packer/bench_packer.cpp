// SPDX-License-Identifier: GPL-3.0-or-later
// Cost and quality of mesh-cube and pack-spheres (plain tables on stdout):
//   1. packing speed (spheres per second) on one core and on all cores for 10k, 100k and 1M
//      spheres, with the peak memory of each pack-spheres run and the growth of the cost with
//      the count (baseline: the 10k run of the same thread count);
//   2. accuracy against cost of void filling: solid fraction after each pass;
//   3. solid fraction, coordination and isotropy against the radius ratio;
//   4. mesh-cube: time and quality against size, with and without Lloyd smoothing.
// Usage: bench_packer [--max-spheres N] (default 1000000).
#include "mesh/box_mesher.hpp"
#include "mesh/mesh_file.hpp"
#include "packer/jerier_packer.hpp"
#include "packer/packing_stats.hpp"
#include "packer/sizing.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

struct ProcessRun {
    int exit_code = -1;
    double wall_s = 0, cpu_s = 0, peak_mb = 0;
};

/// Runs an executable with its stdout and stderr discarded; rusage gives CPU time and peak RSS.
/// `passive` sets OMP_WAIT_POLICY=passive: idle threads sleep instead of spinning, which matters
/// on a machine shared with other jobs.
ProcessRun run_process(const std::vector<std::string>& args, bool passive) {
    std::fflush(stdout); // or the child would print our buffered lines again
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        std::freopen("/dev/null", "w", stderr);
        if (passive)
            setenv("OMP_WAIT_POLICY", "passive", 1);
        std::vector<char*> argv;
        for (const auto& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    ProcessRun r;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    r.peak_mb = static_cast<double>(ru.ru_maxrss) / 1024.0; // KiB on Linux
    return r;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

mesh::TetMesh cube_mesh_for(double spheres, double ratio, double* seconds = nullptr,
                            bool smooth = true) {
    mesh::BoxMeshOptions o;
    o.box = {{0, 0, 0}, {0.02, 0.02, 0.02}};
    o.target_edge_m = packer::mean_edge_for_count(o.box, spheres, ratio);
    o.smooth = smooth;
    const auto t0 = std::chrono::steady_clock::now();
    auto m = mesh::mesh_box(o).mesh;
    if (seconds)
        *seconds = seconds_since(t0);
    return m;
}

} // namespace

int main(int argc, char** argv) {
    double max_spheres = 1e6;
    for (int i = 1; i + 1 < argc; ++i)
        if (std::string(argv[i]) == "--max-spheres")
            max_spheres = std::stod(argv[i + 1]);
    const fs::path dir =
        fs::temp_directory_path() / fmt::format("tomodem-bench-packer-{}", getpid());
    fs::create_directories(dir);
    const std::string pack = std::string(TOMODEM_BIN_DIR) + "/pack-spheres";
    const int cores = omp_get_num_procs();

    std::printf(
        "1. pack-spheres speed, 20 mm cube, radius ratio 4 (%d cores; wall times on a shared "
        "machine, CPU time beside)\n",
        cores);
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    std::printf("   load average of the machine at the start: %.2f\n", load[0]);
    std::printf("%10s %9s %7s %8s %9s %9s %10s %9s %8s %11s\n", "target", "spheres", "threads",
                "wait", "pack_s", "cpu_s", "spheres/s", "peak_MB", "speedup", "cost_slope");
    nlohmann::json report_100k;
    // Spheres and seconds of the 10k run, per setting.
    std::vector<std::array<double, 2>> baseline(3, {0, 0});
    for (double target : {1e4, 1e5, 1e6}) {
        if (target > max_spheres)
            continue;
        double mesh_s = 0;
        const auto m = cube_mesh_for(target, 4, &mesh_s);
        const auto mesh_path = dir / "mesh.h5";
        mesh::write_mesh(mesh_path, m, "{}");
        double single = 0;
        for (int k = 0; k < 3; ++k) {
            const int threads = k == 0 ? 1 : cores;
            const bool passive = k == 2;
            const auto report = dir / "r.json";
            const auto run =
                run_process({pack, "-q", "-m", mesh_path.string(), "-o", (dir / "p.h5").string(),
                             "--threads", std::to_string(threads), "--report", report.string()},
                            passive);
            if (run.exit_code != 0) {
                std::printf("pack-spheres failed (exit %d)\n", run.exit_code);
                return 1;
            }
            std::ifstream in(report);
            const auto j = nlohmann::json::parse(in);
            const double n = j["spheres"].get<double>(), s = j["seconds"].get<double>();
            if (k == 0)
                single = s;
            // Cost growth against the 10k run: time ~ count^slope.
            std::string slope = "-";
            if (baseline[k][0] > 0)
                slope = fmt::format("{:.3f}",
                                    std::log(s / baseline[k][1]) / std::log(n / baseline[k][0]));
            else
                baseline[k] = {n, s};
            std::printf("%10.0f %9.0f %7d %8s %9.2f %9.2f %10.0f %9.0f %8.2f %11s\n", target, n,
                        threads, passive ? "passive" : "default", s, run.cpu_s, n / s, run.peak_mb,
                        single / s, slope.c_str());
            if (target == 1e5 && k == 0)
                report_100k = j;
        }
        std::printf("%10s mesh-cube: %zu tetrahedra in %.2f s\n", "", m.tetrahedra.size(), mesh_s);
    }

    if (!report_100k.is_null()) {
        std::printf(
            "\n2. Accuracy against cost of the stages (100k spheres, 1 thread): solid fraction "
            "after each stage\n");
        std::printf("%-18s %9s %10s %10s %8s\n", "stage", "spheres", "cum_time_s", "solid_frac",
                    "added");
        double t = 0;
        for (const auto& s : report_100k["stages"]) {
            t += s["seconds"].get<double>();
            std::printf("%-18s %9zu %10.2f %10.4f %8zu\n", s["stage"].get<std::string>().c_str(),
                        s["total"].get<std::size_t>(), t, s["solid_fraction"].get<double>(),
                        s["added"].get<std::size_t>());
        }
    }

    std::printf("\n3. Against the radius ratio (same 10k-sphere mesh, mean radius = edge / 8, 1 "
                "thread)\n");
    std::printf("%6s %9s %10s %10s %12s %10s %10s %8s\n", "ratio", "spheres", "solid_box",
                "solid_core", "coordination", "fabric_dev", "cubic_idx", "time_s");
    {
        const auto m = cube_mesh_for(1e4, 4);
        const double edge = mesh::measure_quality(m).edge_mean_m;
        for (double ratio : {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0}) {
            packer::PackerOptions o;
            o.radius = packer::radius_range_from_ratio(edge, ratio);
            o.threads = 1;
            const auto t0 = std::chrono::steady_clock::now();
            const auto r = packer::pack_jerier(m, o);
            const double s = seconds_since(t0);
            const auto st = packer::measure_packing(r.packing);
            std::printf("%6.1f %9zu %10.4f %10.4f %12.2f %10.4f %10.4f %8.2f\n", ratio, st.spheres,
                        st.solid_fraction, st.solid_fraction_core, st.mean_coordination,
                        st.fabric_anisotropy, st.cubic_anisotropy, s);
        }
    }

    std::printf("\n4. mesh-cube: cost and quality (20 mm cube)\n");
    std::printf("%9s %7s %9s %9s %10s %10s %8s %8s\n", "spheres", "smooth", "tets", "time_s",
                "edge_err", "min_dih", "mean_dih", "slivers");
    for (double target : {1e4, 1e5}) {
        for (bool smooth : {false, true}) {
            double s = 0;
            const auto m = cube_mesh_for(target, 4, &s, smooth);
            const auto q = mesh::measure_quality(m);
            const double wanted = packer::mean_edge_for_count(m.box, target, 4);
            std::printf("%9.0f %7s %9zu %9.2f %9.1f%% %10.2f %8.2f %8zu\n", target,
                        smooth ? "yes" : "no", q.tetrahedra, s, 100 * (q.edge_mean_m / wanted - 1),
                        q.dihedral_min_deg, q.dihedral_mean_deg, q.slivers);
        }
    }
    fs::remove_all(dir);
    return 0;
}
