// SPDX-License-Identifier: GPL-3.0-or-later
// tag-phases: overlay the sphere packing on the segmented specimen (paper section 2.3): each
// sphere takes a phase, spheres in pores are removed, aggregate spheres record their aggregate;
// reports the paper's Table 1 for this specimen.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "packing/packing.hpp"
#include "segment/label_output.hpp"
#include "tag/laguerre.hpp"
#include "tag/overlay.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <numeric>
#include <optional>

using namespace tomodem;
using volume::Phase;

namespace {

/// Clusters of pore spheres whose Laguerre cells share a face: the holes of the assembly.
std::size_t count_holes(const std::vector<std::uint8_t>& phase, const tag::LaguerreDiagram& d) {
    std::vector<std::int64_t> parent(phase.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](std::int64_t i) {
        while (parent[i] != i)
            i = parent[i] = parent[parent[i]];
        return i;
    };
    for (const auto& [i, j] : d.adjacency)
        if (phase[i] == Phase::pore && phase[j] == Phase::pore)
            parent[find(i)] = find(j);
    std::size_t holes = 0;
    for (std::size_t i = 0; i < phase.size(); ++i)
        holes += phase[i] == Phase::pore &&
                 find(static_cast<std::int64_t>(i)) == static_cast<std::int64_t>(i);
    return holes;
}

} // namespace

