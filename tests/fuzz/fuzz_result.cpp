// SPDX-License-Identifier: GPL-3.0-or-later
// extract-curves' reader of dem-run's HDF5 result, on well-formed files of fuzzed content, with
// either stress and either strain.
#include "curves/history.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tomodem::curves;
    static const tomodem::fuzz::Hdf5Vocabulary names{
        {"/history/step", "/history/time", "/history/time_step", "/history/strain",
         "/history/strain_gauges", "/history/strain_platens", "/history/stress_walls",
         "/history/stress_internal", "/history/unbalanced_force_ratio", "/history/phase"},
        {"format", "format_version", "loading", "axial_axis", "confining_pressure", "strain_rate",
         "status", "stop_reason", "provenance", "scene", "sign_convention"},
        {"tomodem-result", "uniaxial_compression", "uniaxial_tension", "hydrostatic", "triaxial",
         "completed", "interrupted", "Pa", "kPa", "MPa", "GPa", "1", "%", "s", "tension positive"}};
    const auto file = tomodem::fuzz::hdf5_input_file(data, size, "result.h5", names);
    tomodem::fuzz::expect_only_input_errors(
        [&] { read_result(file, StressSource::walls, StrainSource::gauges); });
    tomodem::fuzz::expect_only_input_errors(
        [&] { read_result(file, StressSource::internal, StrainSource::platens); });
    return 0;
}
