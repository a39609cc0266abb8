// import-packing: text packing (x y z r) <-> tomodem HDF5 packing, so packings made elsewhere
// (YADE, LIGGGHTS, other generators) can be simulated here and ours analysed there.
#include "cli/atomic_output.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "packing/packing.hpp"
#include "packing/text_packing.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <map>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool("import-packing",
                   "Convert a text sphere packing (CSV or whitespace columns x y z r, optional "
                   "header) into a tomodem HDF5 packing, or an HDF5 packing back to CSV. The "
                   "direction follows the input: HDF5 in, CSV out; text in, HDF5 out.");
    std::string input, output, unit = "m";
    std::vector<double> box;
    auto& app = tool.app();
    app.add_option("input", input, "Text packing or HDF5 packing")->required();
    app.add_option("output", output, "HDF5 packing (.h5) or CSV")->required();
    app.add_option("--unit", unit, "Length unit of the text file: m, mm or um")
        ->check(CLI::IsMember({"m", "mm", "um"}))
        ->capture_default_str();
    app.add_option("--box", box,
                   "Specimen box xmin ymin zmin xmax ymax zmax, in --unit "
                   "(default: bounding box of the spheres)")
        ->expected(6);

    return tool.run(argc, argv, [&](cli::Run& run) {
        run.add_input(input);
        const bool from_hdf5 = H5Fis_hdf5(input.c_str()) > 0;
        cli::AtomicOutput out(output);
        packing::Packing p;
        if (from_hdf5) {
            p = packing::read_packing(input);
            packing::write_text_packing(out.temp_path(), p, run.provenance().to_json_string());
        } else {
            const std::map<std::string, double> scale = {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}};
            packing::TextImportOptions o;
            o.length_scale = scale.at(unit);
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
        run.info(fmt::format("wrote {} spheres to {}", p.size(), output));
    });
}
