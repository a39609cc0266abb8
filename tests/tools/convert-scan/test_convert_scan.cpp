// SPDX-License-Identifier: GPL-3.0-or-later
// convert-scan from the command line: float and signed reconstructions in, micrometre voxels
// through VDB, masks and labels out as TIFF, MetaImage and NRRD.
#include "test_support.hpp"
#include "volume/roi.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiffio.h>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

/// A float32 multipage TIFF as a reconstruction program writes it: ImageJ's description with a
/// micrometre unit and z spacing, negative attenuation values included.
void write_float_reconstruction(const fs::path& file, int nx, int ny, int nz) {
    TIFF* t = TIFFOpen(file.string().c_str(), "w");
    ASSERT_NE(t, nullptr);
    std::vector<float> row(static_cast<std::size_t>(nx));
    for (int z = 0; z < nz; ++z) {
        TIFFSetField(t, TIFFTAG_IMAGEWIDTH, std::uint32_t(nx));
        TIFFSetField(t, TIFFTAG_IMAGELENGTH, std::uint32_t(ny));
        TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, std::uint16_t{32});
        TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, std::uint16_t{SAMPLEFORMAT_IEEEFP});
        TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t{1});
        TIFFSetField(t, TIFFTAG_PHOTOMETRIC, std::uint16_t{PHOTOMETRIC_MINISBLACK});
        TIFFSetField(t, TIFFTAG_XRESOLUTION, 1.0f); // 1 pixel per micron
        TIFFSetField(t, TIFFTAG_YRESOLUTION, 1.0f);
        TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, std::uint16_t{RESUNIT_NONE});
        if (z == 0)
            TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION,
                         "ImageJ=1.54f\nimages=4\nslices=4\nunit=micron\nspacing=1\n");
        for (int y = 0; y < ny; ++y) {
            for (int x = 0; x < nx; ++x)
                row[static_cast<std::size_t>(x)] = -0.5f + 0.01f * static_cast<float>(x + y + z);
            ASSERT_GE(TIFFWriteScanline(t, row.data(), std::uint32_t(y), 0), 0);
        }
        ASSERT_TRUE(TIFFWriteDirectory(t));
    }
    TIFFClose(t);
}

} // namespace

