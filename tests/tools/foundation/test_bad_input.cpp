// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input to the foundation's readers, through the tools: each case checks the exit status,
// the one-line message, and that no output (not even a temporary) is left behind.
#include "packing/packing.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

void expect_rejected(const std::string& tool, const std::vector<std::string>& args,
                     const fs::path& output, const std::string& fragment) {
    const auto r = test::run_tool(tool, args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output)) << output;
    EXPECT_TRUE(test::leftover_temporaries(output.parent_path()).empty());
}

void write_slice(const fs::path& p, int width, int type) {
    cv::imwrite(p.string(), cv::Mat(4, width, type, cv::Scalar(7)));
}

} // namespace

TEST(BadInput, MissingFile) {
    const auto dir = test::scratch_dir();
    expect_rejected("convert-scan", {(dir / "absent").string(), (dir / "o.mhd").string()},
                    dir / "o.mhd", "does not exist");
}

TEST(BadInput, EmptyDirectory) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "empty");
    expect_rejected("convert-scan", {(dir / "empty").string(), (dir / "o.mhd").string()},
                    dir / "o.mhd", "holds no .tif");
}

TEST(BadInput, SlicesOfDifferentSizes) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "s");
    write_slice(dir / "s" / "a1.tif", 5, CV_16UC1);
    write_slice(dir / "s" / "a2.tif", 6, CV_16UC1);
    expect_rejected("convert-scan",
                    {(dir / "s").string(), (dir / "o.mhd").string(), "--voxel-size", "1e-4"},
                    dir / "o.mhd", "a2.tif' is 6x4 pixels");
}

TEST(BadInput, MixedBitDepths) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "s");
    write_slice(dir / "s" / "a1.tif", 5, CV_16UC1);
    write_slice(dir / "s" / "a2.tif", 5, CV_8UC1);
    expect_rejected("convert-scan",
                    {(dir / "s").string(), (dir / "o.mhd").string(), "--voxel-size", "1e-4"},
                    dir / "o.mhd", "is uint8 but the first slice is uint16");
}

TEST(BadInput, TruncatedRaw) {
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint16_t> v({8, 8, 8}, {1e-4, 1e-4, 1e-4}, 100);
    volume::write_mhd(dir / "v.mhd", dir / "v.raw", "v.raw", v, 16);
    fs::resize_file(dir / "v.raw", 1000);
    expect_rejected("convert-scan", {(dir / "v.mhd").string(), (dir / "o.vdb").string()},
                    dir / "o.vdb", "is truncated: 1024 bytes");
}

TEST(BadInput, WrongMhdKey) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "v.mhd") << "NDims = 3\nDimSize = 2 2 2\nElementTyp = MET_UCHAR\n"
                                    "ElementDataFile = v.raw\n";
    expect_rejected("convert-scan", {(dir / "v.mhd").string(), (dir / "o.vdb").string()},
                    dir / "o.vdb", "line 3: unknown MetaImage key 'ElementTyp'");
}

TEST(BadInput, CorruptVdb) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "v.vdb") << "garbage that is no VDB";
    expect_rejected("convert-scan", {(dir / "v.vdb").string(), (dir / "o.mhd").string()},
                    dir / "o.mhd", "not a readable VDB file");
}

TEST(BadInput, Hdf5WithoutARequiredDataset) {
    const auto dir = test::scratch_dir();
    packing::Packing p;
    p.box = {{0, 0, 0}, {1, 1, 1}};
    p.add({0.5, 0.5, 0.5}, 0.1);
    packing::write_packing(dir / "p.h5", p, "{}");
    const hid_t f = H5Fopen((dir / "p.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/spheres/id", H5P_DEFAULT);
    H5Fclose(f);
    expect_rejected("import-packing", {(dir / "p.h5").string(), (dir / "o.csv").string()},
                    dir / "o.csv", "missing dataset '/spheres/id'");
}

TEST(BadInput, NanAndNegativeRadii) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "neg.txt") << "0 0 0 1\n1 1 1 -0.5\n";
    expect_rejected("import-packing", {(dir / "neg.txt").string(), (dir / "o.h5").string()},
                    dir / "o.h5", "line 2: radius -0.5 is not positive");
    std::ofstream(dir / "nan.txt") << "0 0 0 nan\n";
    expect_rejected("import-packing", {(dir / "nan.txt").string(), (dir / "o.h5").string()},
                    dir / "o.h5", "line 1: 'nan' is not a finite number");
}

TEST(BadInput, UnwritableOutput) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "p.txt") << "0 0 0 1\n";
    const auto r = test::run_tool("import-packing",
                                  {(dir / "p.txt").string(), (dir / "no/such/dir/o.h5").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("directory '" + (dir / "no/such/dir").string() + "' does not exist"),
              std::string::npos)
        << r.err;
    fs::create_directory(dir / "taken");
    expect_rejected("import-packing", {(dir / "p.txt").string(), (dir / "taken").string()},
                    dir / "taken" / "nothing", "it is a directory");
}

TEST(BadInput, ScanWithoutVoxelSize) {
    const auto dir = test::scratch_dir();
    fs::create_directory(dir / "s");
    write_slice(dir / "s" / "a1.tif", 5, CV_16UC1);
    expect_rejected("convert-scan", {(dir / "s").string(), (dir / "o.mhd").string()}, dir / "o.mhd",
                    "pass --voxel-size");
}

