// SPDX-License-Identifier: GPL-3.0-or-later
// convert-scan: a CT scan from one supported form to another (slices, multipage TIFF, .mhd,
// .nrrd, .vdb), keeping gray levels and voxel size, so scans from other software enter the
// pipeline.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "segment/label_output.hpp"
#include "segment/ring_removal.hpp"
#include "segment/scan_input.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <optional>

using namespace tomodem;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
    cli::Tool tool("convert-scan",
                   "Convert a CT scan between a slice directory, a multipage TIFF, a MetaImage "
                   ".mhd + .raw, an NRRD and a VDB FloatGrid 'gray'. The output form follows the "
                   "output name: .tif/.tiff, .mhd, .nrrd, .vdb, anything else is a slice "
                   "directory. A VDB mask or label grid (--grid) converts to an 8-bit .tif/.tiff, "
                   ".mhd or .nrrd, an id grid "
                   "(codes beyond 255, such as 'aggregate_ids') to 16- or 32-bit. --roi (or "
                   "--roi-mm) and --bin cut "
                   "and bin the scan on the way, and --remove-rings takes ring artefacts out of it "
                   "(before binning); the report gives the box's corner in the source's frame "
                   "(source_origin_m).");
    std::string input, output, grid = "gray", roi, roi_mm;
    std::vector<double> voxel_size;
    std::int64_t binning = 1;
    bool force = false, remove_rings = false;
    std::vector<double> ring_centre;
    segment::RingRemovalOptions rings;
    auto& app = tool.app();
    app.add_option("input", input, "Scan: slice directory, .tif/.tiff, .mhd, .nrrd/.nhdr or .vdb")
        ->required();
    app.add_option("output", output, "Converted scan")->required();
    app.add_option("--voxel-size", voxel_size,
                   "Voxel size in m (one value, or three for x y z) of the input; required when "
                   "it does not carry it")
        ->expected(1, 3)
        ->check(cli::positive());
    auto* roi_option = app.add_option("--roi", roi, volume::roi_help);
    app.add_option("--roi-mm", roi_mm, volume::roi_mm_help)->excludes(roi_option);
    app.add_option("--bin", binning, volume::bin_help)
        ->capture_default_str()
        ->check(cli::positive());
    app.add_flag("--remove-rings", remove_rings,
                 "Take ring artefacts out: each slice's median gray level per quarter-voxel "
                 "radial bin about the axis of rotation, taken over --ring-slab slices, minus "
                 "its running median over --ring-window voxels of radius, is subtracted "
                 "(docs/own-scan.md)");
    app.add_option("--ring-centre", ring_centre,
                   "Axis of rotation: x y in voxels of the source scan's slice (voxel i spans "
                   "[i, i+1)); default its centre")
        ->expected(2)
        ->check(cli::finite());
    app.add_option("--ring-window", rings.radial_window,
                   "Rings wider than about half this many voxels are left alone (odd)")
        ->capture_default_str()
        ->check(cli::in_range(3, 1001));
    app.add_option("--ring-slab", rings.slab,
                   "Slices whose profiles' median is a slice's profile (odd; 1: each slice alone)")
        ->capture_default_str()
        ->check(cli::in_range(1, 1001));
    app.add_option("--grid", grid,
                   "Grid of a .vdb input: a FloatGrid of gray levels, or a BoolGrid mask or "
                   "Int32Grid label volume (codes 0..255)")
        ->capture_default_str();
    tool.add_force_flag(force);

    return tool.run(argc, argv, [&](cli::Run& run) {
        if (!remove_rings &&
            (!ring_centre.empty() || app.count("--ring-window") || app.count("--ring-slab")))
            throw InputError("--ring-centre, --ring-window and --ring-slab need --remove-rings");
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
                if (!roi.empty() || !roi_mm.empty() || binning != 1 || remove_rings)
                    throw InputError("--roi, --roi-mm, --bin and --remove-rings take a "
                                     "gray-level scan, not a mask or label grid");
                if (ext == ".vdb")
                    throw InputError("'" + input + "' is a VDB already");
                segment::LabelOutput out(output, force);
                if (out.form() == segment::LabelOutput::Form::vdb)
                    throw InputError("a mask or label grid converts to .tif/.tiff, .mhd or .nrrd");
                run.add_input(input);
                // An Int32Grid of codes up to 255 is labels (8-bit); one beyond is ids, such as
                // 'aggregate_ids' (16-bit, or 32-bit when they need it).
                std::optional<volume::Volume<std::int32_t>> ids;
                if (type == "int32") {
                    ids = volume::read_vdb_ids(input, grid);
                    if (std::all_of(ids->values.begin(), ids->values.end(),
                                    [](std::int32_t v) { return v >= 0 && v <= 255; }))
                        ids.reset();
                }
                const std::string provenance = run.provenance().to_json_string();
                volume::Dims d;
                std::array<double, 3> voxel_size_m{};
                if (ids) {
                    out.write(*ids, provenance);
                    d = ids->dims, voxel_size_m = ids->voxel_size_m;
                } else {
                    const auto labels = type == "bool" ? volume::read_vdb_mask(input, grid)
                                                       : volume::read_vdb_labels(input, grid);
                    out.write(labels, provenance);
                    d = labels.dims, voxel_size_m = labels.voxel_size_m;
                }
                out.commit();
                run.report()["dims"] = {d.nx, d.ny, d.nz};
                run.report()["voxel_size_m"] = voxel_size_m;
                run.report()["grid_type"] = type;
                run.info(fmt::format("wrote {} ({}x{}x{} voxels, {} grid '{}' as {})", output, d.nx,
                                     d.ny, d.nz, type, grid, ids ? "integer ids" : "8-bit"));
                return;
            }
        }
        const bool to_mhd = ext == ".mhd", to_tiff = ext == ".tif" || ext == ".tiff",
                   to_nrrd = ext == ".nrrd", to_vdb = ext == ".vdb";
        const bool to_slices = !to_mhd && !to_tiff && !to_nrrd && !to_vdb;
        cli::AtomicOutput out(output, to_slices, force);
        std::optional<cli::AtomicOutput> raw_out;
        const std::string raw_name = fs::path(output).stem().string() + ".raw";
        if (to_mhd)
            raw_out.emplace(fs::path(output).parent_path() / raw_name);

        // A box in mm needs the voxel size first. A slice directory or multipage TIFF reads
        // one slice for it, then the box's slices; other forms are read whole, then cut.
        const std::string input_ext = to_lower(fs::path(input).extension().string());
        const bool reads_slices =
            fs::is_directory(input) || input_ext == ".tif" || input_ext == ".tiff";
        if (!roi_mm.empty() && reads_slices) {
            volume::ScanReadOptions first = options;
            first.roi = volume::parse_roi(":,:,0:1");
            options.roi =
                volume::parse_roi_mm(roi_mm, volume::read_scan(input, first).gray.voxel_size_m);
        }
        run.add_input(input);
        auto scan = volume::read_scan(input, options);
        if (!roi_mm.empty() && !reads_slices)
            volume::cut_to_roi(scan, volume::parse_roi_mm(roi_mm, scan.gray.voxel_size_m));
        for (const auto& note : scan.notes)
            run.warn(note);
        const auto source_voxel_size = scan.gray.voxel_size_m;
        if (remove_rings) {
            // The axis is given in the source's frame; the box moved the slice's origin.
            const std::array<double, 2> axis =
                ring_centre.empty()
                    ? std::array<double, 2>{scan.source_dims.nx / 2.0, scan.source_dims.ny / 2.0}
                    : std::array<double, 2>{ring_centre[0], ring_centre[1]};
            rings.centre_voxels = {axis[0] - static_cast<double>(scan.box.begin[0]),
                                   axis[1] - static_cast<double>(scan.box.begin[1])};
            rings.max_value = scan.bit_depth == 8 ? 255 : 65535;
            auto removed = segment::remove_rings(scan.gray, rings);
            scan.gray = std::move(removed.gray);
            run.report()["rings"] = {{"centre_voxels", axis},
                                     {"radial_window", rings.radial_window},
                                     {"slab", rings.slab},
                                     {"max_offset", removed.max_offset},
                                     {"rms_offset", removed.rms_offset}};
            run.info(fmt::format("removed rings about ({:g}, {:g}): offsets up to {:.0f}, rms "
                                 "{:.0f} gray levels",
                                 axis[0], axis[1], removed.max_offset, removed.rms_offset));
        }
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
        } else if (to_nrrd) {
            volume::write_nrrd(out.temp_path(), scan.gray, scan.bit_depth, prov);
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
        if (!roi_mm.empty())
            run.report()["roi_mm"] = roi_mm;
        run.report()["source_origin_m"] = origin;
        run.report()["binning"] = binning;
        if (scan.file_first_voxel_centre_m)
            run.report()["file_first_voxel_centre_m"] = *scan.file_first_voxel_centre_m;
        run.info(fmt::format("wrote {} ({}x{}x{} voxels of {:g} mm, {}-bit; voxels {} of the "
                             "source, binned by {})",
                             output, d.nx, d.ny, d.nz, scan.gray.voxel_size_m[0] * 1e3,
                             scan.bit_depth, scan.box.text(), binning));
    });
}