TEST(ConvertScanTool, FloatReconstructionWithMicrometreVoxelsThroughVdb) {
    const auto dir = test::scratch_dir();
    write_float_reconstruction(dir / "rec.tif", 9, 7, 4);
    const auto r =
        test::run_tool("convert-scan", {(dir / "rec.tif").string(), (dir / "rec.vdb").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("float32 intensities in"), std::string::npos) << r.err;
    const auto tiff = volume::read_scan(dir / "rec.tif");
    const auto vdb = volume::read_scan(dir / "rec.vdb");
    EXPECT_EQ(vdb.gray.values, tiff.gray.values);
    EXPECT_EQ(vdb.gray.voxel_size_m, (std::array<double, 3>{1e-6, 1e-6, 1e-6}));
    EXPECT_EQ(tiff.gray.voxel_size_m, vdb.gray.voxel_size_m);
}

TEST(ConvertScanTool, MaskAndLabelGridsToTiffMetaImageAndNrrd) {
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint8_t> labels({6, 5, 4}, {2e-6, 2e-6, 3e-6});
    for (std::size_t i = 0; i < labels.size(); ++i)
        labels.values[i] = static_cast<std::uint8_t>((i * 31) % 4);
    volume::Volume<std::uint8_t> mask = labels;
    for (auto& x : mask.values)
        x = x == 3;
    volume::VdbWriter w(R"({"tool":"test"})");
    w.add_labels("phases", labels);
    w.add_mask("pores", mask);
    volume::Volume<std::int32_t> ids(labels.dims, labels.voxel_size_m);
    for (std::size_t i = 0; i < ids.size(); ++i)
        ids.values[i] = static_cast<std::int32_t>((i * 7919) % 1000);
    w.add_ids("aggregate_ids", ids);
    w.write(dir / "in.vdb");
    // Ids beyond 255 leave as integers, not 8-bit codes.
    for (const char* ext : {".tif", ".mhd", ".nrrd"}) {
        const auto out = dir / (std::string("ids") + ext);
        const auto r = test::run_tool(
            "convert-scan", {(dir / "in.vdb").string(), out.string(), "--grid", "aggregate_ids"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(volume::read_id_volume(out).values, ids.values) << ext;
    }
    for (const auto& [grid, expected] : {std::pair{"phases", &labels}, std::pair{"pores", &mask}})
        for (const char* ext : {".tif", ".mhd", ".nrrd"}) {
            const auto out = dir / (std::string(grid) + ext);
            SCOPED_TRACE(out.string());
            const auto r = test::run_tool(
                "convert-scan", {(dir / "in.vdb").string(), out.string(), "--grid", grid, "-q"});
            ASSERT_EQ(r.exit_code, 0) << r.err;
            const auto back = volume::read_scan(out);
            ASSERT_EQ(back.gray.dims, expected->dims);
            EXPECT_TRUE(std::equal(expected->values.begin(), expected->values.end(),
                                   back.gray.values.begin()));
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(back.gray.voxel_size_m[a], expected->voxel_size_m[a], 1e-18);
        }
    const auto again = test::run_tool(
        "convert-scan", {(dir / "in.vdb").string(), (dir / "x.vdb").string(), "--grid", "pores"});
    EXPECT_EQ(again.exit_code, 2);
    EXPECT_FALSE(fs::exists(dir / "x.vdb"));
}

TEST(ConvertScanTool, RoiAndBinningCutBinAndRecordTheBox) {
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint16_t> v({10, 9, 8}, {1e-4, 1e-4, 2e-4});
    for (std::size_t i = 0; i < v.size(); ++i)
        v.values[i] = static_cast<std::uint16_t>((i * 7919) % 4000);
    fs::create_directory(dir / "scan");
    volume::write_tiff_slices(dir / "scan", v, 16, "");
    const auto r = test::run_tool(
        "convert-scan", {(dir / "scan").string(), (dir / "roi.vdb").string(), "--roi",
                         "2:8,1:7,2:6", "--bin", "2", "--report", (dir / "r.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const volume::Box box{{2, 1, 2}, {8, 7, 6}};
    const auto expected = volume::bin(volume::crop(v, box), 2);
    const auto out = volume::read_scan(dir / "roi.vdb");
    EXPECT_EQ(out.gray.dims, (volume::Dims{3, 3, 2}));
    EXPECT_EQ(out.gray.values, expected.values);
    EXPECT_NEAR(out.gray.voxel_size_m[0], 2e-4, 1e-12);
    EXPECT_NEAR(out.gray.voxel_size_m[2], 4e-4, 1e-12);
    const auto report = nlohmann::json::parse(test::read_file(dir / "r.json"));
    EXPECT_EQ(report.at("roi_voxels"), "2:8,1:7,2:6");
    EXPECT_EQ(report.at("binning"), 2);
    EXPECT_EQ(report.at("source_dims"), (std::vector<int>{10, 9, 8}));
    const auto origin = report.at("source_origin_m").get<std::vector<double>>();
    EXPECT_NEAR(origin[0], 2e-4, 1e-12);
    EXPECT_NEAR(origin[1], 1e-4, 1e-12);
    EXPECT_NEAR(origin[2], 4e-4, 1e-12);
    const auto grids = volume::list_vdb_grids(dir / "roi.vdb");
    ASSERT_EQ(grids.size(), 1u);
    EXPECT_EQ(grids[0].metadata.strings.at("roi_voxels"), "2:8,1:7,2:6");
    EXPECT_NEAR(grids[0].metadata.numbers.at("source_origin_z_m"), 4e-4, 1e-12);
}

// The box in mm is the box in voxels it rounds to: 0.2-0.8 mm of 0.1 mm voxels along x.
TEST(ConvertScanTool, ABoxInMillimetresCutsAsItsVoxels) {
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint16_t> v({10, 9, 8}, {1e-4, 1e-4, 2e-4});
    for (std::size_t i = 0; i < v.size(); ++i)
        v.values[i] = static_cast<std::uint16_t>((i * 7919) % 4000);
    volume::write_multipage_tiff(dir / "scan.tif", v, 16, "");
    const auto r = test::run_tool(
        "convert-scan", {(dir / "scan.tif").string(), (dir / "mm.mhd").string(), "--roi-mm",
                         "0.2:0.8,0.1:,0.4:1.2", "--report", (dir / "r.json").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto out = volume::read_scan(dir / "mm.mhd");
    EXPECT_EQ(out.gray.values, volume::crop(v, {{2, 1, 2}, {8, 9, 6}}).values);
    const auto report = nlohmann::json::parse(test::read_file(dir / "r.json"));
    EXPECT_EQ(report.at("roi_voxels"), "2:8,1:9,2:6");
    EXPECT_EQ(report.at("roi_mm"), "0.2:0.8,0.1:,0.4:1.2");
    // A MetaImage is read whole once, then cut to the same box.
    volume::write_mhd(dir / "scan.mhd", dir / "scan.raw", "scan.raw", v, 16);
    const auto m =
        test::run_tool("convert-scan", {(dir / "scan.mhd").string(), (dir / "mm2.mhd").string(),
                                        "--roi-mm", "0.2:0.8,0.1:,0.4:1.2", "-q"});
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_EQ(volume::read_scan(dir / "mm2.mhd").gray.values, out.gray.values);
    const auto both =
        test::run_tool("convert-scan", {(dir / "scan.tif").string(), (dir / "no.mhd").string(),
                                        "--roi-mm", "0:1,:,:", "--roi", "0:5,:,:"});
    EXPECT_EQ(both.exit_code, 2) << both.err;
    EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
    EXPECT_FALSE(fs::exists(dir / "no.mhd"));
}

TEST(ConvertScanTool, BadBoxesAndFactorsAreOneLineErrors) {
    const auto dir = test::scratch_dir();
    volume::Volume<std::uint16_t> v({6, 6, 4}, {1e-4, 1e-4, 1e-4}, 100);
    volume::write_multipage_tiff(dir / "scan.tif", v, 16, "");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--roi", "3:3,:,:"}, "the x range 3:3 is empty"},
        {{"--roi", ":,:,2:9"}, "reaches past the scan, which has 4 voxels along z"},
        {{"--roi", ":,:"}, "expected x0:x1,y0:y1,z0:z1"},
        {{"--bin", "0"}, "--bin: must be a finite number > 0"},
        {{"--bin", "-3"}, "--bin: must be a finite number > 0"},
        {{"--bin", "1.5"}, "--bin"},
        {{"--bin", "5"}, "larger than the 4 voxels along z"},
        {{"--roi", ":,:,1:4", "--bin", "2"}, "the 3 voxels along z are not a multiple of 2"},
        {{"--ring-centre", "3", "3"}, "need --remove-rings"},
        {{"--remove-rings", "--ring-window", "4"}, "must be odd and at least 3, not 4"},
        {{"--remove-rings", "--ring-slab", "2"}, "an odd number of slices, not 2"},
        {{"--remove-rings", "--ring-centre", "3", "40"}, "more than a slice's width away"},
        {{"--remove-rings", "--ring-centre", "3", "nan"}, "--ring-centre"}};
    for (const auto& [args, message] : cases) {
        std::vector<std::string> a = {(dir / "scan.tif").string(), (dir / "out.vdb").string()};
        a.insert(a.end(), args.begin(), args.end());
        const auto r = test::run_tool("convert-scan", a);
        SCOPED_TRACE(args.back());
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.vdb"));
    }
}
