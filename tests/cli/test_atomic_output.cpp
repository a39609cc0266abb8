// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/atomic_output.hpp"
#include "core/error.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <climits>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace tomodem;
namespace fs = std::filesystem;

TEST(AtomicOutput, NothingAppearsUntilCommit) {
    const auto dir = test::scratch_dir();
    {
        cli::AtomicOutput out(dir / "result.h5");
        EXPECT_EQ(out.temp_path().extension(), ".h5");
        std::ofstream(out.temp_path()) << "data";
        EXPECT_FALSE(fs::exists(dir / "result.h5"));
        out.commit();
    }
    EXPECT_TRUE(fs::exists(dir / "result.h5"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(AtomicOutput, AbandonedOutputLeavesNothingAndKeepsTheOldFile) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "result.txt") << "old";
    {
        cli::AtomicOutput out(dir / "result.txt");
        std::ofstream(out.temp_path()) << "half-written";
    }
    std::ifstream in(dir / "result.txt");
    std::string content;
    in >> content;
    EXPECT_EQ(content, "old");
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(AtomicOutput, ANewDirectoryAppearsWhole) {
    const auto dir = test::scratch_dir();
    {
        cli::AtomicOutput out(dir / "slices", true);
        std::ofstream(out.temp_path() / "a.tif") << "y";
        EXPECT_FALSE(fs::exists(dir / "slices"));
        out.commit();
    }
    EXPECT_TRUE(fs::exists(dir / "slices" / "a.tif"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    EXPECT_TRUE(test::leftover_temporaries(dir / "slices").empty());
}

TEST(AtomicOutput, ANonEmptyDirectoryIsRefusedUnlessForcedAndThenKeepsOtherFiles) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "slices");
    std::ofstream(dir / "slices" / "notes.txt") << "mine";
    std::ofstream(dir / "slices" / "new.tif") << "old";
    EXPECT_THROW(cli::AtomicOutput(dir / "slices", true), InputError);
    {
        cli::AtomicOutput out(dir / "slices", true, true);
        std::ofstream(out.temp_path() / "new.tif") << "new";
        out.commit();
    }
    std::string notes, tif;
    std::ifstream(dir / "slices" / "notes.txt") >> notes;
    std::ifstream(dir / "slices" / "new.tif") >> tif;
    EXPECT_EQ(notes, "mine");
    EXPECT_EQ(tif, "new");
    EXPECT_TRUE(test::leftover_temporaries(dir / "slices").empty());
}

TEST(AtomicOutput, ForcedIntoADirectoryItRemovesOnlyItsOwnStaleFiles) {
    const auto dir = test::scratch_dir();
    const auto own = [](const std::string& name) { return name.rfind("s_", 0) == 0; };
    // An earlier run wrote s_0 .. s_4; this one writes s_0 .. s_1.
    fs::create_directory(dir / "slices");
    for (int k = 0; k < 5; ++k)
        std::ofstream(dir / "slices" / ("s_" + std::to_string(k))) << "old";
    for (const char* user : {"notes.txt", "x_s_9"})
        std::ofstream(dir / "slices" / user) << "mine";
    fs::create_directory(dir / "slices" / "s_sub"); // a directory is never removed
    {
        cli::AtomicOutput out(dir / "slices", true, true);
        out.remove_stale(own);
        for (int k = 0; k < 2; ++k)
            std::ofstream(out.temp_path() / ("s_" + std::to_string(k))) << "new";
        // Nothing goes before the commit: an abandoned run leaves the old slices.
        EXPECT_TRUE(fs::exists(dir / "slices" / "s_4"));
        out.commit();
    }
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir / "slices"))
        left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"notes.txt", "s_0", "s_1", "s_sub", "x_s_9"}));
    std::string s0;
    std::ifstream(dir / "slices" / "s_0") >> s0;
    EXPECT_EQ(s0, "new");

    // Without remove_stale, a forced run keeps every file it does not write.
    {
        cli::AtomicOutput out(dir / "slices", true, true);
        std::ofstream(out.temp_path() / "s_7") << "new";
        out.commit();
    }
    EXPECT_TRUE(fs::exists(dir / "slices" / "s_0"));
}

