// SPDX-License-Identifier: GPL-3.0-or-later
// segment-aggregates: the paper's aggregates segmentation (§2.1, Figures 2-3) and the combined
// three-phase volume (mortar, aggregate, pore).
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "segment/aggregates.hpp"
#include "segment/figures.hpp"
#include "segment/label_output.hpp"
#include "segment/phases.hpp"
#include "segment/scan_input.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

using namespace tomodem;
using volume::Phase;
using Mask = volume::Volume<std::uint8_t>;

namespace {

constexpr double size_bin_m = 0.5e-3; // of the reported size distribution

double percentile(std::vector<double> v, double q) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

} // namespace

int main(int argc, char** argv) {
    cli::Tool tool("segment-aggregates",
                   "Segment the large aggregates of a CT scan of concrete with a cubic "
                   "standard-deviation filter, and combine them with the pores of segment-pores "
                   "into the three-phase volume (0 background, 1 mortar, 2 aggregate, 3 pore).");
    std::string input, pores_path, output, slice_png, histogram_png, histogram_svg, ids_output;
    int window = 5;
    std::optional<double> threshold;
    std::string boundary = "restore";
    double min_size_mm = 1.5;
    double grain_h_mm = 0.25;
    std::optional<std::int64_t> slice;
    std::vector<double> voxel_size;
    auto& app = tool.app();
    app.add_option("scan", input, segment::scan_input_help)->required();
    app.add_option("--pores", pores_path,
                   "Output of segment-pores: .vdb ('pores', 'specimen'), or its 8-bit .tif/.tiff, "
                   ".mhd or .nrrd (0 background, 1 specimen solid, 3 pore)")
        ->required();
    app.add_option("-o,--output", output,
                   "Volumes to write: .vdb (BoolGrid 'aggregates', Int32Grid 'phases', Int32Grid "
                   "'aggregate_ids'), or the 8-bit phases alone as .tif/.tiff (multipage), .mhd "
                   "(+ .raw) or .nrrd")
        ->required();
    app.add_option("--aggregate-ids", ids_output,
                   "Also write the aggregate ids (1..N, one per grain, 0 elsewhere) as a "
                   ".tif/.tiff, .mhd or .nrrd label image of 16-bit integers (32-bit beyond 65535 "
                   "grains), for Fiji or porespy and for tag-phases --aggregate-ids beside a "
                   "TIFF or MetaImage -o");
    app.add_option("--window", window,
                   "Side of the cubic standard-deviation window, voxels along x (odd; cubic in "
                   "mm for non-cubic voxels)")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--threshold", threshold,
                   "Threshold of the filtered volume instead of the valley between its two "
                   "peaks, gray levels (aggregates are below it)")
        ->check(cli::finite());
    app.add_option("--boundary", boundary,
                   "'restore': grow homogeneous-window cores back by the window's erosion; "
                   "'window': the plain threshold of the filtered volume")
        ->check(CLI::IsMember({"restore", "window"}))
        ->capture_default_str();
    app.add_option("--min-aggregate-size", min_size_mm,
                   "Aggregates of smaller equivalent diameter are removed, mm")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--grain-h", grain_h_mm,
                   "Touching aggregates are split by a watershed of the distance map of the "
                   "aggregate mask, seeded by its h-maxima: a hill of the map needs this height "
                   "above its saddle to be an aggregate of its own, mm (0: each connected "
                   "component is one aggregate). The default, tuned on phantoms of 0.25 mm "
                   "voxels, is about a voxel: below a voxel the map's staircase seeds grains of "
                   "its own, so raise it to about one voxel on coarser scans")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--slice-png", slice_png, "PNG of a slice: gray levels beside the phases");
    app.add_option("--slice", slice, "Slice (z index) of --slice-png (default: the middle one)")
        ->check(cli::non_negative());
    app.add_option("--histogram-png", histogram_png,
                   "PNG of the filtered histogram with its peaks and thresholds");
    app.add_option("--histogram-svg", histogram_svg, "The same figure as SVG");
    app.add_option("--voxel-size", voxel_size, segment::voxel_size_help)
        ->expected(1, 3)
        ->check(cli::positive());

    return tool.run(argc, argv, [&](cli::Run& run) {
        if (window < 3 || window % 2 == 0)
            throw InputError(fmt::format("--window must be an odd number >= 3, not {}", window));
        if (!(min_size_mm >= 0))
            throw InputError("--min-aggregate-size must be >= 0");
        if (!(grain_h_mm >= 0))
            throw InputError("--grain-h must be >= 0");
        if (threshold && !(*threshold >= 0))
            throw InputError("--threshold must be >= 0");
        volume::ScanReadOptions read = segment::scan_read_options(voxel_size);
        read.require_voxel_size = false; // the pores file states it otherwise
        segment::LabelOutput out(output);
        std::optional<segment::LabelOutput> ids_out;
        if (!ids_output.empty()) {
            if (std::filesystem::weakly_canonical(ids_output) ==
                std::filesystem::weakly_canonical(output))
                throw InputError("--aggregate-ids and -o name the same file");
            ids_out.emplace(ids_output);
            if (ids_out->form() == segment::LabelOutput::Form::vdb)
                throw InputError(
                    "--aggregate-ids writes .tif/.tiff, .mhd or .nrrd (a .vdb -o holds "
                    "the ids already), not '" +
                    ids_output + "'");
        }
        std::optional<cli::AtomicOutput> slice_out, histogram_out, histogram_svg_out;
        if (!slice_png.empty())
            slice_out.emplace(slice_png);
        if (!histogram_png.empty())
            histogram_out.emplace(histogram_png);
        if (!histogram_svg.empty())
            histogram_svg_out.emplace(histogram_svg);
        run.add_input(input);
        run.add_input(pores_path);

        auto progress = run.progress("segmenting aggregates", 3);
        volume::Scan scan = volume::read_scan(input, read);
        for (const auto& note : scan.notes)
            run.warn(note);
        auto& gray = scan.gray;
        const volume::Dims d = gray.dims;
        Mask pores, material;
        if (volume::has_vdb_grid(pores_path, "pores")) {
            pores = volume::read_vdb_mask(pores_path, "pores");
            material = volume::read_vdb_mask(pores_path, "specimen");
        } else {
            // segment-pores' 8-bit form: 0 background, 1 specimen solid, 3 pore.
            const auto codes = segment::read_labels(pores_path, "pores");
            pores = Mask(codes.dims, codes.voxel_size_m, 0);
            material = Mask(codes.dims, codes.voxel_size_m, 0);
            for (std::size_t i = 0; i < codes.size(); ++i) {
                const auto c = codes.values[i];
                if (c != 0 && c != 1 && c != 3)
                    throw InputError(fmt::format("'{}' holds the code {}: segment-pores writes 0 "
                                                 "background, 1 specimen solid and 3 pore",
                                                 pores_path, c));
                pores.values[i] = c == 3;
                material.values[i] = c != 0;
            }
        }
        if (pores.dims != d || material.dims != d)
            throw InputError(fmt::format("'{}' holds {}x{}x{}-voxel masks but the scan is "
                                         "{}x{}x{}",
                                         pores_path, pores.dims.nx, pores.dims.ny, pores.dims.nz,
                                         d.nx, d.ny, d.nz));
        if (scan.voxel_size_known || read.voxel_size_m) {
            if (!volume::same_voxel_size(gray.voxel_size_m, pores.voxel_size_m))
                throw InputError(
                    fmt::format("the scan's voxel size ({} m) differs from that of '{}' ({} m)",
                                fmt::join(gray.voxel_size_m, " x "), pores_path,
                                fmt::join(pores.voxel_size_m, " x ")));
        } else {
            gray.voxel_size_m = pores.voxel_size_m;
        }
        if (slice && (*slice < 0 || *slice >= d.nz))
            throw InputError(
                fmt::format("--slice {} is outside the scan (0..{})", *slice, d.nz - 1));
        // The material is the specimen without its pores; masks are shared to save a volume.
        for (std::size_t i = 0; i < material.size(); ++i)
            material.values[i] = material.values[i] && !pores.values[i];
        progress.update(1, "scan and masks read");

        segment::AggregateOptions o;
        o.window = segment::cubic_window_mm(window, gray.voxel_size_m);
        if (o.window.side_x() > d.nx || o.window.side_y() > d.ny || o.window.side_z() > d.nz)
            throw InputError(fmt::format("the {}x{}x{}-voxel window is larger than the scan "
                                         "({}x{}x{} voxels); choose a smaller --window",
                                         o.window.side_x(), o.window.side_y(), o.window.side_z(),
                                         d.nx, d.ny, d.nz));
        o.threshold_std = threshold;
        o.boundary = boundary == "restore" ? segment::AggregateBoundary::restore
                                           : segment::AggregateBoundary::window;
        o.min_diameter_m = min_size_mm * 1e-3;
        o.grain_h_m = grain_h_mm * 1e-3;
        segment::AggregateSegmentation a = segment::segment_aggregates(gray, material, o);
        progress.update(2, "segmented");

        // Back from material to specimen: specimen = material or pore.
        Mask& specimen = material;
        for (std::size_t i = 0; i < specimen.size(); ++i)
            specimen.values[i] = specimen.values[i] || pores.values[i];
        Mask phases = segment::combine_phases(specimen, pores, a.aggregates);
        const auto counts = segment::phase_counts(phases);
        const auto fractions = segment::specimen_fractions(counts);

        const std::string window_text =
            fmt::format("{}x{}x{}", o.window.side_x(), o.window.side_y(), o.window.side_z());
        if (slice_out)
            segment::write_phase_slice_png(slice_out->temp_path(), gray, phases,
                                           slice.value_or(d.nz / 2));
        if (histogram_out || histogram_svg_out) {
            std::vector<segment::HistogramMark> marks = {
                {a.low_peak_std, "aggregate peak"},
                {a.high_peak_std, "mortar peak"},
                {a.threshold_std, threshold ? "threshold (given)" : "valley threshold"}};
            if (o.boundary == segment::AggregateBoundary::restore)
                marks.push_back({a.core_threshold_std, "core threshold"});
            segment::write_histogram_figure(
                histogram_out ? histogram_out->temp_path() : std::filesystem::path(),
                histogram_svg_out ? histogram_svg_out->temp_path() : std::filesystem::path(),
                a.std_histogram, a.peaks.smoothed, marks,
                fmt::format("standard deviation in a {}-voxel window, inside the specimen",
                            window_text),
                "local standard deviation (gray levels)");
        }
        const std::array<double, 3> voxel_size_m = gray.voxel_size_m;
        const int bit_depth = scan.bit_depth;
        // The scan and the input masks are not needed any more: free them before the grids are
        // built (a 1024^3 scan is 2 GiB, each mask 1 GiB).
        scan = {};
        pores = {};
        specimen = {};

        volume::GridMetadata meta;
        meta.numbers["threshold_std"] = a.threshold_std;
        meta.numbers["window_voxels"] = window;
        meta.numbers["min_aggregate_diameter_m"] = o.min_diameter_m;
        meta.strings["boundary"] = boundary;
        volume::GridMetadata id_meta = meta;
        id_meta.numbers["grain_h_m"] = o.grain_h_m;
        id_meta.numbers["aggregate_count"] = static_cast<double>(a.grains.size());
        volume::GridMetadata phase_meta = meta;
        phase_meta.strings["codes"] = "0 background, 1 mortar, 2 aggregate, 3 pore";
        for (int p = Phase::mortar; p < phase_count; ++p)
            phase_meta.numbers[std::string(volume::phase_name(p)) + "_fraction"] =
                fractions[static_cast<std::size_t>(p)];
        const std::string provenance = run.provenance().to_json_string();
        if (out.form() == segment::LabelOutput::Form::vdb) {
            volume::VdbWriter vdb(provenance);
            vdb.add_mask("aggregates", a.aggregates, meta);
            vdb.add_labels("phases", phases, phase_meta);
            vdb.add_ids("aggregate_ids", a.aggregate_ids, id_meta);
            vdb.write(out.temp_path());
        } else {
            out.write(phases, provenance);
        }
        if (ids_out)
            ids_out->write(a.aggregate_ids, provenance);
        out.commit();
        if (ids_out)
            ids_out->commit();
        if (slice_out)
            slice_out->commit();
        if (histogram_out)
            histogram_out->commit();
        if (histogram_svg_out)
            histogram_svg_out->commit();
        progress.finish();

        auto& r = run.report();
        r["dims"] = {d.nx, d.ny, d.nz};
        r["voxel_size_m"] = voxel_size_m;
        r["bit_depth"] = bit_depth;
        r["window_voxels"] = {o.window.side_x(), o.window.side_y(), o.window.side_z()};
        r["window_m"] = {o.window.side_x() * voxel_size_m[0], o.window.side_y() * voxel_size_m[1],
                         o.window.side_z() * voxel_size_m[2]};
        r["boundary"] = boundary;
        r["threshold_source"] = threshold ? "given" : "valley";
        r["threshold_std"] = a.threshold_std;
        r["peaks_found"] = a.peaks.found;
        r["low_peak_std"] = a.low_peak_std;
        r["high_peak_std"] = a.high_peak_std;
        r["smoothing_passes"] = a.peaks.smoothing_passes;
        r["core_threshold_std"] = a.core_threshold_std;
        r["restore_radius_m"] = a.restore_radius_m;
        r["std_histogram"] = {{"lo", a.std_histogram.lo},
                              {"bin_width", a.std_histogram.bin_width},
                              {"counts", a.std_histogram.counts},
                              {"above", a.std_histogram.above}};
        r["fractions"] = {{"mortar", fractions[Phase::mortar]},
                          {"aggregate", fractions[Phase::aggregate]},
                          {"pore", fractions[Phase::pore]}};
        r["specimen_voxels"] =
            counts[Phase::mortar] + counts[Phase::aggregate] + counts[Phase::pore];
        r["aggregate_count"] = a.diameters_m.size();
        r["min_aggregate_diameter_m"] = o.min_diameter_m;
        r["removed_aggregate_count"] = a.removed_count;
        r["removed_aggregate_voxels"] = a.removed_voxels;
        r["grain_h_m"] = o.grain_h_m;
        auto table = nlohmann::json::array();
        for (std::size_t k = 0; k < a.grains.size(); ++k) {
            const auto& g = a.grains[k];
            table.push_back({k + 1, g.voxels, g.volume_m3, g.equivalent_diameter_m, g.sphericity});
        }
        r["aggregates"] = {
            {"columns", {"id", "voxels", "volume_m3", "equivalent_diameter_m", "sphericity"}},
            {"rows", table}};
        const auto sizes = segment::size_distribution(a.diameters_m, size_bin_m);
        r["size_distribution"] = {{"bin_width_m", sizes.bin_width_m},
                                  {"count", sizes.count},
                                  {"volume_fraction", sizes.volume_fraction}};
        if (!a.diameters_m.empty())
            r["equivalent_diameter_m"] = {{"min", percentile(a.diameters_m, 0)},
                                          {"median", percentile(a.diameters_m, 0.5)},
                                          {"max", percentile(a.diameters_m, 1)}};
        run.info(fmt::format("wrote {}: mortar {:.2f} %, aggregates {:.2f} % ({} of them), pores "
                             "{:.2f} %; threshold {:.0f} (peaks {:.0f} and {:.0f})",
                             output, 100 * fractions[Phase::mortar],
                             100 * fractions[Phase::aggregate], a.diameters_m.size(),
                             100 * fractions[Phase::pore], a.threshold_std, a.low_peak_std,
                             a.high_peak_std));
    });
}
