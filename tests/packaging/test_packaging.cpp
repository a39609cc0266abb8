// SPDX-License-Identifier: GPL-3.0-or-later
// The package as users and packagers get it: every tool's --version (the release and the git
// commit, one source: CMake's project VERSION), provenance, CITATION.cff and LICENSE, an install
// into a scratch prefix that runs from there, a build without GoogleTest, and the SPDX script.
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

const std::string version = TOMODEM_PROJECT_VERSION;

std::vector<std::string> tools() {
    std::vector<std::string> out;
    std::stringstream list(TOMODEM_TOOLS);
    std::string t;
    while (std::getline(list, t, ','))
        out.push_back(t);
    return out;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream s(text);
    std::string line;
    while (std::getline(s, line))
        out.push_back(line);
    return out;
}

/// The first 7 hex digits of the source tree's HEAD, or "" outside git.
std::string head_commit() {
    const auto r = test::run_shell("git -C " + test::shell_quote(test::source_dir().string()) +
                                   " rev-parse HEAD");
    return r.exit_code == 0 ? r.out.substr(0, 7) : "";
}

} // namespace

TEST(Packaging, EveryToolPrintsTheReleaseAndTheCommit) {
    ASSERT_TRUE(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+)"))) << version;
    const std::string commit = head_commit();
    ASSERT_GE(tools().size(), 10u);
    for (const auto& t : tools()) {
        const auto r = test::run_tool(t, {"--version"});
        ASSERT_EQ(r.exit_code, 0) << t;
        const auto lines = lines_of(r.out);
        ASSERT_GE(lines.size(), 3u) << r.out;
        EXPECT_EQ(lines[0], t + " (tomodem) " + version);
        EXPECT_EQ(lines[1].rfind("git ", 0), 0u) << lines[1];
        if (!commit.empty()) {
            EXPECT_NE(lines[1].find(commit), std::string::npos) << lines[1] << " vs " << commit;
        }
        EXPECT_NE(r.out.find("GPL-3.0-or-later"), std::string::npos);
    }
}

TEST(Packaging, ProvenanceRecordsTheReleaseAndTheCommit) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "p.txt") << "0 0 0 1\n";
    const auto r =
        test::run_tool("import-packing", {(dir / "p.txt").string(), (dir / "p.h5").string(),
                                          "--report", (dir / "r.json").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::read_file(dir / "r.json"))["provenance"];
    EXPECT_EQ(j["version"], version);
    const auto git = lines_of(test::run_tool("import-packing", {"--version"}).out)[1];
    EXPECT_EQ("git " + j["git"].get<std::string>(), git);
}

TEST(Packaging, CitationAndLicenceNameThisRelease) {
    const auto cff = test::read_file(test::source_dir() / "CITATION.cff");
    EXPECT_NE(cff.find("cff-version: 1.2.0\n"), std::string::npos);
    EXPECT_NE(cff.find("\nversion: " + version + "\n"), std::string::npos)
        << "CITATION.cff's version must be CMakeLists.txt's project VERSION";
    EXPECT_NE(cff.find("\nlicense: GPL-3.0-or-later\n"), std::string::npos);
    EXPECT_NE(cff.find("title: From tomographic images to mesoscopic modelling of triaxial "
                       "behaviour of concrete\n"),
              std::string::npos);
    const auto licence = test::read_file(test::source_dir() / "LICENSE");
    EXPECT_NE(licence.find("GNU GENERAL PUBLIC LICENSE\n                       Version 3"),
              std::string::npos);
}

