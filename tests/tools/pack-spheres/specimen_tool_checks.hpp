// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Checks shared by the tests of mesh-cube, pack-spheres and tag-phases.
#include "test_support.hpp"

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace tomodem::test {

/// The tool fails with exit status 2, one line "<tool>: error: ..." holding `fragment`, and
/// leaves neither `output` nor a temporary behind.
inline void expect_rejected(const std::string& tool, const std::vector<std::string>& args,
                            const std::filesystem::path& output, const std::string& fragment) {
    const auto r = run_tool(tool, args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(output)) << output;
    EXPECT_TRUE(leftover_temporaries(output.parent_path()).empty());
}

/// Runs a tool that must succeed.
inline void run_ok(const std::string& tool, const std::vector<std::string>& args) {
    const auto r = run_tool(tool, args);
    ASSERT_EQ(r.exit_code, 0) << tool << ": " << r.err;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

} // namespace tomodem::test
