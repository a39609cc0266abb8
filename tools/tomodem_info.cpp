// SPDX-License-Identifier: GPL-3.0-or-later
// tomodem-info: what a tomodem file holds (scan, VDB volume, packing), in a few lines.
#include "cli/tool.hpp"
#include "core/constants.hpp"
#include "core/phase.hpp"
#include "core/text.hpp"
#include "h5/file.hpp"
#include "packing/packing.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <hdf5.h>
#include <iostream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

void describe_packing(const std::string& path, cli::Run& run) {
    const auto p = packing::read_packing(path);
    double solid = 0;
    std::size_t spheres_of[Phase::aggregate + 1] = {};
    for (std::size_t i = 0; i < p.size(); ++i) {
        solid += sphere_volume(p.radius[i]);
        ++spheres_of[p.phase[i]];
    }
    std::cout << fmt::format("{}: tomodem packing, {} spheres\n", path, p.size());
    if (p.size() > 0) {
        const auto [rmin, rmax] = std::minmax_element(p.radius.begin(), p.radius.end());
        std::cout << fmt::format("  radius {:.4g} .. {:.4g} m (ratio {:.3g})\n", *rmin, *rmax,
                                 *rmax / *rmin);
    }
    std::cout << fmt::format("  box [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m\n",
                             p.box.min[0], p.box.max[0], p.box.min[1], p.box.max[1], p.box.min[2],
                             p.box.max[2])
              << fmt::format("  sphere volume / box volume {:.4f}\n", solid / p.box.volume())
              << fmt::format("  phases: {} untagged, {} mortar, {} aggregate\n",
                             spheres_of[Phase::background], spheres_of[Phase::mortar],
                             spheres_of[Phase::aggregate]);
    run.report()["kind"] = "packing";
    run.report()["spheres"] = p.size();
}

void describe_vdb(const std::string& path, cli::Run& run) {
    const auto grids = volume::list_vdb_grids(path);
    std::cout << fmt::format("{}: VDB file, {} grid(s)\n", path, grids.size());
    for (const auto& g : grids) {
        std::cout << fmt::format("  {} ({})", g.name, g.type);
        for (const auto& [k, v] : g.metadata.numbers)
            std::cout << fmt::format(" {}={:.6g}", k, v);
        std::cout << '\n';
        run.report()["grids"].push_back({{"name", g.name}, {"type", g.type}});
    }
    run.report()["kind"] = "vdb";
}

void describe_scan(const std::string& path, cli::Run& run) {
    volume::ScanReadOptions options;
    options.require_voxel_size = false;
    const auto scan = volume::read_scan(path, options);
    const auto& g = scan.gray;
    const auto [lo, hi] = std::minmax_element(g.values.begin(), g.values.end());
    std::cout << fmt::format("{}: {} scan, {}x{}x{} voxels, {}-bit ({}), gray {} .. {}\n", path,
                             scan.format, g.dims.nx, g.dims.ny, g.dims.nz, scan.bit_depth,
                             scan.element_type, *lo, *hi)
              << (scan.voxel_size_known
                      ? fmt::format("  voxel size {:.6g} x {:.6g} x {:.6g} m\n", g.voxel_size_m[0],
                                    g.voxel_size_m[1], g.voxel_size_m[2])
                      : std::string("  voxel size unknown (pass --voxel-size to the tools)\n"));
    run.report()["kind"] = "scan";
    run.report()["dims"] = {g.dims.nx, g.dims.ny, g.dims.nz};
}

} // namespace

int main(int argc, char** argv) {
    cli::Tool tool("tomodem-info", "Describe a scan, a VDB volume or a packing file.");
    std::string input;
    tool.app().add_option("input", input, "Scan, .vdb or packing .h5")->required();
    return tool.run(argc, argv, [&](cli::Run& run) {
        run.add_input(input);
        const std::string ext = to_lower(fs::path(input).extension().string());
        if (ext == ".vdb") {
            describe_vdb(input, run);
        } else if (fs::is_regular_file(input) && H5Fis_hdf5(input.c_str()) > 0) {
            describe_packing(input, run);
        } else {
            describe_scan(input, run);
        }
    });
}
