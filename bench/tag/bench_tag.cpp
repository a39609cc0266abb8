// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's Table 1 against the number of spheres: how close the assembly's phase fractions
// (Laguerre-cell weighted) come to the segmented cube's, for the centre and volume rules, on
// make-phantom scans (their ground truth stands in for the segmentation), with the cost of each
// step (tag_s: overlay and Laguerre cells). A 20 mm cube centred in a 128^3 phantom (0.25 mm
// voxels, 28.8 mm cylinder). Usage: bench_tag [--max-spheres N] (default 100000) [--phantoms K]
// (default 3).
#include "mesh/box_mesher.hpp"
#include "packer/jerier_packer.hpp"
#include "packer/sizing.hpp"
#include "phantom/phantom.hpp"
#include "tag/laguerre.hpp"
#include "tag/overlay.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace tomodem;
using volume::Phase;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char** argv) {
    double max_spheres = 1e5;
    int phantoms = 3;
    for (int i = 1; i + 1 < argc; ++i) {
        if (std::string(argv[i]) == "--max-spheres")
            max_spheres = std::stod(argv[i + 1]);
        if (std::string(argv[i]) == "--phantoms")
            phantoms = std::stoi(argv[i + 1]);
    }
    std::vector<tag::Labels> scans;
    for (int k = 0; k < phantoms; ++k) {
        phantom::PhantomOptions o;
        o.seed = 2026 + static_cast<std::uint64_t>(k); // 2026: the bundled sample
        scans.push_back(phantom::make_phantom(o).labels);
    }
    std::printf(
        "Phase fractions of the assembly (Laguerre cells) minus those of the segmented cube, "
        "absolute %%, worst of %d phantoms; target 0.5\n",
        phantoms);
    std::printf("%8s %8s %9s %8s %8s %8s %8s %10s %10s %8s %8s\n", "target", "spheres", "rule",
                "mortar", "aggreg", "pore", "worst", "pores_cube", "surviving", "pack_s", "tag_s");
    for (double target : {1000.0, 3000.0, 9449.0, 30000.0, 100000.0}) {
        if (target > max_spheres)
            continue;
        mesh::BoxMeshOptions mo;
        mo.box = {{0, 0, 0}, {0.02, 0.02, 0.02}};
        mo.target_edge_m = packer::mean_edge_for_count(mo.box, target, 4);
        const auto mesh = mesh::mesh_box(mo).mesh;
        packer::PackerOptions po;
        po.radius = packer::radius_range_from_ratio(mesh::measure_quality(mesh).edge_mean_m, 4);
        auto t0 = std::chrono::steady_clock::now();
        const auto fit = packer::pack_to_count(mesh, po, target);
        const double pack_s = seconds_since(t0);
        const auto& p = fit.result.packing;
        for (tag::Rule rule : {tag::Rule::centre, tag::Rule::volume, tag::Rule::balanced}) {
            double worst[4] = {0, 0, 0, 0}, tag_s = 0;
            double pores = 0, surviving = 0;
            for (const auto& labels : scans) {
                t0 = std::chrono::steady_clock::now();
                tag::TagOptions options;
                options.rule = rule;
                const auto t = tag::tag_packing(p, labels, options);
                tag_s += seconds_since(t0) / static_cast<double>(scans.size());
                const auto& cells = t.cells;
                double by_phase[4] = {0, 0, 0, 0}, total = 0;
                for (std::size_t i = 0; i < p.size(); ++i) {
                    by_phase[t.phase[i]] += cells.volume_m3[i];
                    total += cells.volume_m3[i];
                }
                const auto cube = tag::voxel_fractions(labels, t.tagged.box);
                const double f[4] = {0, cube.mortar, cube.aggregate, cube.pore};
                for (int ph = 1; ph <= 3; ++ph) {
                    const double d = 100 * std::abs(by_phase[ph] / total - f[ph]);
                    worst[ph] = std::max(worst[ph], d);
                    worst[0] = std::max(worst[0], d);
                }
                std::vector<char> hit(static_cast<std::size_t>(t.pores.count), 0);
                for (std::size_t i = 0; i < p.size(); ++i)
                    if (t.phase[i] == Phase::pore && t.pore_id[i] >= 0)
                        hit[static_cast<std::size_t>(t.pore_id[i])] = 1;
                pores += t.pores.count / static_cast<double>(scans.size());
                surviving += static_cast<double>(std::count(hit.begin(), hit.end(), 1)) /
                             static_cast<double>(scans.size());
            }
            std::printf("%8.0f %8zu %9s %8.2f %8.2f %8.2f %8.2f %10.1f %10.1f %8.2f %8.3f\n",
                        target, p.size(),
                        rule == tag::Rule::centre   ? "centre"
                        : rule == tag::Rule::volume ? "volume"
                                                    : "balanced",
                        worst[1], worst[2], worst[3], worst[0], pores, surviving, pack_s, tag_s);
        }
    }
    return 0;
}