TEST(Packaging, InstalledToolsAndPipelinesRunFromTheirPrefix) {
    const auto dir = test::scratch_dir();
    const fs::path prefix = dir / "prefix";
    auto r = test::run_shell(test::shell_quote(TOMODEM_CMAKE) + " --install " +
                             test::shell_quote(TOMODEM_BUILD_DIR) + " --prefix " +
                             test::shell_quote(prefix.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    for (const auto& t : tools()) {
        const auto exe = prefix / "bin" / t;
        r = test::run_shell(test::shell_quote(exe.string()) + " --version");
        EXPECT_EQ(r.exit_code, 0) << exe;
        EXPECT_EQ(lines_of(r.out).at(0), t + " (tomodem) " + version);
        if (TOMODEM_MAN_PAGES) {
            const auto page = test::read_file(prefix / "share" / "man" / "man1" / (t + ".1"));
            EXPECT_NE(page.find(".TH "), std::string::npos) << t;
            EXPECT_NE(page.find("version"), std::string::npos) << t;
        }
    }
    for (const char* file :
         {"share/doc/tomodem/formats.md", "share/doc/tomodem/LICENSE",
          "share/doc/tomodem/CITATION.cff", "share/doc/tomodem/README.md",
          "share/tomodem/sample_data/truth.vdb", "share/tomodem/pipelines/materials/mortar.toml",
          "share/tomodem/examples/scenes/triaxial.toml"})
        EXPECT_TRUE(fs::exists(prefix / file)) << file;
    // Installed pipelines find the installed tools and the installed sample on their own.
    const fs::path pipelines = prefix / "share" / "tomodem" / "pipelines";
    const fs::path out = dir / "out";
    r = test::run_shell(
        "make --no-print-directory -f " + test::shell_quote((pipelines / "concrete.mk").string()) +
        " OUT=" + test::shell_quote(out.string()) + " SPHERES=300 CUBE_EDGE=0.012 " +
        test::shell_quote((out / "04-packing" / "packing.h5").string()));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const auto provenance = test::read_file(out / "04-packing" / "report.json");
    EXPECT_NE(provenance.find((prefix / "bin" / "pack-spheres").string()), std::string::npos)
        << "the pipeline ran another pack-spheres than the installed one";
}

TEST(Packaging, APortableBuildWithoutTestsNeedsNoGoogleTest) {
    const auto dir = test::scratch_dir();
    // GoogleTest made unfindable: configuring must not ask for it.
    const auto r = test::run_shell(
        test::shell_quote(TOMODEM_CMAKE) + " -S " + test::shell_quote(test::source_dir().string()) +
        " -B " + test::shell_quote((dir / "build").string()) +
        " -DBUILD_TESTING=OFF -DTOMODEM_NATIVE=OFF -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_FALSE(fs::exists(dir / "build" / "tests"));
    const auto flags = test::read_file(dir / "build" / "lib" / "dem" / "CMakeFiles" /
                                       "tomodem_dem.dir" / "flags.make");
    EXPECT_FALSE(flags.empty());
    EXPECT_EQ(flags.find("-march=native"), std::string::npos) << "TOMODEM_NATIVE=OFF is portable";
}

TEST(Packaging, SpdxScriptChecksAndAddsTheLicenceLine) {
    const auto dir = test::scratch_dir();
    const fs::path src = test::source_dir();
    fs::create_directories(dir / "tree" / "lib");
    fs::copy_file(src / "lib" / "core" / "text.hpp", dir / "tree" / "lib" / "text.hpp");
    fs::copy_file(src / "pipelines" / "common.mk", dir / "tree" / "common.mk");
    fs::copy_file(src / "tests" / "pipelines" / "fake-dem-run", dir / "tree" / "fake-dem-run");
    fs::copy_file(src / "README.md", dir / "tree" / "README.md");
    // The copies without their licence line, as new files come.
    for (const char* f : {"lib/text.hpp", "common.mk", "fake-dem-run"}) {
        std::string kept;
        for (const auto& line : lines_of(test::read_file(dir / "tree" / f)))
            if (line.find("SPDX-License-Identifier") == std::string::npos)
                kept += line + "\n";
        std::ofstream(dir / "tree" / f) << kept;
    }
    const std::string script = test::shell_quote((src / "scripts" / "spdx-headers").string());
    const std::string tree = test::shell_quote((dir / "tree").string());
    auto r = test::run_shell(script + " --check " + tree);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(lines_of(r.out),
              (std::vector<std::string>{"common.mk", "fake-dem-run", "lib/text.hpp"}));
    r = test::run_shell(script + " --add " + tree);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(test::run_shell(script + " --check " + tree).exit_code, 0);
    const auto header = lines_of(test::read_file(dir / "tree" / "lib" / "text.hpp"));
    EXPECT_EQ(header.at(0), "// SPDX-License-Identifier: GPL-3.0-or-later");
    EXPECT_EQ(header.at(1), "#pragma once");
    const auto script_lines = lines_of(test::read_file(dir / "tree" / "fake-dem-run"));
    EXPECT_EQ(script_lines.at(0), "#!/usr/bin/env bash");
    EXPECT_EQ(script_lines.at(1), "# SPDX-License-Identifier: GPL-3.0-or-later");
    EXPECT_NE(fs::status(dir / "tree" / "fake-dem-run").permissions() & fs::perms::owner_exec,
              fs::perms::none);
    EXPECT_EQ(test::read_file(dir / "tree" / "README.md"), test::read_file(src / "README.md"));
    const auto before = test::read_file(dir / "tree" / "common.mk");
    r = test::run_shell(script + " --add " + tree);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(test::read_file(dir / "tree" / "common.mk"), before);
}
