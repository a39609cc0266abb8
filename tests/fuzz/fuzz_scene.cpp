// SPDX-License-Identifier: GPL-3.0-or-later
// dem-run's scene reader (TOML) on arbitrary text.
#include "dem/io/scene_file.hpp"
#include "fuzz_support.hpp"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    tomodem::fuzz::expect_only_input_errors(
        [&] { tomodem::dem::io::parse_scene(text, "fuzz.toml", "/nonexistent"); });
    return 0;
}
