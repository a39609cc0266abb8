// SPDX-License-Identifier: GPL-3.0-or-later
// import-packing's text readers (CSV and other column files, YADE, LAMMPS data and dump files),
// each chosen by the format detection from the file's first lines, as import-packing does.
#include "fuzz_support.hpp"
#include "packing/text_packing.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = tomodem::fuzz::input_file(data, size, "packing.txt");
    tomodem::fuzz::expect_only_input_errors(
        [&] { tomodem::packing::read_text_packing(file, tomodem::packing::TextImportOptions{}); });
    return 0;
}
