// SPDX-License-Identifier: GPL-3.0-or-later
// The MetaImage scan reader on a header with its voxels in the same file (ElementDataFile =
// LOCAL), or naming a data file that is not there.
#include "fuzz_support.hpp"
#include "volume/scan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tomodem::volume;
    const auto file = tomodem::fuzz::input_file(data, size, "scan.mhd");
    ScanReadOptions options;
    options.require_voxel_size = false;
    tomodem::fuzz::expect_only_input_errors([&] { read_scan(file, options); });
    return 0;
}