TEST(BadInput, APackingWithoutSpheresIsDescribed) {
    const auto dir = test::scratch_dir();
    packing::Packing p;
    p.box = {{0, 0, 0}, {1, 1, 1}};
    packing::write_packing(dir / "empty.h5", p, "{}");
    const auto r = test::run_tool("tomodem-info", {(dir / "empty.h5").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("0 spheres"), std::string::npos) << r.out;
}

TEST(BadInput, EveryTruncationOfAVdbIsRefusedWithoutHugeAllocations) {
    const auto dir = test::scratch_dir();
    ASSERT_EQ(test::run_tool("make-phantom", {"-q", "--size", "16", "-o", (dir / "s.mhd").string(),
                                              "-t", (dir / "t.vdb").string()})
                  .exit_code,
              0);
    ASSERT_EQ(
        test::run_tool("convert-scan", {"-q", (dir / "s.mhd").string(), (dir / "g.vdb").string()})
            .exit_code,
        0);
    std::stringstream ss;
    ss << std::ifstream(dir / "g.vdb", std::ios::binary).rdbuf();
    const std::string bytes = ss.str();
    // Every cut in the header, then cuts through the grid data. A 1 GiB address-space cap
    // turns an allocation sized by garbage into a failure this test sees.
    std::vector<std::size_t> cuts;
    for (std::size_t n = 0; n < std::min<std::size_t>(bytes.size(), 400); n += 7)
        cuts.push_back(n);
    for (std::size_t n = 400; n < bytes.size(); n += bytes.size() / 10)
        cuts.push_back(n);
    for (const auto n : cuts) {
        std::ofstream(dir / "cut.vdb", std::ios::binary).write(bytes.data(), n);
        for (const auto& args :
             {std::vector<std::string>{"tomodem-info", (dir / "cut.vdb").string()},
              std::vector<std::string>{"convert-scan", (dir / "cut.vdb").string(),
                                       (dir / "o.mhd").string()}}) {
            const auto r =
                test::run_shell("prlimit --as=1073741824 " +
                                test::tool_command(args[0], {args.begin() + 1, args.end()}));
            EXPECT_EQ(r.exit_code, 2) << args[0] << " cut at " << n << ": " << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
                << args[0] << " cut at " << n << ": " << r.err;
        }
        EXPECT_FALSE(fs::exists(dir / "o.mhd"));
    }
}

TEST(BadInput, RunningOutOfMemoryIsOneLineSayingSo) {
    // A 1024³ phantom needs gigabytes; under a 600 MB limit its allocation fails.
    const auto dir = test::scratch_dir();
    const auto r =
        test::run_tool_with_memory_limit(600u << 20, "make-phantom",
                                         {"--size", "1024", "-o", (dir / "scan.mhd").string(), "-t",
                                          (dir / "truth.mhd").string(), "-q"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("make-phantom: error: out of memory"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    EXPECT_FALSE(fs::exists(dir / "scan.mhd"));
}

TEST(BadInput, ADamagedFileGivesOneLineAndNoLibraryDiagnostics) {
    // HDF5, libtiff, libpng and OpenCV print their own diagnostics unless told not to: each
    // damaged file must give the tool's one error line (which may quote them) and nothing else.
    const auto dir = test::scratch_dir();
    ASSERT_EQ(test::run_tool("make-phantom", {"-q", "--size", "16", "-o", (dir / "scan").string(),
                                              "-t", (dir / "t.vdb").string()})
                  .exit_code,
              0);
    ASSERT_EQ(test::run_tool("convert-scan",
                             {"-q", (dir / "scan").string(), (dir / "stack.tif").string()})
                  .exit_code,
              0);
    const auto cut_copy = [&](const fs::path& from, const fs::path& to, std::uintmax_t size) {
        fs::create_directories(to.parent_path());
        fs::copy_file(from, to, fs::copy_options::overwrite_existing);
        fs::resize_file(to, size);
        return to;
    };
    std::vector<fs::path> damaged;
    for (const std::uintmax_t size : {8u, 600u, 3000u})
        damaged.push_back(
            cut_copy(dir / "stack.tif", dir / ("stack" + std::to_string(size) + ".tif"), size));
    const auto slices = dir / "slices";
    fs::copy(dir / "scan", slices);
    cut_copy(dir / "scan" / "slice_0003.tif", slices / "slice_0003.tif", 200);
    damaged.push_back(slices);
    const auto pngs = dir / "pngs";
    fs::create_directories(pngs);
    cv::imwrite((pngs / "a0.png").string(), cv::Mat(16, 16, CV_16UC1, cv::Scalar(7)));
    cut_copy(pngs / "a0.png", pngs / "a1.png", 60);
    damaged.push_back(pngs);
    std::ofstream(dir / "p.csv") << "x_m,y_m,z_m,r_m\n0,0,0,0.001\n0.003,0,0,0.001\n";
    ASSERT_EQ(
        test::run_tool("import-packing", {"-q", (dir / "p.csv").string(), (dir / "p.h5").string()})
            .exit_code,
        0);
    for (const std::uintmax_t size :
         {std::uintmax_t{100}, std::uintmax_t{1000}, fs::file_size(dir / "p.h5") - 100})
        damaged.push_back(cut_copy(dir / "p.h5", dir / ("p" + std::to_string(size) + ".h5"), size));
    for (const auto& input : damaged) {
        for (const std::string tool : {"tomodem-info", "convert-scan"}) {
            if (tool == "convert-scan" && input.extension() == ".h5")
                continue;
            std::vector<std::string> args = {input.string()};
            if (tool == "convert-scan")
                args.push_back((dir / "out.mhd").string());
            const auto r = test::run_tool(tool, args);
            EXPECT_EQ(r.exit_code, 2) << tool << " " << input << "\n" << r.err;
            EXPECT_EQ(r.err.rfind(tool + ": error: ", 0), 0u) << tool << " " << input << "\n"
                                                              << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
                << tool << " " << input << "\n"
                << r.err;
        }
    }
}
