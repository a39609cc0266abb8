// SPDX-License-Identifier: GPL-3.0-or-later
// Never lose a user's data, never leave a corrupt output: directory outputs keep what is at
// their path, a failed write leaves no file under the final name, outputs onto devices,
// inputs or each other are refused, and a signal leaves no temporaries.
#include "test_support.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

/// A small phantom scan (.mhd + .raw) and its truth in `dir`.
void small_phantom(const fs::path& dir) {
    const auto r =
        test::run_tool("make-phantom", {"-q", "--size", "24", "-o", (dir / "s.mhd").string(), "-t",
                                        (dir / "t.vdb").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
}

/// One failed run: status 1, one error line (the last, after the lines OpenCV and libtiff print
/// unasked when `library_noise`), nothing under `output`, no temporaries beside it.
void expect_failed_without_output(const test::CommandResult& r, const fs::path& output,
                                  bool library_noise = false) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    const auto error = r.err.rfind(": error: ");
    EXPECT_NE(error, std::string::npos) << r.err;
    if (library_noise)
        EXPECT_EQ(r.err.find('\n', error), r.err.size() - 1) << r.err;
    else
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.find("wrote"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output)) << output;
    EXPECT_TRUE(test::leftover_temporaries(output.parent_path()).empty());
}

/// slice_0003.tif, as make-phantom and convert-scan name a slice.
std::string fmt_slice(int z) {
    std::string digits = std::to_string(z);
    return "slice_" + std::string(4 - digits.size(), '0') + digits + ".tif";
}

/// A text packing of `n` spheres on a grid.
fs::path text_packing(const fs::path& dir, int n) {
    std::ofstream out(dir / "p.csv");
    for (int i = 0; i < n; ++i)
        out << (i % 20) * 2e-3 << ' ' << (i / 20 % 20) * 2e-3 << ' ' << i / 400 * 2e-3 << " 1e-3\n";
    return dir / "p.csv";
}

} // namespace

TEST(OutputSafety, MakePhantomSliceDirectoryKeepsWhatIsThere) {
    const auto dir = test::scratch_dir();
    const std::string truth = (dir / "t.vdb").string();
    test::expect_directory_output_keeps_what_is_there(
        "make-phantom",
        [&](const std::string& out) {
            return std::vector<std::string>{"-q", "--size", "16", "-o", out, "-t", truth};
        },
        dir);
    EXPECT_EQ(test::run_tool("tomodem-info", {(dir / "mine").string()}).exit_code, 0);
}

TEST(OutputSafety, ConvertScanSliceDirectoryKeepsWhatIsThere) {
    const auto dir = test::scratch_dir();
    small_phantom(dir);
    const std::string scan = (dir / "s.mhd").string();
    test::expect_directory_output_keeps_what_is_there(
        "convert-scan",
        [&](const std::string& out) {
            return std::vector<std::string>{"-q", scan, out};
        },
        dir);
    EXPECT_EQ(test::run_tool("tomodem-info", {(dir / "mine").string()}).exit_code, 0);
}

namespace {

/// The names in `dir`, sorted.
std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

} // namespace

