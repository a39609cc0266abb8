#include "cli/atomic_output.hpp"
#include "core/error.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>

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

TEST(AtomicOutput, DirectoriesReplaceThePreviousOne) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "slices");
    std::ofstream(dir / "slices" / "stale.tif") << "x";
    cli::AtomicOutput out(dir / "slices", true);
    std::ofstream(out.temp_path() / "new.tif") << "y";
    out.commit();
    EXPECT_FALSE(fs::exists(dir / "slices" / "stale.tif"));
    EXPECT_TRUE(fs::exists(dir / "slices" / "new.tif"));
}

TEST(AtomicOutput, UnwritableDestinationsAreInputErrors) {
    const auto dir = test::scratch_dir();
    EXPECT_THROW(cli::AtomicOutput(dir / "no" / "such" / "dir.h5"), InputError);
    fs::create_directory(dir / "isdir");
    EXPECT_THROW(cli::AtomicOutput(dir / "isdir"), InputError);
    EXPECT_THROW(cli::AtomicOutput(""), InputError);
}
