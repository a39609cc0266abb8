// SPDX-License-Identifier: GPL-3.0-or-later
// NRRD scans (volume/nrrd.hpp): tomodem's own files read back exactly, and files as 3D Slicer,
// ITK and pynrrd write them (detached headers, gzip, big-endian, space directions and units).
#include "core/error.hpp"
#include "test_support.hpp"
#include "volume/scan_io.hpp"

#include <cstring>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <zlib.h>

using namespace tomodem;
using namespace tomodem::volume;
namespace fs = std::filesystem;

namespace {

std::string gzipped(const std::string& bytes) {
    z_stream z{};
    // 15 + 16: a gzip stream, as NRRD's "encoding: gzip" holds.
    EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
    std::string out(deflateBound(&z, static_cast<uLong>(bytes.size())) + 32, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = static_cast<uInt>(bytes.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

Volume<std::uint16_t> random_gray(Dims d, std::array<double, 3> voxel_size_m, unsigned seed) {
    Volume<std::uint16_t> v(d, voxel_size_m);
    std::mt19937 rng(seed);
    for (auto& x : v.values)
        x = static_cast<std::uint16_t>(rng() % 65536);
    return v;
}

/// `values` as big-endian 16-bit words.
std::string big_endian(const std::vector<std::int16_t>& values) {
    std::string out;
    for (auto v : values) {
        const auto u = static_cast<std::uint16_t>(v);
        out.push_back(static_cast<char>(u >> 8));
        out.push_back(static_cast<char>(u & 0xFF));
    }
    return out;
}

/// `p` is refused with a one-line message holding `fragment` (read with a voxel size given,
/// unless `options` say otherwise).
void expect_input_error(const fs::path& p, const std::string& fragment,
                        const ScanReadOptions& options = {
                            std::array<double, 3>{1e-3, 1e-3, 1e-3}}) {
    try {
        read_scan(p, options);
        ADD_FAILURE() << "no error for " << p;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
    }
}

} // namespace

TEST(Nrrd, OurFilesReadBackExactlyWithTheirVoxelSizeAndProvenance) {
    const auto dir = test::scratch_dir();
    const auto gray = random_gray({9, 4, 6}, {2e-4, 3e-4, 5e-4}, 3);
    write_nrrd(dir / "gray.nrrd", gray, 16, R"({"tool":"test"})");
    const auto scan = read_scan(dir / "gray.nrrd");
    EXPECT_EQ(scan.format, "nrrd");
    EXPECT_EQ(scan.element_type, "uint16");
    EXPECT_EQ(scan.gray.values, gray.values);
    EXPECT_TRUE(scan.notes.empty());
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(scan.gray.voxel_size_m[a], gray.voxel_size_m[a], 1e-15);
    EXPECT_NE(test::read_file(dir / "gray.nrrd").find("# provenance: {\"tool\":\"test\"}\n"),
              std::string::npos);

    Volume<std::uint8_t> labels({5, 3, 2}, {1e-6, 1e-6, 1e-6});
    for (std::size_t i = 0; i < labels.size(); ++i)
        labels.values[i] = static_cast<std::uint8_t>(i % 4);
    write_nrrd(dir / "labels.nrrd", labels, "");
    const auto l = read_scan(dir / "labels.nrrd");
    EXPECT_EQ(l.bit_depth, 8);
    EXPECT_TRUE(std::equal(labels.values.begin(), labels.values.end(), l.gray.values.begin()));
    EXPECT_NEAR(l.gray.voxel_size_m[0], 1e-6, 1e-20);

    for (std::int32_t top : {60000, 70000}) { // 16-bit ids, then 32-bit ones
        Volume<std::int32_t> ids({4, 4, 3}, {1e-3, 1e-3, 1e-3});
        for (std::size_t i = 0; i < ids.size(); ++i)
            ids.values[i] = static_cast<std::int32_t>(i * 7 % 5 == 0 ? top : i);
        write_nrrd(dir / "ids.nrrd", ids, "");
        EXPECT_EQ(read_id_volume(dir / "ids.nrrd").values, ids.values);
    }
}

TEST(Nrrd, ADetachedGzipBigEndianHeaderWithSpaceDirectionsInMicronsReadsAsSlicerWroteIt) {
    const auto dir = test::scratch_dir();
    const std::vector<std::int16_t> values = {-1000, 0, 1, 2, 3, 4, 5, 32767, -32768, 7, 8, 9};
    std::ofstream(dir / "ct.raw.gz", std::ios::binary) << gzipped(big_endian(values));
    std::ofstream(dir / "ct.nhdr") << "NRRD0005\n# Complete NRRD file format specification at:\n"
                                      "type: short\ndimension: 3\nspace: left-posterior-superior\n"
                                      "sizes: 3 2 2\nspace directions: (12.5,0,0) (0,12.5,0) "
                                      "(0,0,25)\nkinds: domain domain domain\nendian: big\n"
                                      "encoding: gzip\nspace units: \"um\" \"um\" \"um\"\n"
                                      "space origin: (100,200,300)\nvendor:=scanner\n"
                                      "data file: ct.raw.gz\n";
    const auto scan = read_scan(dir / "ct.nhdr");
    EXPECT_EQ(scan.element_type, "int16");
    EXPECT_NEAR(scan.gray.voxel_size_m[0], 12.5e-6, 1e-18);
    EXPECT_NEAR(scan.gray.voxel_size_m[2], 25e-6, 1e-18);
    // Negative intensities are mapped onto 0..65535; the way back gives the file's values.
    ASSERT_EQ(scan.gray.values.size(), values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
        EXPECT_NEAR(scan.intensity_offset + scan.intensity_scale * scan.gray.values[i], values[i],
                    scan.intensity_scale)
            << i;
    ASSERT_TRUE(scan.file_first_voxel_centre_m);
    EXPECT_NEAR((*scan.file_first_voxel_centre_m)[1], 200e-6, 1e-18);
    bool origin_noted = false;
    for (const auto& n : scan.notes)
        origin_noted = origin_noted || n.find("space origin") != std::string::npos;
    EXPECT_TRUE(origin_noted);
}

TEST(Nrrd, SpacingsWithoutUnitsAreMillimetresAndATurnedFrameIsNoted) {
    const auto dir = test::scratch_dir();
    const float voxels[2] = {0.25f, -1.5f};
    {
        std::ofstream f(dir / "f.nrrd", std::ios::binary);
        f << "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nspacings: 0.1 0.1 0.2\n"
             "endian: little\nencoding: raw\n\n";
        f.write(reinterpret_cast<const char*>(voxels), sizeof voxels);
    }
    const auto scan = read_scan(dir / "f.nrrd");
    EXPECT_EQ(scan.element_type, "float32");
    EXPECT_NEAR(scan.gray.voxel_size_m[2], 2e-4, 1e-18);
    ASSERT_EQ(scan.notes.size(), 2u); // the unit, and the float mapping
    EXPECT_NE(scan.notes[0].find("millimetres"), std::string::npos) << scan.notes[0];

    {
        std::ofstream f(dir / "turned.nrrd", std::ios::binary);
        f << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 1 1\n"
             "space directions: (0,1,0) (-1,0,0) (0,0,1)\nspace units: \"mm\" \"mm\" \"mm\"\n"
             "encoding: raw\n\n"
          << '\x01' << '\x02';
    }
    const auto turned = read_scan(dir / "turned.nrrd");
    ASSERT_EQ(turned.notes.size(), 1u);
    EXPECT_NE(turned.notes[0].find("rotate"), std::string::npos);
    EXPECT_NEAR(turned.gray.voxel_size_m[0], 1e-3, 1e-18);
}

// A header written on Windows ends its lines with CR LF, the blank line before the data too.
TEST(Nrrd, AHeaderWithWindowsLineEndsReads) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "crlf.nrrd", std::ios::binary)
        << "NRRD0004\r\ntype: uchar\r\ndimension: 3\r\nsizes: 2 1 1\r\n"
           "spacings: 0.5 0.5 0.5\r\nunits: \"mm\" \"mm\" \"mm\"\r\nencoding: raw\r\n\r\n"
        << '\x07' << '\x09';
    const auto scan = read_scan(dir / "crlf.nrrd");
    EXPECT_EQ(scan.gray.values, (std::vector<std::uint16_t>{7, 9}));
    EXPECT_NEAR(scan.gray.voxel_size_m[0], 5e-4, 1e-18);
}

TEST(NrrdErrors, WhatIsNotSupportedOrNotWholeIsRefusedInOneLine) {
    const auto dir = test::scratch_dir();
    const auto file = [&](const std::string& name, const std::string& header,
                          const std::string& data) {
        std::ofstream(dir / name, std::ios::binary) << header << data;
        return dir / name;
    };
    const std::string head = "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 2 2 1\n";
    expect_input_error(file("a.nrrd", "NRRD9\n", ""), "not an NRRD file");
    expect_input_error(file("b.nrrd", head + "endian: little\nencoding: ascii\n\n", "1 2 3 4"),
                       "encoding 'ascii' is not supported");
    expect_input_error(file("c.nrrd", head + "encoding: raw\n\n", std::string(8, '\0')),
                       "missing field 'endian'");
    expect_input_error(file("d.nrrd", head + "endian: little\nencoding: raw\n\n", "abc"),
                       "is truncated: 8 bytes of voxel data expected, 3 found");
    expect_input_error(file("e.nrrd", head + "endian: little\nencoding: gzip\n\n",
                            gzipped(std::string(8, 'x')).substr(0, 12)),
                       "gzip data is truncated");
    expect_input_error(file("f.nrrd",
                            "NRRD0004\ntype: uint16\ndimension: 4\nsizes: 1 2 2 1\n"
                            "endian: little\nencoding: raw\n\n",
                            std::string(8, '\0')),
                       "dimension must be 3");
    expect_input_error(file("g.nrrd", head + "block size: 4\nendian: little\nencoding: raw\n\n",
                            std::string(8, '\0')),
                       "field 'block size' is not supported");
    expect_input_error(
        file("h.nhdr", head + "endian: little\nencoding: raw\ndata file: LIST\n", "x.raw\n"),
        "data file list or pattern");
    expect_input_error(file("i.nrrd",
                            "NRRD0004\ntype: double\ndimension: 3\nsizes: 1 1 1\n"
                            "endian: little\nencoding: raw\n\n",
                            std::string(8, '\0')),
                       "type 'double' is not supported");
    expect_input_error(file("j.nrrd",
                            head + "spacings: 1 1 1\nunits: \"mm\" \"parsec\" \"mm\"\n"
                                   "endian: little\nencoding: raw\n\n",
                            std::string(8, '\0')),
                       "'parsec' is not a length unit");
    // A scan without a voxel size needs --voxel-size.
    expect_input_error(
        file("k.nrrd", head + "endian: little\nencoding: raw\n\n", std::string(8, '\0')),
        "does not state its voxel size", {});
}

// The peer: teem, the NRRD format's reference implementation (Debian: teem-apps, whose `unu`
// is installed as teem-unu). It reads our files and writes them again in its own way —
// gzip, big-endian, detached — and we read what it wrote.
TEST(NrrdPeers, TeemsUnuReadsOurFilesAndWeReadWhatItWrites) {
    std::string unu = test::find_program("teem-unu");
    if (unu.empty())
        unu = test::find_program("unu");
    if (unu.empty())
        GTEST_SKIP() << "teem's unu is not installed (Debian: teem-apps)";
    const auto dir = test::scratch_dir();
    const auto gray = random_gray({7, 5, 3}, {0.25e-3, 0.25e-3, 0.5e-3}, 11);
    write_nrrd(dir / "ours.nrrd", gray, 16, R"({"tool":"test"})");
    const auto q = [](const fs::path& p) { return test::shell_quote(p.string()); };
    for (const auto& [name, options] :
         {std::pair{"gzip-big.nrrd", "-e gzip -en big"}, std::pair{"detached.nhdr", "-e raw"}}) {
        SCOPED_TRACE(name);
        const auto r = test::run_shell(test::shell_quote(unu) + " save -f nrrd " + options +
                                       " -i " + q(dir / "ours.nrrd") + " -o " + q(dir / name));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto scan = read_scan(dir / name);
        EXPECT_EQ(scan.element_type, "uint16");
        EXPECT_EQ(scan.gray.values, gray.values);
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(scan.gray.voxel_size_m[a], gray.voxel_size_m[a], 1e-15);
    }
    // unu's own reading of our header: the sizes, spacings and type it found.
    const auto head = test::run_shell(test::shell_quote(unu) + " head " + q(dir / "gzip-big.nrrd"));
    EXPECT_NE(head.out.find("sizes: 7 5 3"), std::string::npos) << head.out;
    EXPECT_NE(head.out.find("spacings: 0.25 0.25 0.5"), std::string::npos) << head.out;
}