TEST(OutputSafety, AForcedSliceDirectoryHoldsNoStaleSlicesOfAnEarlierRun) {
    // A reader takes every slice of a directory: slices 8..15 of an earlier, longer run left
    // beside the new 8 would make a 16-slice scan of two specimens.
    const auto dir = test::scratch_dir();
    small_phantom(dir);
    const auto scan = dir / "scan";
    const auto phantom = [&](const std::string& slices) {
        return test::run_tool("make-phantom",
                              {"-q", "--size", "16", "--slices", slices, "-o", scan.string(), "-t",
                               (dir / "t2.vdb").string(), "--force"});
    };
    const auto convert = [&](const fs::path& from) {
        return test::run_tool("convert-scan", {"-q", from.string(), scan.string(), "--force"});
    };
    ASSERT_EQ(phantom("16").exit_code, 0);
    for (const char* user : {"notes.txt", "slice_0020.tif.bak", "slice_01.tif"})
        std::ofstream(scan / user) << "mine\n";
    std::vector<std::string> expected = {"notes.txt", "scan.json", "slice_01.tif",
                                         "slice_0020.tif.bak"};
    for (int z = 0; z < 8; ++z)
        expected.push_back(fmt_slice(z));
    std::sort(expected.begin(), expected.end());
    {
        const auto r = phantom("8");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(names_in(scan), expected);
    }
    // convert-scan the same way: the 24 slices of the .mhd, then the 4 of a shorter scan.
    fs::remove(scan / "slice_01.tif"); // a user's slice would (rightly) make the scan unreadable
    expected.erase(std::find(expected.begin(), expected.end(), "slice_01.tif"));
    ASSERT_EQ(convert(dir / "s.mhd").exit_code, 0);
    EXPECT_EQ(names_in(scan).size(), expected.size() + 16);
    ASSERT_EQ(test::run_tool("make-phantom",
                             {"-q", "--size", "16", "--slices", "4", "-o",
                              (dir / "short.mhd").string(), "-t", (dir / "t3.vdb").string()})
                  .exit_code,
              0);
    ASSERT_EQ(convert(dir / "short.mhd").exit_code, 0);
    expected.erase(
        std::remove_if(expected.begin(), expected.end(),
                       [](const std::string& n) { return n >= fmt_slice(4) && n <= fmt_slice(7); }),
        expected.end());
    EXPECT_EQ(names_in(scan), expected);
    const auto info = test::run_tool("tomodem-info", {scan.string()});
    EXPECT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("16x16x4 voxels"), std::string::npos) << info.out;
}

TEST(OutputSafety, AFailedHdf5PackingWriteLeavesNoFile) {
    const auto dir = test::scratch_dir();
    const auto in = text_packing(dir, 4000);
    const auto out = dir / "p.h5";
    expect_failed_without_output(test::run_tool_with_file_size_limit(
                                     16384, "import-packing", {"-q", in.string(), out.string()}),
                                 out);
    ASSERT_EQ(test::run_tool("import-packing", {"-q", in.string(), out.string()}).exit_code, 0);
    ASSERT_GT(fs::file_size(out), 16384u); // the limit did cut the file short
}

TEST(OutputSafety, AFailedTextPackingWriteLeavesNoFile) {
    const auto dir = test::scratch_dir();
    const auto h5 = dir / "p.h5";
    ASSERT_EQ(
        test::run_tool("import-packing", {"-q", text_packing(dir, 4000).string(), h5.string()})
            .exit_code,
        0);
    const auto out = dir / "back.csv";
    expect_failed_without_output(test::run_tool_with_file_size_limit(
                                     16384, "import-packing", {"-q", h5.string(), out.string()}),
                                 out);
}

TEST(OutputSafety, AFailedVdbWriteLeavesNoFile) {
    const auto dir = test::scratch_dir();
    small_phantom(dir);
    const auto out = dir / "gray.vdb";
    expect_failed_without_output(
        test::run_tool_with_file_size_limit(8192, "convert-scan",
                                            {"-q", (dir / "s.mhd").string(), out.string()}),
        out);
    ASSERT_EQ(
        test::run_tool("convert-scan", {"-q", (dir / "s.mhd").string(), out.string()}).exit_code,
        0);
    ASSERT_GT(fs::file_size(out), 8192u);
}

