// SPDX-License-Identifier: GPL-3.0-or-later
// make-phantom: a synthetic CT scan of a cylindrical concrete specimen and its ground truth.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "phantom/phantom.hpp"
#include "segment/label_output.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <fmt/format.h>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool("make-phantom",
                   "Write a synthetic CT scan of a cylindrical concrete specimen (air, mortar, "
                   "aggregates, pores) and its ground-truth phase volume.");
    phantom::PhantomOptions o;
    std::string output, truth, truth_objects;
    std::int64_t size = 128;
    std::int64_t slices = 0;
    int bit_depth = 16;
    bool force = false;
    auto& app = tool.app();
    app.add_option("-o,--output", output,
                   "Scan to write: a directory of 16-bit TIFF slices, or a .mhd (+ .raw)")
        ->required();
    app.add_option("-t,--truth", truth,
                   "Ground-truth label volume: .vdb (Int32Grid 'phases'), or 8-bit .tif/.tiff "
                   "(multipage), .mhd (+ .raw) or .nrrd")
        ->required();
    app.add_option("--truth-objects", truth_objects,
                   "Object truth, for object scores: .vdb with Int32Grids 'aggregate_ids' "
                   "(1..aggregates) and 'pore_ids' (1..pores), 0 elsewhere");
    app.add_option("--size", size, "Voxels along x and y (and z unless --slices)")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--slices", slices, "Voxels along z (default: --size)")->check(cli::positive());
    app.add_option("--voxel-size", o.voxel_size_m, "Voxel size, m")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--mortar", o.mortar_fraction, "Mortar volume fraction of the specimen")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));
    app.add_option("--aggregates", o.aggregate_fraction, "Aggregate volume fraction")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));
    app.add_option("--pores", o.pore_fraction, "Entrapped pore volume fraction")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));
    app.add_option("--aggregate-min-diameter", o.aggregate_min_diameter_m, "m")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--aggregate-max-diameter", o.aggregate_max_diameter_m, "m")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--pore-min-diameter", o.pore_min_diameter_m, "m")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--pore-max-diameter", o.pore_max_diameter_m, "m")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_flag("--touching-aggregates", o.touching_aggregates,
                 "Let aggregates touch (no one-voxel gap between them): they form connected "
                 "clusters that only an object segmentation splits");
    app.add_option("--noise", o.noise_std, "Std of the additive Gaussian noise, gray levels")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--blur", o.blur_sigma_voxels, "Partial-volume blur sigma, voxels")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--cupping", o.cupping, "Relative darkening at the specimen axis")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));
    app.add_option("--mortar-level", o.mortar_level, "Mean gray level of the mortar")
        ->capture_default_str()
        ->check(cli::in_range(0, 65535));
    app.add_option("--aggregate-level", o.aggregate_level,
                   "Mean gray level of the aggregates (each aggregate's own level is drawn "
                   "about it); its distance to --mortar-level is the contrast")
        ->capture_default_str()
        ->check(cli::in_range(0, 65535));
    app.add_option("--texture-std", o.mortar_texture_std,
                   "Std of the mortar's granular texture, gray levels")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--texture-grain", o.texture_grain_voxels,
                   "Grain size of the mortar's texture: sigma of the Gaussian that blurs white "
                   "noise into it, voxels")
        ->capture_default_str()
        ->check(cli::in_range(0.05, 8));
    app.add_option("--rings", o.ring_count,
                   "Number of ring artefacts (a miscalibrated detector element), about the "
                   "scan's centre, through every slice")
        ->capture_default_str()
        ->check(cli::in_range(0, 10000));
    app.add_option("--ring-amplitude", o.ring_amplitude,
                   "Std of the rings' gray-level offsets (each ring's is drawn from N(0, it))")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--ring-width", o.ring_width_voxels,
                   "Sigma of a ring's Gaussian profile across, voxels")
        ->capture_default_str()
        ->check(cli::in_range(0.05, 8));
    app.add_option("--seed", o.seed, "Random seed")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--bit-depth", bit_depth, "8 or 16 (8 rescales gray levels by 1/256)")
        ->check(CLI::IsMember({8, 16}))
        ->capture_default_str();
    tool.add_force_flag(force);

    return tool.run(argc, argv, [&](cli::Run& run) {
        if (size < 8 || size > 4096)
            throw InputError("--size must lie in [8, 4096]");
        if (slices < 0 || slices > 4096)
            throw InputError("--slices must lie in [1, 4096]");
        o.dims = {size, size, slices > 0 ? slices : size};
        const bool as_mhd = output.size() > 4 && output.substr(output.size() - 4) == ".mhd";
        // Validate every output path before the work starts.
        cli::AtomicOutput scan_out(output, !as_mhd, force);
        std::optional<cli::AtomicOutput> raw_out;
        std::string raw_name;
        if (as_mhd) {
            raw_name = std::filesystem::path(output).stem().string() + ".raw";
            raw_out.emplace(std::filesystem::path(output).parent_path() / raw_name);
        }
        segment::LabelOutput truth_out(truth);
        std::optional<segment::LabelOutput> objects_out;
        if (!truth_objects.empty()) {
            objects_out.emplace(truth_objects);
            // Object ids outgrow 8-bit TIFF and MetaImage labels.
            if (objects_out->form() != segment::LabelOutput::Form::vdb)
                throw InputError(
                    fmt::format("--truth-objects '{}' must be a .vdb file", truth_objects));
        }
        o.object_ids = objects_out.has_value();

        auto progress = run.progress("building phantom", 100);
        auto ph = phantom::make_phantom(
            o, [&](double f) { progress.update(static_cast<std::uint64_t>(100 * f)); });
        progress.finish();
        if (bit_depth == 8)
            for (auto& v : ph.gray.values)
                v = static_cast<std::uint16_t>(v >> 8);

        const std::string prov = run.provenance().to_json_string();
        if (as_mhd) {
            volume::write_mhd(scan_out.temp_path(), raw_out->temp_path(), raw_name, ph.gray,
                              bit_depth);
        } else {
            scan_out.remove_stale(volume::is_written_slice_name);
            volume::write_tiff_slices(scan_out.temp_path(), ph.gray, bit_depth, prov);
        }
        volume::GridMetadata meta;
        meta.strings["codes"] = "0 background, 1 mortar, 2 aggregate, 3 pore";
        meta.numbers["mortar_fraction"] = ph.stats.mortar_fraction;
        meta.numbers["aggregate_fraction"] = ph.stats.aggregate_fraction;
        meta.numbers["pore_fraction"] = ph.stats.pore_fraction;
        if (truth_out.form() == segment::LabelOutput::Form::vdb) {
            volume::VdbWriter vdb(prov);
            vdb.add_labels("phases", ph.labels, meta);
            vdb.write(truth_out.temp_path());
        } else {
            truth_out.write(ph.labels, prov);
        }

        if (objects_out) {
            volume::GridMetadata objects_meta;
            objects_meta.numbers["aggregate_count"] = static_cast<double>(ph.stats.aggregate_count);
            objects_meta.numbers["pore_count"] = static_cast<double>(ph.stats.pore_count);
            volume::VdbWriter vdb(prov);
            vdb.add_ids("aggregate_ids", ph.aggregate_ids, objects_meta);
            vdb.add_ids("pore_ids", ph.pore_ids, objects_meta);
            vdb.write(objects_out->temp_path());
        }

        if (raw_out)
            raw_out->commit();
        scan_out.commit();
        truth_out.commit();
        if (objects_out)
            objects_out->commit();

        const auto& s = ph.stats;
        auto& r = run.report();
        r["dims"] = {o.dims.nx, o.dims.ny, o.dims.nz};
        r["voxel_size_m"] = o.voxel_size_m;
        r["bit_depth"] = bit_depth;
        r["seed"] = o.seed;
        r["touching_aggregates"] = o.touching_aggregates;
        r["gray_model"] = {{"air_level", o.air_level},
                           {"mortar_level", o.mortar_level},
                           {"aggregate_level", o.aggregate_level},
                           {"texture_std", o.mortar_texture_std},
                           {"texture_grain_voxels", o.texture_grain_voxels},
                           {"noise_std", o.noise_std},
                           {"blur_sigma_voxels", o.blur_sigma_voxels},
                           {"cupping", o.cupping},
                           {"rings", o.ring_count},
                           {"ring_amplitude", o.ring_amplitude},
                           {"ring_width_voxels", o.ring_width_voxels}};
        r["specimen_voxels"] = s.specimen_voxels;
        r["requested_fractions"] = {{"mortar", o.mortar_fraction},
                                    {"aggregate", o.aggregate_fraction},
                                    {"pore", o.pore_fraction}};
        r["true_fractions"] = {{"mortar", s.mortar_fraction},
                               {"aggregate", s.aggregate_fraction},
                               {"pore", s.pore_fraction}};
        r["aggregate_count"] = s.aggregate_count;
        r["pore_count"] = s.pore_count;
        for (int l = 0; l < 4; ++l)
            r["gray_levels"][volume::phase_name(l)] = {{"mean", s.gray_mean[l]},
                                                       {"std", s.gray_std[l]}};
        run.info(fmt::format("wrote {} and {}: mortar {:.2f} %, aggregates {:.2f} % ({}), pores "
                             "{:.2f} % ({})",
                             output, truth, 100 * s.mortar_fraction, 100 * s.aggregate_fraction,
                             s.aggregate_count, 100 * s.pore_fraction, s.pore_count));
    });
}