TEST(AtomicOutput, AnAbandonedDirectoryOutputLeavesTheExistingOneAlone) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "slices");
    {
        cli::AtomicOutput out(dir / "slices", true);
        std::ofstream(out.temp_path() / "a.tif") << "y";
    }
    EXPECT_TRUE(fs::is_directory(dir / "slices"));
    EXPECT_TRUE(fs::is_empty(dir / "slices"));
}

TEST(AtomicOutput, AFileWhereADirectoryIsExpectedIsKept) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "slices") << "mine";
    EXPECT_THROW(cli::AtomicOutput(dir / "slices", true, true), InputError);
    EXPECT_TRUE(fs::is_regular_file(dir / "slices"));
}

TEST(AtomicOutput, TwoOutputsOnOnePathAreRefused) {
    const auto dir = test::scratch_dir();
    cli::AtomicOutput first(dir / "r.h5");
    EXPECT_THROW(cli::AtomicOutput(dir / "." / "r.h5"), InputError);
    EXPECT_NO_THROW(cli::AtomicOutput(dir / "s.h5"));
}

TEST(AtomicOutput, TheTemporaryNeverReusesAnExistingFile) {
    const auto dir = test::scratch_dir();
    const auto taken = dir / (".r.tmp-" + std::to_string(::getpid()) + ".h5");
    std::ofstream(taken) << "mine";
    {
        cli::AtomicOutput out(dir / "r.h5");
        EXPECT_NE(out.temp_path(), taken);
    }
    std::string content;
    std::ifstream(taken) >> content;
    EXPECT_EQ(content, "mine");
}

TEST(AtomicOutput, ASymbolicLinkIsWrittenThroughAndKept) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "real.txt") << "old";
    fs::create_symlink("real.txt", dir / "link.txt");
    {
        cli::AtomicOutput out(dir / "link.txt");
        std::ofstream(out.temp_path()) << "new";
        out.commit();
    }
    EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
    std::string content;
    std::ifstream(dir / "real.txt") >> content;
    EXPECT_EQ(content, "new");
}

TEST(AtomicOutput, AnOutputThatIsAnInputIsRefused) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "in.h5") << "input";
    cli::note_input(dir / "in.h5");
    EXPECT_THROW(cli::AtomicOutput(dir / "." / "in.h5"), InputError);
    cli::AtomicOutput out(dir / "out.h5");
    EXPECT_THROW(cli::note_input(dir / "out.h5"), InputError);
}

TEST(AtomicOutput, UnwritableDestinationsAreInputErrors) {
    const auto dir = test::scratch_dir();
    EXPECT_THROW(cli::AtomicOutput(dir / "no" / "such" / "dir.h5"), InputError);
    fs::create_directory(dir / "isdir");
    EXPECT_THROW(cli::AtomicOutput(dir / "isdir"), InputError);
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    EXPECT_THROW(cli::AtomicOutput(dir / "fifo"), InputError);
    EXPECT_EQ(fs::status(dir / "fifo").type(), fs::file_type::fifo);
    EXPECT_THROW(cli::AtomicOutput(""), InputError);
}

TEST(AtomicOutput, NamesUpToTheFileSystemsLimitAreWritten) {
    const auto dir = test::scratch_dir();
    std::string accents;
    for (int k = 0; k < 125; ++k)
        accents += "\xc3\xa9"; // é, two bytes
    for (const std::string& name : {std::string(251, 'a') + ".csv", std::string(255, 'b'),
                                    accents + ".h5", std::string(240, 'c') + ".tar.gz"}) {
        {
            cli::AtomicOutput out(dir / name);
            EXPECT_LE(out.temp_path().filename().string().size(), std::size_t{NAME_MAX});
            if (fs::path(name).has_extension()) {
                EXPECT_EQ(out.temp_path().extension(), fs::path(name).extension());
            }
            std::ofstream(out.temp_path()) << "data";
            out.commit();
        }
        EXPECT_TRUE(fs::exists(dir / name)) << name.size();
        EXPECT_TRUE(test::leftover_temporaries(dir).empty());
        cli::AtomicOutput directory(dir / (name + "-d").substr(1), true);
        EXPECT_LE(directory.temp_path().filename().string().size(), std::size_t{NAME_MAX});
    }
}
