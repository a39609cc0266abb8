// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/tool.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <unistd.h>
#include <vector>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

struct LogDir {
    fs::path dir = fs::temp_directory_path() / ("tomodem-log-" + std::to_string(::getpid()));
    LogDir() { fs::create_directories(dir); }
    ~LogDir() { fs::remove_all(dir); }
};

int run_tool(std::vector<std::string> args, const std::function<void(cli::Run&)>& body) {
    cli::Tool tool("logged", "a tool that logs");
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    return tool.run(static_cast<int>(argv.size()), argv.data(), body);
}

std::string text_of(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

TEST(ToolLog, TakesInformationLinesUnderQuietAndWarnings) {
    LogDir d;
    const auto log = d.dir / "run.log";
    const int status = run_tool({"logged", "-q", "--log", log.string()}, [](cli::Run& run) {
        run.info("run 1: sigma_c 28.6 MPa");
        run.warn("no plateau");
    });
    EXPECT_EQ(status, cli::exit_ok);
    const auto text = text_of(log);
    EXPECT_EQ(text.rfind("# tomodem log of logged ", 0), 0u) << text;
    EXPECT_NE(text.find("] run 1: sigma_c 28.6 MPa\n"), std::string::npos) << text;
    EXPECT_NE(text.find("] warning: no plateau\n"), std::string::npos) << text;
}

TEST(ToolLog, ReplacesAnEarlierLogButNoOtherFile) {
    LogDir d;
    const auto log = d.dir / "run.log";
    ASSERT_EQ(run_tool({"logged", "--log", log.string()}, [](cli::Run& r) { r.info("first"); }),
              cli::exit_ok);
    ASSERT_EQ(run_tool({"logged", "--log", log.string()}, [](cli::Run& r) { r.info("second"); }),
              cli::exit_ok);
    EXPECT_EQ(text_of(log).find("first"), std::string::npos);
    EXPECT_NE(text_of(log).find("second"), std::string::npos);

    const auto scene = d.dir / "scene.toml";
    std::ofstream(scene) << "[loading]\n";
    bool ran = false;
    EXPECT_EQ(run_tool({"logged", "--log", scene.string()}, [&](cli::Run&) { ran = true; }),
              cli::exit_bad_input);
    EXPECT_FALSE(ran);
    EXPECT_EQ(text_of(scene), "[loading]\n");
    EXPECT_EQ(run_tool({"logged", "--log", d.dir.string()}, [](cli::Run&) {}), cli::exit_bad_input);
}
