// SPDX-License-Identifier: GPL-3.0-or-later
// segment-pores: the paper's entrapped porosity segmentation (§2.1, Figure 1): a porosity-matched
// (or given) gray-level threshold, background removal, small-pore removal.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "segment/label_output.hpp"
#include "segment/pores.hpp"
#include "segment/scan_input.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <fmt/format.h>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool("segment-pores",
                   "Segment the entrapped pores of a CT scan of concrete and the specimen (the "
                   "material region, background removed); write both as VDB masks.");
    std::string input, output;
    segment::PoreOptions o;
    std::optional<int> threshold, air_threshold;
    std::string mode = "slice", background = "remove";
    std::vector<double> voxel_size;
    auto& app = tool.app();
    app.add_option("scan", input, segment::scan_input_help)->required();
    app.add_option("-o,--output", output,
                   "Masks to write: .vdb (BoolGrids 'pores', 'specimen'), or one 8-bit volume "
                   "(0 background, 1 specimen solid, 3 pore) as .tif/.tiff (multipage), .mhd "
                   "(+ .raw) or .nrrd")
        ->required();
    auto* porosity = app.add_option("--porosity", o.porosity,
                                    "Target pore fraction of the specimen; the threshold is "
                                    "identified to match it (measured experimentally)")
                         ->capture_default_str();
    app.add_option("--threshold", threshold,
                   "Gray-level threshold instead (pores are gray <= it), in the scan's gray "
                   "levels (after the linear map of a float or signed scan)")
        ->excludes(porosity)
        ->check(cli::finite());
    app.add_option("--mode", mode, "Background removal slice by slice or on the volume")
        ->check(CLI::IsMember({"slice", "volume"}))
        ->capture_default_str();
    app.add_option("--background", background,
                   "'remove': air connected to the scan's sides is background; 'keep': the "
                   "whole scan is specimen (a cube cut inside it)")
        ->check(CLI::IsMember({"remove", "keep"}))
        ->capture_default_str();
    app.add_option("--air-threshold", air_threshold,
                   "Gray level at or below which a voxel is air (default: Otsu's split)")
        ->check(cli::finite());
    app.add_option("--min-pore-voxels", o.min_pore_voxels,
                   "Face-connected pores with fewer voxels are discarded, before the porosity "
                   "is matched (so noise speckles take none of it)")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--voxel-size", voxel_size, segment::voxel_size_help)
        ->expected(1, 3)
        ->check(cli::positive());

    return tool.run(argc, argv, [&](cli::Run& run) {
        if (threshold && (*threshold < 0 || *threshold > 65535))
            throw InputError("--threshold must lie in [0, 65535]");
        if (air_threshold && (*air_threshold < 0 || *air_threshold > 65535))
            throw InputError("--air-threshold must lie in [0, 65535]");
        if (!(o.porosity >= 0 && o.porosity < 1))
            throw InputError(fmt::format("--porosity must lie in [0, 1), not {}", o.porosity));
        o.threshold_gray = threshold;
        o.air_threshold_gray = air_threshold;
        o.mode = mode == "slice" ? segment::BackgroundMode::slice : segment::BackgroundMode::volume;
        o.remove_background = background == "remove";
        if (background == "keep" && air_threshold)
            throw InputError("--air-threshold has no effect with --background keep");

        const volume::ScanReadOptions read = segment::scan_read_options(voxel_size);
        segment::LabelOutput out(output);
        run.add_input(input);

        auto progress = run.progress("segmenting pores", 3);
        const volume::Scan scan = volume::read_scan(input, read);
        for (const auto& note : scan.notes)
            run.warn(note);
        progress.update(1, "scan read");
        const segment::PoreSegmentation p = segment::segment_pores(scan.gray, o);
        for (const auto& w : p.warnings)
            run.warn(w);
        progress.update(2, "segmented");

        volume::GridMetadata meta;
        meta.numbers["porosity"] = p.porosity;
        if (!threshold)
            meta.numbers["porosity_target"] = o.porosity;
        if (p.threshold_gray)
            meta.numbers["threshold_gray"] = *p.threshold_gray;
        if (p.air_threshold_gray)
            meta.numbers["air_threshold_gray"] = *p.air_threshold_gray;
        meta.strings["background_mode"] = o.remove_background ? mode : "keep";
        const std::string provenance = run.provenance().to_json_string();
        if (out.form() == segment::LabelOutput::Form::vdb) {
            volume::VdbWriter vdb(provenance);
            vdb.add_mask("pores", p.pores, meta);
            vdb.add_mask("specimen", p.specimen, meta);
            vdb.write(out.temp_path());
        } else {
            // Both masks in one volume, in the phase codes (solid: mortar and aggregates alike).
            volume::Volume<std::uint8_t> codes = p.specimen;
            for (std::size_t i = 0; i < codes.size(); ++i)
                codes.values[i] = p.pores.values[i]      ? Phase::pore
                                  : p.specimen.values[i] ? Phase::mortar
                                                         : Phase::background;
            out.write(codes, provenance);
        }
        out.commit();
        progress.finish();

        auto& r = run.report();
        const auto& d = scan.gray.dims;
        r["dims"] = {d.nx, d.ny, d.nz};
        r["voxel_size_m"] = scan.gray.voxel_size_m;
        r["bit_depth"] = scan.bit_depth;
        r["element_type"] = scan.element_type;
        r["intensity_offset"] = scan.intensity_offset;
        r["intensity_scale"] = scan.intensity_scale;
        r["background"] = o.remove_background ? "remove" : "keep";
        if (o.remove_background) {
            r["mode"] = mode;
            r["air_threshold_gray"] = *p.air_threshold_gray;
            if (!air_threshold)
                r["air_split_effectiveness"] = p.air_split_effectiveness;
        }
        if (!threshold)
            r["porosity_target"] = o.porosity;
        r["threshold_gray"] = p.threshold_gray ? nlohmann::json(*p.threshold_gray) : nullptr;
        r["porosity"] = p.porosity;
        r["specimen_voxels"] = p.specimen_voxels;
        r["specimen_side_coverage"] = p.side_coverage;
        r["pore_voxels"] = p.pore_voxels;
        r["pore_count"] = p.pore_count;
        r["min_pore_voxels"] = o.min_pore_voxels;
        r["removed_pore_count"] = p.removed_pore_count;
        r["removed_pore_voxels"] = p.removed_pore_voxels;
        run.info(fmt::format("wrote {}: porosity {:.3f} % ({} pores kept, {} smaller removed), "
                             "threshold {}",
                             output, 100 * p.porosity, p.pore_count, p.removed_pore_count,
                             p.threshold_gray ? std::to_string(*p.threshold_gray) : "none"));
    });
}
