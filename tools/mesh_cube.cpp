// SPDX-License-Identifier: GPL-3.0-or-later
// mesh-cube: a quality tetrahedral mesh of the specimen cube (or box), the scaffold of the
// Jerier packing (paper section 2.2).
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "mesh/box_mesher.hpp"
#include "mesh/mesh_file.hpp"
#include "packer/sizing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <optional>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool("mesh-cube",
                   "Mesh a cube or box with quality tetrahedra (CGAL Mesh_3, the 12 edges "
                   "protected), for pack-spheres. The box spans [0, L] on each axis, in metres.");
    std::string output, vtu;
    double edge = 0.02;
    std::vector<double> box_size;
    double mean_edge = 0;
    double spheres = 0;
    double ratio = 4;
    double sliver_angle = 10;
    bool no_smooth = false;
    auto& app = tool.app();
    app.add_option("-o,--output", output, "Mesh file to write (.h5)")->required();
    app.add_option("--cube", edge, "Cube edge length, m")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--box", box_size, "Box edge lengths along x y z, m (instead of --cube)")
        ->expected(3)
        ->check(cli::positive());
    auto* by_edge = app.add_option("--edge-length", mean_edge, "Target mean tetrahedron edge, m")
                        ->check(cli::positive());
    app.add_option("--spheres", spheres,
                   "Target number of spheres pack-spheres will put in the box at --radius-ratio "
                   "(default 9449, the paper's specimen)")
        ->excludes(by_edge)
        ->check(cli::positive());
    app.add_option("--radius-ratio", ratio, "rmax / rmin the packing will use (with --spheres)")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--vtu", vtu, "Also write the mesh for ParaView (.vtu)");
    app.add_option("--sliver-angle", sliver_angle,
                   "A tetrahedron with a dihedral angle below this is counted as a sliver, deg")
        ->capture_default_str();
    app.add_flag("--no-smooth", no_smooth, "Skip Lloyd smoothing (faster, less regular)");

    return tool.run(argc, argv, [&](cli::Run& run) {
        mesh::BoxMeshOptions o;
        const std::array<double, 3> size =
            box_size.empty() ? std::array<double, 3>{edge, edge, edge}
                             : std::array<double, 3>{box_size[0], box_size[1], box_size[2]};
        for (double s : size)
            if (!(s > 0) || !std::isfinite(s))
                throw InputError(fmt::format("box edge lengths must be positive, got {} m", s));
        o.box.max = size;
        o.smooth = !no_smooth;
        if (!(sliver_angle > 0 && sliver_angle < 70.5))
            throw InputError("--sliver-angle must lie in (0, 70.5) degrees");
        if (mean_edge > 0) {
            o.target_edge_m = mean_edge;
        } else {
            if (spheres == 0)
                spheres = 9449;
            if (!(spheres >= 10))
                throw InputError("--spheres must be at least 10");
            o.target_edge_m = packer::mean_edge_for_count(o.box, spheres, ratio);
            const double extent_min = *std::min_element(size.begin(), size.end());
            if (o.target_edge_m > extent_min)
                throw InputError(fmt::format(
                    "--spheres {} is too few for this box: the mesh edge would be {:.3g} m, "
                    "longer than the box ({:.3g} m); ask for at least {:.0f} spheres",
                    spheres, o.target_edge_m, extent_min,
                    std::ceil(packer::expected_sphere_count(o.box, extent_min, ratio))));
        }
        cli::AtomicOutput out(output);
        std::optional<cli::AtomicOutput> vtu_out;
        if (!vtu.empty())
            vtu_out.emplace(vtu);

        const auto t0 = std::chrono::steady_clock::now();
        auto result = mesh::mesh_box(o, [&](int pass, double mean) {
            run.info(fmt::format("pass {}: mean edge {:.4g} m (target {:.4g} m)", pass, mean,
                                 o.target_edge_m));
        });
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto q = mesh::measure_quality(result.mesh, sliver_angle);
        const std::string prov = run.provenance().to_json_string();
        mesh::write_mesh(out.temp_path(), result.mesh, prov);
        if (vtu_out)
            mesh::write_mesh_vtu(vtu_out->temp_path(), result.mesh, prov);
        out.commit();
        if (vtu_out)
            vtu_out->commit();

        auto& r = run.report();
        r["box_size_m"] = size;
        r["target_edge_m"] = o.target_edge_m;
        if (spheres > 0) {
            r["target_spheres"] = spheres;
            r["radius_ratio"] = ratio;
        }
        r["nodes"] = q.nodes;
        r["tetrahedra"] = q.tetrahedra;
        r["edges"] = q.edges;
        r["boundary_faces"] = q.boundary_faces;
        r["edge_length_m"] = {{"min", q.edge_min_m},
                              {"mean", q.edge_mean_m},
                              {"max", q.edge_max_m},
                              {"std", q.edge_std_m}};
        r["dihedral_angle_deg"] = {{"min", q.dihedral_min_deg},
                                   {"mean", q.dihedral_mean_deg},
                                   {"max", q.dihedral_max_deg}};
        r["sliver_angle_deg"] = q.sliver_angle_deg;
        r["slivers"] = q.slivers;
        r["radius_edge_ratio_max"] = q.radius_edge_ratio_max;
        r["mesh_volume_over_box_volume"] = q.volume_m3 / o.box.volume();
        r["meshing_passes"] = result.passes;
        r["cgal_cell_size_m"] = result.cell_size_m;
        r["meshing_seconds"] = seconds;
        run.info(
            fmt::format("wrote {}: {} nodes, {} tetrahedra, mean edge {:.4g} m, dihedral "
                        "angles {:.1f}-{:.1f} deg (mean {:.1f}), {} slivers (< {} deg), {:.2f} s",
                        output, q.nodes, q.tetrahedra, q.edge_mean_m, q.dihedral_min_deg,
                        q.dihedral_max_deg, q.dihedral_mean_deg, q.slivers, sliver_angle, seconds));
    });
}
