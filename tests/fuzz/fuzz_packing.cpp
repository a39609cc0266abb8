// SPDX-License-Identifier: GPL-3.0-or-later
// The HDF5 packing reader of tag-phases and dem-run, on well-formed files of fuzzed content.
#include "fuzz_support.hpp"
#include "packing/packing.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const tomodem::fuzz::Hdf5Vocabulary names{
        {"/spheres/position", "/spheres/radius", "/spheres/id", "/spheres/phase",
         "/spheres/aggregate_id", "/box/min", "/box/max"},
        {"format", "format_version", "length_unit", "sphere_count", "provenance"},
        {"tomodem-packing", "m", "mm", "{}"}};
    const auto file = tomodem::fuzz::hdf5_input_file(data, size, "packing.h5", names);
    tomodem::fuzz::expect_only_input_errors([&] { tomodem::packing::read_packing(file); });
    return 0;
}
