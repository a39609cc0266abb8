// SPDX-License-Identifier: GPL-3.0-or-later
// pack-spheres' reader of the HDF5 tetrahedral mesh, on well-formed files of fuzzed content.
#include "fuzz_support.hpp"
#include "mesh/mesh_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const tomodem::fuzz::Hdf5Vocabulary names{
        {"/nodes/position", "/tetrahedra/nodes", "/box/min", "/box/max"},
        {"format", "format_version", "length_unit", "node_count", "tetrahedron_count",
         "provenance"},
        {"tomodem-tet-mesh", "m", "mm", "{}"}};
    const auto file = tomodem::fuzz::hdf5_input_file(data, size, "mesh.h5", names);
    tomodem::fuzz::expect_only_input_errors([&] { tomodem::mesh::read_mesh(file); });
    return 0;
}
