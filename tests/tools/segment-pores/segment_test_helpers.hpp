// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Inputs for the segmentation tools' tests: phantom scans made with make-phantom, raw volumes
// written as MetaImage, JSON reports read back.
#include "test_support.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tomodem::test {

inline nlohmann::json read_json(const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

/// make-phantom into dir/scan and dir/truth.vdb; extra arguments are appended.
inline void make_phantom(const std::filesystem::path& dir, int size, int seed,
                         std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "--size", std::to_string(size),    "--seed", std::to_string(seed),
        "-o",     (dir / "scan").string(), "-t",     (dir / "truth.vdb").string(),
        "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_tool("make-phantom", args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
}

/// A scan written as dir/name.mhd + .raw.
inline std::filesystem::path write_mhd_scan(const std::filesystem::path& dir,
                                            const std::string& name,
                                            const volume::Volume<std::uint16_t>& gray,
                                            int bit_depth = 16) {
    const auto header = dir / (name + ".mhd");
    volume::write_mhd(header, dir / (name + ".raw"), name + ".raw", gray, bit_depth);
    return header;
}

/// The one line a failing tool prints: "<tool>: error: ...".
inline void expect_one_line_error(const CommandResult& r, const std::string& tool,
                                  const std::string& fragment) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

} // namespace tomodem::test