int main(int argc, char** argv) {
    cli::Tool tool("tag-phases",
                   "Place the packing's box in the segmented scan (metres, scan frame), give each "
                   "sphere a phase (--rule), remove the spheres in pores and number the "
                   "aggregates; report the phase fractions of the segmented cube and of the "
                   "assembly (Laguerre-cell weighted), and the pores kept as holes.");
    std::string packing_path, labels_path, ids_path, grid = "phases", output, vtu, rule = "centre";
    std::vector<double> centre;
    int threads = 0;
    auto& app = tool.app();
    app.add_option("-p,--packing", packing_path, "Sphere packing (.h5, from pack-spheres)")
        ->required();
    app.add_option(
           "-l,--labels", labels_path,
           "Phase-label volume, codes 0 background, 1 mortar, 2 aggregate, 3 pore: a .vdb "
           "Int32Grid (segment-aggregates, make-phantom --truth), or an 8-bit slice "
           "directory, .tif/.tiff, .mhd or .nrrd with its voxel size (a segmentation made in "
           "Fiji or porespy). A .vdb's Int32Grid 'aggregate_ids', if any "
           "(segment-aggregates), numbers the aggregates, else each connected component "
           "of aggregate voxels is one")
        ->required();
    app.add_option("--aggregate-ids", ids_path,
                   "Aggregate ids (a positive integer per grain on every aggregate voxel), for "
                   "labels without them: an 8/16/32-bit integer slice directory, .tif/.tiff, "
                   ".mhd, .nrrd (segment-aggregates --aggregate-ids, or a watershed's regions from "
                   "porespy or MorphoLibJ), or a .vdb's Int32Grid 'aggregate_ids'");
    app.add_option("--grid", grid, "Name of the label grid of a .vdb")->capture_default_str();
    app.add_option("-o,--output", output, "Tagged packing to write (.h5, scan frame)")->required();
    app.add_option("--centre", centre,
                   "Where the centre of the packing's box goes, x y z in m in the scan frame "
                   "(default: the centroid of the specimen)")
        ->expected(3)
        ->check(cli::finite());
    app.add_option("--rule", rule,
                   "centre: phase at the sphere centre (the paper); volume: majority of the "
                   "voxels in the sphere (smooths: thin aggregates and small pores lose "
                   "spheres); balanced: centre, then interface cells switch phase until the "
                   "cell-weighted fractions match the segmented cube's")
        ->check(CLI::IsMember({"centre", "volume", "balanced"}))
        ->capture_default_str();
    app.add_option("--vtu", vtu,
                   "Also write the Laguerre cells for ParaView (.vtu, cell data "
                   "'phase' with pores as 3)");
    app.add_option("--threads", threads, "Threads (0: all cores)")
        ->capture_default_str()
        ->check(cli::non_negative());

    return tool.run(argc, argv, [&](cli::Run& run) {
        run.add_input(packing_path);
        run.add_input(labels_path);
        const auto packing = packing::read_packing(packing_path);
        const auto labels = segment::read_labels(labels_path, grid);
        tag::validate_labels(labels, labels_path);
        tag::TagOptions o;
        std::optional<volume::Volume<std::int32_t>> aggregate_ids;
        if (!ids_path.empty()) {
            run.add_input(ids_path);
            aggregate_ids = to_lower(std::filesystem::path(ids_path).extension().string()) == ".vdb"
                                ? volume::read_vdb_ids(ids_path, "aggregate_ids")
                                : volume::read_id_volume(ids_path);
            o.aggregate_ids_source = ids_path;
        } else if (volume::has_vdb_grid(labels_path, "aggregate_ids")) {
            aggregate_ids = volume::read_vdb_ids(labels_path, "aggregate_ids");
            o.aggregate_ids_source = labels_path;
        }
        if (aggregate_ids)
            o.aggregate_ids = &*aggregate_ids;
        o.rule = rule == "volume"     ? tag::Rule::volume
                 : rule == "balanced" ? tag::Rule::balanced
                                      : tag::Rule::centre;
        o.keep_cells = !vtu.empty();
        o.threads = threads;
        if (!centre.empty())
            o.centre_m = Vec3{centre[0], centre[1], centre[2]};
        cli::AtomicOutput out(output);
        std::optional<cli::AtomicOutput> vtu_out;
        if (!vtu.empty())
            vtu_out.emplace(vtu);

        auto progress = run.progress("tagging and Laguerre cells", 1);
        const auto t = tag::tag_packing(packing, labels, o);
        progress.finish();
        const std::size_t n = packing.size();
        const auto& cells = t.cells;

        const std::string prov = run.provenance().to_json_string();
        packing::write_packing(out.temp_path(), t.tagged, prov);
        if (vtu_out) {
            std::vector<std::int32_t> phase(n), aggregate(n, -1), id(n), pore(n);
            for (std::size_t i = 0; i < n; ++i) {
                phase[i] = t.phase[i];
                id[i] = static_cast<std::int32_t>(packing.id[i]);
                pore[i] = t.pore_id[i];
            }
            for (std::size_t k = 0; k < t.kept.size(); ++k)
                aggregate[static_cast<std::size_t>(t.kept[k])] = t.tagged.aggregate_id[k];
            tag::write_laguerre_vtu(vtu_out->temp_path(), cells,
                                    {{"phase", phase},
                                     {"aggregate_id", aggregate},
                                     {"sphere_id", id},
                                     {"pore_id", pore}},
                                    prov);
        }
        out.commit();
        if (vtu_out)
            vtu_out->commit();

        // Table 1: the segmented cube against the assembly, weighted by Laguerre cell volume.
        const auto cube = tag::voxel_fractions(labels, t.tagged.box);
        double by_cell[phase_count] = {}, by_sphere[phase_count] = {};
        std::size_t by_count[phase_count] = {};
        double cell_total = 0;
        for (std::size_t i = 0; i < n; ++i) {
            by_cell[t.phase[i]] += cells.volume_m3[i];
            by_sphere[t.phase[i]] += packing.radius[i] * packing.radius[i] * packing.radius[i];
            ++by_count[t.phase[i]];
            cell_total += cells.volume_m3[i];
        }
        const double sphere_total =
            by_sphere[Phase::mortar] + by_sphere[Phase::aggregate] + by_sphere[Phase::pore];
        std::vector<char> pore_hit(static_cast<std::size_t>(t.pores.count), 0);
        for (std::size_t i = 0; i < n; ++i)
            if (t.phase[i] == Phase::pore && t.pore_id[i] >= 0)
                pore_hit[static_cast<std::size_t>(t.pore_id[i])] = 1;
        const auto surviving =
            static_cast<std::size_t>(std::count(pore_hit.begin(), pore_hit.end(), 1));
        const std::size_t holes = count_holes(t.phase, cells);

        auto& r = run.report();
        r["rule"] = rule;
        if (o.rule == tag::Rule::balanced)
            r["spheres_switched_by_balancing"] = t.switched;
        r["spheres_in"] = n;
        r["spheres_out"] = t.tagged.size();
        r["spheres_removed_in_pores"] = n - t.tagged.size();
        r["offset_m"] = t.offset_m;
        r["box_scan_frame_m"] = {{"min", t.tagged.box.min}, {"max", t.tagged.box.max}};
        r["voxel_size_m"] = labels.voxel_size_m;
        r["cell_volume_over_box_volume"] = cell_total / t.tagged.box.volume();
        const double cube_f[phase_count] = {0, cube.mortar, cube.aggregate, cube.pore};
        for (int ph = Phase::mortar; ph < phase_count; ++ph) {
            const double assembly = by_cell[ph] / cell_total;
            r["table1"][phase_name(ph)] = {
                {"segmented_cube", cube_f[ph]},
                {"assembly_cell_volume", assembly},
                {"difference", assembly - cube_f[ph]},
                {"assembly_sphere_volume", by_sphere[ph] / sphere_total},
                {"assembly_sphere_count",
                 static_cast<double>(by_count[ph]) / static_cast<double>(n)},
                {"spheres", by_count[ph]}};
        }
        r["pores_in_cube"] = t.pores.count;
        r["pores_surviving_as_holes"] = surviving;
        r["assembly_holes"] = holes;
        r["aggregate_ids"] = t.aggregates;
        r["aggregate_id_source"] = !ids_path.empty() ? ids_path
                                   : aggregate_ids   ? "aggregate_ids grid"
                                                     : "connected components";
        run.info(fmt::format("wrote {}: {} of {} spheres kept ({} in pores removed), {} aggregates",
                             output, t.tagged.size(), n, n - t.tagged.size(), t.aggregates));
        run.info(fmt::format("              segmented cube   assembly (cells)"));
        for (int ph = Phase::mortar; ph < phase_count; ++ph)
            run.info(fmt::format("  {:<10}  {:>10.2f} %    {:>10.2f} %", phase_name(ph),
                                 100 * cube_f[ph], 100 * by_cell[ph] / cell_total));
        run.info(
            fmt::format("pores: {} in the cube, {} survive as holes ({} clusters of pore cells)",
                        t.pores.count, surviving, holes));
    });
}
