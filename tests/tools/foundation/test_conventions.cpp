// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {
const std::vector<std::string> tools = {"make-phantom", "convert-scan", "import-packing",
                                        "tomodem-info"};
}

TEST(ToolConventions, HelpGoesToStdoutAndExitsZero) {
    for (const auto& t : tools) {
        const auto r = test::run_tool(t, {"--help"});
        EXPECT_EQ(r.exit_code, 0) << t;
        EXPECT_NE(r.out.find("Usage: " + t), std::string::npos) << t;
        EXPECT_NE(r.out.find("--report"), std::string::npos) << t;
        EXPECT_TRUE(r.err.empty()) << t;
    }
}

TEST(ToolConventions, VersionNamesTheToolAndTheSuite) {
    for (const auto& t : tools) {
        const auto r = test::run_tool(t, {"--version"});
        EXPECT_EQ(r.exit_code, 0) << t;
        EXPECT_EQ(r.out.rfind(t + " (tomodem) ", 0), 0u) << r.out;
    }
}

TEST(ToolConventions, BadUsageIsOneLineOnStderrWithStatus2) {
    for (const auto& t : tools) {
        const auto r = test::run_tool(t, {"--no-such-option"});
        EXPECT_EQ(r.exit_code, 2) << t;
        EXPECT_EQ(r.err.rfind(t + ": error: ", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_TRUE(r.out.empty());
    }
}

TEST(ToolConventions, ReportCarriesProvenanceAndQuietSilencesStderr) {
    const auto dir = test::scratch_dir();
    const auto r = test::run_tool("make-phantom", {"--size", "32", "-o", (dir / "s.mhd").string(),
                                                   "-t", (dir / "t.vdb").string(), "--report",
                                                   (dir / "r.json").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    std::ifstream in(dir / "r.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["tool"], "make-phantom");
    EXPECT_EQ(j["provenance"]["tool"], "make-phantom");
    EXPECT_NE(j["provenance"]["command_line"].get<std::string>().find("--size 32"),
              std::string::npos);
    EXPECT_TRUE(j.contains("true_fractions"));
}
