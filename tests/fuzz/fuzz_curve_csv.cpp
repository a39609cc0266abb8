// SPDX-License-Identifier: GPL-3.0-or-later
// extract-curves' readers of stress-strain CSVs from other codes or a press: as a measured
// curve to overlay (--experimental) and as a history to analyse.
#include "curves/curve_csv.hpp"
#include "curves/history_csv.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace tomodem::curves;
    const auto file = tomodem::fuzz::input_file(data, size, "curve.csv");
    tomodem::fuzz::expect_only_input_errors([&] { read_reference_csv(file); });
    tomodem::fuzz::expect_only_input_errors([&] { read_history_csv(file); });
    return 0;
}
