// SPDX-License-Identifier: GPL-3.0-or-later
// import-packing: text packings (CSV and columns, YADE, LAMMPS/LIGGGHTS data and dump) <->
// tomodem HDF5 packing, so packings made elsewhere can be simulated here and ours run there.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "packing/packing.hpp"
#include "packing/text_packing.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <map>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool(
        "import-packing",
        "Convert a text sphere packing into a tomodem HDF5 packing, or an HDF5 packing into "
        "text, keeping ids, phases and aggregate ids. The direction follows the input: text in, "
        "HDF5 out; HDF5 in, text out. Text formats (docs/formats.md): csv (x y z r columns, "
        "with an optional header row), yade (ymport.text, export.text), lammps-data "
        "(read_data, atom_style sphere) and lammps-dump (dump custom).");
    std::string input, output, unit = "m", format;
    std::vector<double> box;
    packing::TextExportOptions export_options;
    auto& app = tool.app();
    app.add_option("input", input, "Text packing or HDF5 packing")->required();
    app.add_option("output", output,
                   "HDF5 packing (.h5), or text: .csv, .txt (yade), .data (lammps-data), "
                   ".dump (lammps-dump)")
        ->required();
    app.add_option("--format", format,
                   "Text format of the input (default: detected) or of the output (default: "
                   "from its extension)")
        ->check(CLI::IsMember({"csv", "yade", "lammps-data", "lammps-dump"}));
    app.add_option("--unit", unit,
                   "Length unit of a text input: m, mm or um (header suffixes such as x_mm "
                   "take precedence)")
        ->check(CLI::IsMember({"m", "mm", "um"}))
        ->capture_default_str();
    app.add_option("--box", box,
                   "Specimen box xmin ymin zmin xmax ymax zmax, in --unit (default: the file's "
                   "box, else the bounding box of the spheres)")
        ->expected(6)
        ->check(cli::finite());
    app.add_option("--density", export_options.density_kg_m3,
                   "Sphere density written to a LAMMPS data file, kg/m^3")
        ->capture_default_str()
        ->check(cli::positive());

    return tool.run(argc, argv, [&](cli::Run& run) {
        run.add_input(input);
        const auto named_format = [&]() -> std::optional<packing::TextFormat> {
            for (auto f : {packing::TextFormat::csv, packing::TextFormat::yade,
                           packing::TextFormat::lammps_data, packing::TextFormat::lammps_dump})
                if (format == packing::text_format_name(f))
                    return f;
            return std::nullopt;
        }();
        const bool from_hdf5 = H5Fis_hdf5(input.c_str()) > 0;
        cli::AtomicOutput out(output);
        packing::Packing p;
        packing::TextFormat text_format{};
        if (from_hdf5) {
            const auto by_extension = packing::text_format_of_extension(output);
            if (!named_format && !by_extension)
                throw InputError(fmt::format("cannot tell the text format of '{}' from its "
                                             "extension: give --format (csv, yade, lammps-data "
                                             "or lammps-dump)",
                                             output));
            text_format = named_format ? *named_format : *by_extension;
            export_options.format = text_format;
            p = packing::read_packing(input);
            packing::write_text_packing(out.temp_path(), p, run.provenance().to_json_string(),
                                        export_options);
        } else {
            const std::map<std::string, double> scale = {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}};
            packing::TextImportOptions o;
            o.length_scale = scale.at(unit);
            o.format = named_format;
            text_format = named_format ? *named_format : packing::detect_text_format(input);
            if (!box.empty())
                o.box = packing::Box{
                    {box[0] * o.length_scale, box[1] * o.length_scale, box[2] * o.length_scale},
                    {box[3] * o.length_scale, box[4] * o.length_scale, box[5] * o.length_scale}};
            p = packing::read_text_packing(input, o);
            packing::write_packing(out.temp_path(), p, run.provenance().to_json_string());
        }
        out.commit();
        run.report()["spheres"] = p.size();
        run.report()["direction"] = from_hdf5 ? "hdf5-to-text" : "text-to-hdf5";
        run.report()["text_format"] = packing::text_format_name(text_format);
        run.info(fmt::format("wrote {} spheres to {} ({})", p.size(), output,
                             from_hdf5 ? packing::text_format_name(text_format) : "HDF5"));
    });
}
