// SPDX-License-Identifier: GPL-3.0-or-later
// convert-scan: a CT scan from one supported form to another (slices, multipage TIFF, .mhd,
// .vdb), keeping gray levels and voxel size, so scans from other software enter the pipeline.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "segment/label_output.hpp"
#include "segment/scan_input.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <fmt/format.h>

using namespace tomodem;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
    cli::Tool tool(
        "convert-scan",
        "Convert a CT scan between a slice directory, a multipage TIFF, a MetaImage "
        ".mhd + .raw and a VDB FloatGrid 'gray'. The output form follows the output "
        "name: .tif/.tiff, .mhd, .vdb, anything else is a slice directory. A VDB mask "
        "or label grid (--grid) converts to an 8-bit .tif/.tiff or .mhd. --roi and --bin cut "
        "and bin the scan on the way; the report gives the box's corner in the "
        "source's frame (source_origin_m).");
    std::string input, output, grid = "gray", roi;
    std::vector<double> voxel_size;
    std::int64_t binning = 1;
    bool force = false;
    auto& app = tool.app();
    app.add_option("input", input, "Scan: slice directory, .tif/.tiff, .mhd or .vdb")->required();
    app.add_option("output", output, "Converted scan")->required();
    app.add_option("--voxel-size", voxel_size,
                   "Voxel size in m (one value, or three for x y z) of the input; required when "
                   "it does not carry it")
        ->expected(1, 3)
        ->check(cli::positive());
    app.add_option("--roi", roi, volume::roi_help);
    app.add_option("--bin", binning, volume::bin_help)
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--grid", grid,
                   "Grid of a .vdb input: a FloatGrid of gray levels, or a BoolGrid mask or "
                   "Int32Grid label volume (codes 0..255)")
        ->capture_default_str();
    tool.add_force_flag(force);

    return tool.run(argc, argv, [&](cli::Run& run) {
        volume::ScanReadOptions options = segment::scan_read_options(voxel_size);
        if (!roi.empty())
            options.roi = volume::parse_roi(roi);
        options.vdb_grid = grid;
        const std::string ext = to_lower(fs::path(output).extension().string());
        if (to_lower(fs::path(input).extension().string()) == ".vdb") {
            std::string type;
            for (const auto& g : volume::list_vdb_grids(input))
                if (g.name == grid)
                    type = g.type;
            if (type == "bool" || type == "int32") {
                if (!roi.empty() || binning != 1)
                    throw InputError("--roi and --bin take a gray-level scan, not a mask or "
                                     "label grid");
                if (ext == ".vdb")
                    throw InputError("'" + input + "' is a VDB already");
                segment::LabelOutput out(output, force);
                if (out.form() == segment::LabelOutput::Form::vdb)
                    throw InputError("a mask or label grid converts to .tif/.tiff or .mhd");
                run.add_input(input);
                const auto labels = type == "bool" ? volume::read_vdb_mask(input, grid)
                                                   : volume::read_vdb_labels(input, grid);
                out.write(labels, run.provenance().to_json_string());
                out.commit();
                const auto& d = labels.dims;
                run.report()["dims"] = {d.nx, d.ny, d.nz};
                run.report()["voxel_size_m"] = labels.voxel_size_m;
                run.report()["grid_type"] = type;
                run.info(fmt::format("wrote {} ({}x{}x{} voxels, {} grid '{}' as 8-bit)", output,
                                     d.nx, d.ny, d.nz, type, grid));
                return;
            }
        }
        const bool to_mhd = ext == ".mhd", to_tiff = ext == ".tif" || ext == ".tiff",
                   to_vdb = ext == ".vdb";
        const bool to_slices = !to_mhd && !to_tiff && !to_vdb;
        cli::AtomicOutput out(output, to_slices, force);
        std::optional<cli::AtomicOutput> raw_out;
        const std::string raw_name = fs::path(output).stem().string() + ".raw";
        if (to_mhd)
            raw_out.emplace(fs::path(output).parent_path() / raw_name);

        run.add_input(input);
        auto scan = volume::read_scan(input, options);
        for (const auto& note : scan.notes)
            run.warn(note);
        const auto source_voxel_size = scan.gray.voxel_size_m;
        if (binning != 1)
            scan.gray = volume::bin(scan.gray, binning);
        const auto origin = volume::box_origin_m(scan.box, source_voxel_size);
        const std::string prov = run.provenance().to_json_string();
        if (to_mhd) {
            volume::write_mhd(out.temp_path(), raw_out->temp_path(), raw_name, scan.gray,
                              scan.bit_depth);
            raw_out->commit();
        } else if (to_tiff) {
            volume::write_multipage_tiff(out.temp_path(), scan.gray, scan.bit_depth, prov);
        } else if (to_vdb) {
            volume::VdbWriter vdb(prov);
            vdb.add_gray("gray", scan.gray,
                         {{{"bit_depth", scan.bit_depth},
                           {"binning", static_cast<double>(binning)},
                           {"source_origin_x_m", origin[0]},
                           {"source_origin_y_m", origin[1]},
                           {"source_origin_z_m", origin[2]}},
                          {{"roi_voxels", scan.box.text()}}});
            vdb.write(out.temp_path());
        } else {
            out.remove_stale(volume::is_written_slice_name);
            volume::write_tiff_slices(out.temp_path(), scan.gray, scan.bit_depth, prov);
        }
        out.commit();
        const auto& d = scan.gray.dims;
        run.report()["dims"] = {d.nx, d.ny, d.nz};
        run.report()["bit_depth"] = scan.bit_depth;
        run.report()["voxel_size_m"] = scan.gray.voxel_size_m;
        const auto& sd = scan.source_dims;
        run.report()["source_dims"] = {sd.nx, sd.ny, sd.nz};
        run.report()["source_voxel_size_m"] = source_voxel_size;
        run.report()["roi_voxels"] = scan.box.text();
        run.report()["source_origin_m"] = origin;
        run.report()["binning"] = binning;
        run.info(fmt::format("wrote {} ({}x{}x{} voxels of {:g} mm, {}-bit; voxels {} of the "
                             "source, binned by {})",
                             output, d.nx, d.ny, d.nz, scan.gray.voxel_size_m[0] * 1e3,
                             scan.bit_depth, scan.box.text(), binning));
    });
}