TEST(OutputSafety, AFailedSliceOrRawWriteLeavesNoOutput) {
    const auto dir = test::scratch_dir();
    // Slices of 64 x 64 noisy voxels are above the limit; stderr stays below it.
    const auto r =
        test::run_tool("make-phantom", {"-q", "--size", "64", "-o", (dir / "s.mhd").string(), "-t",
                                        (dir / "t.vdb").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const std::string name : {"slices", "copy.mhd", "pages.tif"}) {
        const auto out = dir / name;
        expect_failed_without_output(
            test::run_tool_with_file_size_limit(2048, "convert-scan",
                                                {"-q", (dir / "s.mhd").string(), out.string()}),
            out, name != "copy.mhd");
        EXPECT_FALSE(fs::exists(dir / "copy.raw"));
    }
}

TEST(OutputSafety, AFailedReportWriteLeavesNoFile) {
    const auto dir = test::scratch_dir();
    small_phantom(dir);
    const auto report = dir / "r.json";
    expect_failed_without_output(
        test::run_tool_with_file_size_limit(
            256, "tomodem-info", {"-q", (dir / "t.vdb").string(), "--report", report.string()}),
        report);
}

TEST(OutputSafety, OutputsOntoDevicesAndFifosAreRefused) {
    const auto dir = test::scratch_dir();
    small_phantom(dir);
    const auto in = text_packing(dir, 10);
    // A private null device when allowed (as root), else a FIFO: /dev itself is never at risk.
    const auto node = dir / "node.vdb";
    const bool device = ::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
    ASSERT_TRUE(device || ::mkfifo(node.c_str(), 0666) == 0);
    const auto type = fs::status(node).type();
    for (const auto& [tool, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"import-packing", {in.string(), node.string()}},
             {"convert-scan", {(dir / "s.mhd").string(), node.string()}},
             {"make-phantom",
              {"--size", "16", "-o", (dir / "x.mhd").string(), "-t", node.string()}},
             {"tomodem-info", {(dir / "t.vdb").string(), "--report", node.string()}}}) {
        const auto r = test::run_tool(tool, args);
        EXPECT_EQ(r.exit_code, 2) << tool << ": " << r.err;
        EXPECT_NE(r.err.find("it is a device, FIFO or socket, not a regular file"),
                  std::string::npos)
            << tool << ": " << r.err;
        EXPECT_EQ(fs::status(node).type(), type) << tool;
    }
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(OutputSafety, AnOutputThatIsAnInputIsRefused) {
    const auto dir = test::scratch_dir();
    small_phantom(dir);
    const auto before = fs::file_size(dir / "t.vdb");
    for (const auto& [tool, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"convert-scan", {(dir / "t.vdb").string(), (dir / "." / "t.vdb").string()}},
             {"tomodem-info", {(dir / "t.vdb").string(), "--report", (dir / "t.vdb").string()}}}) {
        const auto r = test::run_tool(tool, args);
        EXPECT_EQ(r.exit_code, 2) << tool << ": " << r.err;
        EXPECT_NE(r.err.find("is also an"), std::string::npos) << tool << ": " << r.err;
        EXPECT_EQ(fs::file_size(dir / "t.vdb"), before) << tool;
    }
    const auto in = text_packing(dir, 10);
    const auto r = test::run_tool("import-packing", {in.string(), in.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is also an"), std::string::npos) << r.err;
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(OutputSafety, TwoOutputsOnOnePathAreRefused) {
    const auto dir = test::scratch_dir();
    const auto in = text_packing(dir, 10);
    for (const auto& [tool, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"make-phantom",
              {"--size", "16", "-o", (dir / "a.mhd").string(), "-t", (dir / "a.mhd").string()}},
             {"make-phantom",
              {"--size", "16", "-o", (dir / "a.mhd").string(), "-t", (dir / "a.raw").string()}},
             {"import-packing",
              {in.string(), (dir / "o.h5").string(), "--report", (dir / "o.h5").string()}}}) {
        const auto r = test::run_tool(tool, args);
        EXPECT_EQ(r.exit_code, 2) << tool << ": " << r.err;
        EXPECT_NE(r.err.find("is given for two outputs of this run"), std::string::npos)
            << tool << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "a.mhd"));
    EXPECT_FALSE(fs::exists(dir / "o.h5"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(OutputSafety, SignalsLeaveNoTemporaries) {
    const auto dir = test::scratch_dir();
    test::expect_signals_leave_no_temporaries(
        "make-phantom",
        {"--size", "160", "-o", (dir / "slices").string(), "-t", (dir / "t.vdb").string()}, dir);
    // A scan big enough that reading and writing it outlast the signal.
    const auto input = dir / "input";
    fs::create_directory(input);
    ASSERT_EQ(
        test::run_tool("make-phantom", {"-q", "--size", "160", "-o", (input / "s.mhd").string(),
                                        "-t", (input / "t.vdb").string()})
            .exit_code,
        0);
    for (const char* out : {"out.vdb", "out_slices"})
        test::expect_signals_leave_no_temporaries(
            "convert-scan", {(input / "s.mhd").string(), (dir / out).string()}, dir);
}
