// SPDX-License-Identifier: GPL-3.0-or-later
// pack-spheres: fill the meshed box with spheres by the geometric method of Jerier et al. 2009
// (paper section 2.2), and report the figures the method is judged by.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "mesh/mesh_file.hpp"
#include "packer/jerier_packer.hpp"
#include "packer/packing_stats.hpp"
#include "packer/sizing.hpp"
#include "packing/packing.hpp"
#include "vtk/vtk_xml.hpp"

#include <chrono>
#include <fmt/format.h>
#include <optional>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool("pack-spheres",
                   "Fill the box of a tetrahedral mesh (mesh-cube) with spheres, Jerier et al. "
                   "2009: spheres at nodes, edges, faces and tetrahedra, each touching four "
                   "neighbours, then void filling on the Delaunay triangulation of the centres. "
                   "No sphere crosses a box face. Lengths in metres.");
    std::string mesh_path, output, vtp;
    double ratio = 4, mean_factor = 0.125, rmin = 0, rmax = 0, spheres = 0;
    packer::PackerOptions o;
    auto& app = tool.app();
    app.add_option("-m,--mesh", mesh_path, "Tetrahedral mesh (.h5, from mesh-cube)")->required();
    app.add_option("-o,--output", output, "Packing to write (.h5)")->required();
    auto* by_ratio = app.add_option("--radius-ratio", ratio,
                                    "rmax / rmin, with the mean radius --mean-radius-factor x "
                                    "the mean mesh edge (SpherePadder's setRadiusRatio)")
                         ->capture_default_str()
                         ->check(cli::positive());
    app.add_option("--mean-radius-factor", mean_factor, "Mean radius / mean mesh edge")
        ->capture_default_str()
        ->check(cli::positive());
    auto* by_min = app.add_option("--rmin", rmin, "Smallest radius, m (with --rmax)")
                       ->excludes(by_ratio)
                       ->check(cli::positive());
    auto* by_max = app.add_option("--rmax", rmax, "Largest radius, m (with --rmin)")
                       ->excludes(by_ratio)
                       ->check(cli::positive());
    by_min->needs(by_max);
    by_max->needs(by_min);
    app.add_option("--spheres", spheres,
                   "Wanted number of spheres: the radius range is scaled (its ratio kept) until "
                   "the count is within 2 %")
        ->check(cli::positive());
    app.add_option("--max-overlap-rate", o.max_overlap_rate, "Allowed overlap / rmin")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--seed", o.seed, "Random seed (radii of long-edge spheres)")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--threads", o.threads,
                   "Threads (0: all cores); the result does not depend on it")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--vtp", vtp, "Also write the spheres for ParaView (.vtp; Glyph by 'radius')");

    return tool.run(argc, argv, [&](cli::Run& run) {
        run.add_input(mesh_path);
        const auto mesh = mesh::read_mesh(mesh_path);
        const auto quality = mesh::measure_quality(mesh);
        if (rmin > 0 || rmax > 0) {
            o.radius = {rmin, rmax};
            if (!(rmin > 0))
                throw InputError(fmt::format("--rmin must be positive, got {} m", rmin));
            if (rmin > rmax)
                throw InputError(fmt::format("--rmin {} m is larger than --rmax {} m", rmin, rmax));
        } else {
            o.radius = packer::radius_range_from_ratio(quality.edge_mean_m, ratio, mean_factor);
        }
        if (o.radius.max_m < 1.2 * o.radius.min_m)
            run.warn(fmt::format("the radius range {:.4g}-{:.4g} m is nearly monodisperse: spheres "
                                 "touching four others rarely fit it, expect a solid fraction "
                                 "far below 0.6 (use a radius ratio of 3 or more)",
                                 o.radius.min_m, o.radius.max_m));
        if (spheres != 0 && !(spheres >= 1))
            throw InputError("--spheres must be at least 1");
        cli::AtomicOutput out(output);
        std::optional<cli::AtomicOutput> vtp_out;
        if (!vtp.empty())
            vtp_out.emplace(vtp);

        const auto t0 = std::chrono::steady_clock::now();
        auto progress = [&](const std::string& stage, std::size_t n) {
            run.info(fmt::format("{}: {} spheres", stage, n));
        };
        packer::PackResult result;
        int packings = 1;
        double scale = 1;
        if (spheres > 0) {
            auto fit = packer::pack_to_count(mesh, o, spheres, 0.02, 8, progress);
            result = std::move(fit.result);
            packings = fit.packings;
            scale = fit.radius_scale;
            o.radius.min_m *= scale;
            o.radius.max_m *= scale;
        } else {
            result = packer::pack_jerier(mesh, o, progress);
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto st = packer::measure_packing(result.packing, 10, o.threads);

        const std::string prov = run.provenance().to_json_string();
        packing::write_packing(out.temp_path(), result.packing, prov);
        if (vtp_out) {
            vtk::PolyData pd;
            std::vector<std::int32_t> origin;
            for (std::size_t i = 0; i < result.packing.size(); ++i) {
                pd.points.insert(pd.points.end(), result.packing.position[i].begin(),
                                 result.packing.position[i].end());
                origin.push_back(static_cast<std::int32_t>(result.origin[i]));
            }
            pd.point_data.push_back({"radius", 1, result.packing.radius});
            pd.point_data.push_back({"id", 1, result.packing.id});
            pd.point_data.push_back({"origin", 1, std::move(origin)});
            vtk::write_vtp(vtp_out->temp_path(), pd, prov);
        }
        out.commit();
        if (vtp_out)
            vtp_out->commit();

        auto& r = run.report();
        r["spheres"] = st.spheres;
        if (spheres > 0) {
            r["target_spheres"] = spheres;
            r["count_error"] = static_cast<double>(st.spheres) / spheres - 1;
            r["packings_run"] = packings;
            r["radius_scale"] = scale;
        }
        r["radius_range_m"] = {{"min", o.radius.min_m}, {"max", o.radius.max_m}};
        r["radius_ratio"] = o.radius.max_m / o.radius.min_m;
        r["radius_m"] = {{"min", st.radius_min_m},
                         {"mean", st.radius_mean_m},
                         {"max", st.radius_max_m},
                         {"std", st.radius_std_m}};
        r["radius_histogram"] = {{"bin_edges_m", st.radius_bin_edges_m},
                                 {"counts", st.radius_bin_counts}};
        r["solid_fraction"] = st.solid_fraction;
        r["solid_fraction_core"] = st.solid_fraction_core;
        r["core_probe_radius_m"] = st.core_probe_radius_m;
        r["max_overlap_m"] = st.max_overlap_m;
        r["max_overlap_over_rmin"] = st.max_overlap_over_rmin;
        r["max_face_crossing_m"] = st.max_face_crossing_m;
        r["mean_coordination"] = st.mean_coordination;
        r["fabric"] = {{"pairs", st.fabric_pairs},
                       {"tensor_xx_yy_zz_xy_yz_zx", st.fabric},
                       {"deviator_over_trace", st.fabric_anisotropy},
                       {"cubic_anisotropy", st.cubic_anisotropy}};
        nlohmann::json stages = nlohmann::json::array();
        for (const auto& s : result.stages)
            stages.push_back({{"stage", s.stage},
                              {"added", s.added},
                              {"removed", s.removed},
                              {"total", s.total},
                              {"solid_fraction", s.solid_fraction},
                              {"seconds", s.seconds}});
        r["stages"] = stages;
        r["void_fill_iterations"] = result.fill_iterations;
        std::array<std::size_t, packer::origin_count> by_origin{};
        for (auto origin : result.origin)
            ++by_origin[static_cast<std::size_t>(origin)];
        for (int k = 0; k < packer::origin_count; ++k)
            r["spheres_by_origin"][packer::origin_name(static_cast<packer::Origin>(k))] =
                by_origin[k];
        r["seconds"] = seconds;
        r["spheres_per_second"] = static_cast<double>(st.spheres) / seconds;
        r["seed"] = o.seed;
        run.info(fmt::format("wrote {}: {} spheres, radii {:.4g}-{:.4g} m, solid fraction {:.4f} "
                             "(core {:.4f}), largest overlap {:.2g} rmin, fabric anisotropy "
                             "{:.4f}, {:.2f} s",
                             output, st.spheres, st.radius_min_m, st.radius_max_m,
                             st.solid_fraction, st.solid_fraction_core, st.max_overlap_over_rmin,
                             st.fabric_anisotropy, seconds));
    });
}
