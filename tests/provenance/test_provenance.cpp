// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "provenance/provenance.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <regex>

using namespace tomodem;
using namespace tomodem::provenance;

TEST(Provenance, Sha256MatchesTheStandardTestVector) {
    const auto file = test::scratch_dir() / "abc";
    std::ofstream(file) << "abc";
    EXPECT_EQ(sha256_file(file),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Provenance, ShellJoinQuotesOnlyWhatNeedsIt) {
    const char* argv[] = {"tool", "--size", "128", "a b", "it's", ""};
    EXPECT_EQ(shell_join(6, argv), "tool --size 128 'a b' 'it'\\''s' ''");
}

TEST(Provenance, CaptureRecordsToolVersionTimeAndInputs) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "in.txt") << "hello";
    const char* argv[] = {"make-thing", "in.txt"};
    auto p = Provenance::capture("make-thing", 2, argv);
    p.add_input(dir / "in.txt");
    const auto j = p.to_json();
    EXPECT_EQ(j["tool"], "make-thing");
    EXPECT_FALSE(j["version"].get<std::string>().empty());
    EXPECT_TRUE(std::regex_match(j["created_utc"].get<std::string>(),
                                 std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
    ASSERT_EQ(j["inputs"].size(), 1u);
    EXPECT_EQ(j["inputs"][0]["size_bytes"], 5);
    EXPECT_EQ(j["inputs"][0]["sha256"].get<std::string>().size(), 64u);
    EXPECT_THROW(p.add_input(dir / "absent"), InputError);
}

TEST(Provenance, DirectoryHashFollowsContentNotCreationOrder) {
    const auto root = test::scratch_dir();
    for (const char* name : {"a", "b"})
        std::filesystem::create_directory(root / name);
    std::ofstream(root / "a" / "s2") << "2";
    std::ofstream(root / "a" / "s10") << "10";
    std::ofstream(root / "b" / "s10") << "10";
    std::ofstream(root / "b" / "s2") << "2";
    Provenance p;
    p.add_input(root / "a");
    p.add_input(root / "b");
    EXPECT_EQ(p.inputs[0].sha256, p.inputs[1].sha256);
    EXPECT_EQ(p.inputs[0].size_bytes, 3u);
    std::ofstream(root / "b" / "s2") << "changed";
    p.add_input(root / "b");
    EXPECT_NE(p.inputs[0].sha256, p.inputs[2].sha256);
}
