// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "core/text.hpp"
#include "packing/text_packing.hpp"
#include "same_packing.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;
using namespace tomodem::packing;
namespace fs = std::filesystem;

namespace {

fs::path write_text(const std::string& name, const std::string& content) {
    const auto file = test::scratch_dir() / name;
    std::ofstream(file) << content;
    return file;
}

std::string error_of(const fs::path& file, TextImportOptions o = {}) {
    try {
        read_text_packing(file, o);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

/// A tagged specimen as tag-phases leaves it: ids with gaps (pore spheres removed), both
/// phases, several aggregates, coordinates that need all 17 digits.
Packing tagged_packing() {
    Packing p;
    p.box = {{-1e-3, 0, 0.5e-3}, {1e-2, 1.2e-2, 1.5e-2}};
    for (int i = 0; i < 7; ++i)
        p.add({1.0 / 3.0 * 1e-3 * (i + 1), 2e-3 + 1e-4 / 7.0 * i, 3e-3 * (1 + 0.1 * i)},
              1.0 / 7.0 * 1e-3 * (1 + 0.05 * i));
    p.id = {0, 3, 4, 9, 10, 11, 1000000000000};
    p.phase = {1, 2, 2, 1, 2, 1, 2};
    p.aggregate_id = {-1, 0, 0, -1, 5, -1, 12};
    return p;
}

/// The packing pack-spheres writes: untagged, no aggregate ids.
Packing untagged_packing() {
    Packing p;
    p.box = {{0, 0, 0}, {1e-2, 1e-2, 1e-2}};
    p.add({1e-3, 2e-3, 3e-3}, 4e-4);
    p.add({5e-3, 5e-3, 5e-3}, 2.5e-4);
    p.add({9e-3, 1e-3, 7e-3}, 1.0 / 3.0 * 1e-3);
    return p;
}

const TextFormat every_format[] = {TextFormat::csv, TextFormat::yade, TextFormat::lammps_data,
                                   TextFormat::lammps_dump};

} // namespace

TEST(TextPacking, YadeExportWithFormatLine) {
    const auto f = write_text("yade.txt", "#format x_y_z_r\n0 0 0 1\n2.5 0 0 1.5\n");
    const auto p = read_text_packing(f, {});
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p.position[1][0], 2.5);
    EXPECT_DOUBLE_EQ(p.radius[1], 1.5);
    // Default box: the spheres' bounding box.
    EXPECT_DOUBLE_EQ(p.box.min[0], -1);
    EXPECT_DOUBLE_EQ(p.box.max[0], 4);
}

TEST(TextPacking, YadeFormatsWithMaterialAndIdColumns) {
    auto p = read_text_packing(write_text("m.txt", "#format x_y_z_r_matId\n1 2 3 0.5 7\n"), {});
    EXPECT_DOUBLE_EQ(p.radius[0], 0.5);
    p = read_text_packing(
        write_text("i.txt", "#format id_x_y_z_r_matId\n41 1 2 3 0.5 7\n42 4 5 6 0.25 7\n"), {});
    EXPECT_EQ(p.id, (std::vector<std::int64_t>{41, 42}));
    EXPECT_DOUBLE_EQ(p.position[1][2], 6);
    EXPECT_DOUBLE_EQ(p.radius[1], 0.25);
}

TEST(TextPacking, CsvHeaderInAnyOrderWithUnitsAndDiameters) {
    const auto f = write_text("p.csv", "radius,z,y,x\n1,3,2,1\n2,6,5,4\n");
    TextImportOptions o;
    o.length_scale = 1e-3;
    auto p = read_text_packing(f, o);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p.position[1][0], 4e-3);
    EXPECT_DOUBLE_EQ(p.position[1][2], 6e-3);
    EXPECT_DOUBLE_EQ(p.radius[0], 1e-3);
    // Unit suffixes in the header state the unit; a diameter column is halved.
    p = read_text_packing(write_text("d.csv", "x_mm;y_mm;z_mm;d_um;mass\n1;2;3;500;9\n"), {});
    EXPECT_DOUBLE_EQ(p.position[0][1], 2e-3);
    EXPECT_DOUBLE_EQ(p.radius[0], 250e-6);
}

TEST(TextPacking, DecimalPointsWithAnySeparatorAreNumbers) {
    for (const char* text : {"1.5, 2.5, 3.0, 0.5\n", "1.5;2.5;3;0.5\n", "1.5\t2.5\t3\t0.5\n",
                             "x y z r\n1.5 2.5 3 0.5\n", "x;y;z;r\n1.5 ; 2.5 ; 3 ; 0.5\n"}) {
        const auto p = read_text_packing(write_text("ok.txt", text), {});
        ASSERT_EQ(p.size(), 1u) << text;
        EXPECT_DOUBLE_EQ(p.position[0][1], 2.5) << text;
        EXPECT_DOUBLE_EQ(p.radius[0], 0.5) << text;
    }
}

TEST(TextPackingErrors, DecimalCommasAreRefusedNotSplitIntoNumbers) {
    // Each was read as x = 1, y = 5, z = 2, r = 5 (a 5 m sphere) or similar before.
    const std::pair<const char*, int> cases[] = {
        {"1,5 2,5 3,0 0,5\n", 1},
        {"1,5;2,5;3,0;0,5\n", 1},
        {"1,5\t2,5\t3,0\t0,5\n", 1},
        {"1,5,2,5,3,0,0,5\n", 1},
        {"x;y;z;r\n0,1;0,2;0,3;0,05\n", 2},
        {"x,y,z,r\n1,5,2,5,3,0,0,5\n", 2},
        {"x y z r\n1,5 2,5 3,0 0,5\n", 2},
        {"0.1 0.2 0.3 0.05\n1,5 2,5 3,0 0,5\n", 2},
        {"0.1,0.2,0.3,0.05\n1,5,2,5,3,0,0,5\n", 2},
        {"#format x_y_z_r\n0.1 0.2 0.3 0,05\n", 2},
    };
    for (const auto& [text, line] : cases) {
        const auto e = error_of(write_text("comma.txt", text));
        EXPECT_NE(e.find("decimal comma"), std::string::npos) << text << " -> " << e;
        EXPECT_NE(e.find("line " + std::to_string(line) + ":"), std::string::npos)
            << text << " -> " << e;
    }
}

TEST(TextPackingErrors, EachNamesTheLine) {
    EXPECT_NE(error_of(write_text("a.txt", "0 0 0 1\n0 0 1\n")).find("line 2: 3 fields"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("a2.txt", "0 0 1\n")).find("line 1: expected at least 4"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("b.txt", "0 0 0 1\n0 0 0 -1\n")).find("line 2: radius -1"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("c.txt", "0 0 0 1\n0 x 0 1\n")).find("line 2: 'x'"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("d.txt", "0 0 0 nan\n")).find("line 1"), std::string::npos);
    EXPECT_NE(error_of(write_text("e.txt", "a,b,c,d\n1,2,3,4\n")).find("header does not name"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("f.txt", "# only comments\n")).find("holds no spheres"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("g.txt", "#format x_y_z_r_clumpId\n0 0 0 1 2\n"))
                  .find("unsupported YADE format"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("h.csv", "x,y,z,r,phase\n0,0,0,1,3\n")).find("phase 3"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("i.csv", "x,y,z,r,id\n0,0,0,1,1.5\n")).find("id '1.5'"),
              std::string::npos);
    EXPECT_NE(error_of(write_text("j.csv", "x,y,z,r,id\n0,0,0,1,4\n1,1,1,1,4\n"))
                  .find("id 4 appears twice"),
              std::string::npos);
    EXPECT_NE(
        error_of(write_text("k.csv", "x,y,z,r,aggregate_id\n0,0,0,1,-2\n")).find("aggregate_id -2"),
        std::string::npos);
}

TEST(TextPacking, EveryFormatRoundTripsIdsPhasesAggregatesAndBoxExactly) {
    for (const auto format : every_format)
        for (const auto& p : {tagged_packing(), untagged_packing()}) {
            const auto file = test::scratch_dir() / "round.trip";
            TextExportOptions o;
            o.format = format;
            write_text_packing(file, p, R"({"tool":"t"})", o);
            // Detected from the content, and read as the named format.
            test::expect_same_packing(read_text_packing(file, {}), p, text_format_name(format));
            TextImportOptions named;
            named.format = format;
            test::expect_same_packing(read_text_packing(file, named), p, text_format_name(format));
        }
}

TEST(TextPacking, FormatsFromExtensionsAndContent) {
    EXPECT_EQ(text_format_of_extension("a.CSV"), TextFormat::csv);
    EXPECT_EQ(text_format_of_extension("a.txt"), TextFormat::yade);
    EXPECT_EQ(text_format_of_extension("a.data"), TextFormat::lammps_data);
    EXPECT_EQ(text_format_of_extension("a.lammpstrj"), TextFormat::lammps_dump);
    EXPECT_FALSE(text_format_of_extension("a.h5"));
    for (const auto format : every_format) {
        const auto file = test::scratch_dir() / "detect.any";
        TextExportOptions o;
        o.format = format;
        write_text_packing(file, tagged_packing(), "{}", o);
        const auto detected = detect_text_format(file);
        EXPECT_EQ(detected, format == TextFormat::yade ? TextFormat::csv : format);
    }
}

TEST(TextPacking, YadeExportReadsAsYmportReadsIt) {
    // ymport.textExt: line.split(); "#format F" sets the format; other '#' lines are skipped;
    // every other line must give float(data[0..3]); an empty line makes it fail (data[0]).
    const auto file = test::scratch_dir() / "for_yade.txt";
    TextExportOptions o;
    o.format = TextFormat::yade;
    write_text_packing(file, tagged_packing(), R"({"command_line":"import-packing a --b"})", o);
    std::ifstream in(file);
    std::string line, format;
    int spheres = 0;
    while (std::getline(in, line)) {
        const auto data = split_fields(line, " \t\r");
        ASSERT_FALSE(data.empty()) << "an empty line breaks ymport.textExt";
        if (data[0] == "#format") {
            format = std::string(data[1]);
            continue;
        }
        if (data[0][0] == '#')
            continue;
        ASSERT_GE(data.size(), 4u) << line;
        for (int k = 0; k < 4; ++k) {
            double v = 0;
            EXPECT_TRUE(parse_double(data[static_cast<std::size_t>(k)], v)) << line;
        }
        ++spheres;
    }
    EXPECT_EQ(format, "x_y_z_r_attrs");
    EXPECT_EQ(spheres, 7);
}

TEST(TextPacking, LammpsFilesNumberFromOne) {
    const auto dir = test::scratch_dir();
    TextExportOptions o;
    o.format = TextFormat::lammps_data;
    o.density_kg_m3 = 2650;
    write_text_packing(dir / "p.data", tagged_packing(), "{}", o);
    const auto data = test::read_file(dir / "p.data");
    EXPECT_NE(data.find("\n7 atoms\n3 atom types\n"), std::string::npos) << data;
    EXPECT_NE(data.find("Atoms # sphere"), std::string::npos);
    // id 3, aggregate (phase 2) -> atom ID 4, type 3, diameter, density, then the aggregate.
    EXPECT_NE(data.find("\n4 3 "), std::string::npos);
    EXPECT_NE(data.find(" 2650 "), std::string::npos);
    EXPECT_NE(data.find("# aggregate 12\n"), std::string::npos);
    o.format = TextFormat::lammps_dump;
    write_text_packing(dir / "p.dump", tagged_packing(), "{}", o);
    const auto dump = test::read_file(dir / "p.dump");
    EXPECT_NE(dump.find("ITEM: ATOMS id type x y z radius mol\n1 2 "), std::string::npos) << dump;
    o.density_kg_m3 = 0;
    o.format = TextFormat::lammps_data;
    EXPECT_THROW(write_text_packing(dir / "q.data", tagged_packing(), "{}", o), InputError);
}

TEST(TextPacking, LammpsDumpGivesItsLastFrameAndScaledCoordinates) {
    const std::string frame0 = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
                               "ITEM: BOX BOUNDS ff ff ff\n0 1\n0 2\n0 4\n"
                               "ITEM: ATOMS id type xs ys zs diameter vx\n"
                               "1 1 0.5 0.5 0.5 0.2 9\n2 2 0.25 0.25 0.25 0.1 9\n";
    const std::string frame1 = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n"
                               "ITEM: BOX BOUNDS ff ff ff\n0 1\n0 2\n0 4\n"
                               "ITEM: ATOMS id type xs ys zs diameter vx\n"
                               "1 1 0.5 0.5 0.75 0.2 9\n2 2 0.25 0.25 0.25 0.1 9\n";
    const auto p = read_text_packing(write_text("frames.dump", frame0 + frame1), {});
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p.position[0][2], 3.0); // 0.75 of [0, 4], from the last frame
    EXPECT_DOUBLE_EQ(p.position[1][1], 0.5);
    EXPECT_DOUBLE_EQ(p.radius[0], 0.1);
    EXPECT_EQ(p.phase[1], 1);
    EXPECT_DOUBLE_EQ(p.box.max[2], 4.0);
}

TEST(TextPackingErrors, LammpsFilesNameTheLine) {
    const std::string head = "title\n\n2 atoms\n3 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n"
                             "0 1 zlo zhi\n\n";
    const std::pair<std::string, const char*> cases[] = {
        {head + "Atoms # atomic\n\n1 1 0.5 0.5 0.5\n", "only atom_style sphere"},
        {head + "Atoms\n\n1 1 0.1 2400 0.5 0.5\n", "6 values"},
        {head + "Atoms\n\n1 4 0.1 2400 0.5 0.5 0.5\n", "atom type 4"},
        {head + "Atoms\n\n0 1 0.1 2400 0.5 0.5 0.5\n", "atom ID 0"},
        {head + "Atoms\n\n1 1 0.1 2400 0.5 0.5 0.5\n", "ends after 1 of 2 atoms"},
        {head + "Atoms\n\n1 1 0.1 2400 0.5 0.5 0.5 # aggregate 2\n2 1 0.1 2400 0.2 0.2 0.2\n",
         "1 of 2 atoms carry"},
        {head + "Atoms\n\n1 1 0,1 2400 0.5 0.5 0.5\n", "decimal comma"},
        {"title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms\n\n", "lacks one of"},
        {"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 "
         "1\nITEM: ATOMS id type x y z\n1 1 0.5 0.5 0.5\n",
         "radius (or diameter)"},
        {"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 "
         "1\nITEM: ATOMS id type x y z radius\n1 1 0.5 0.5 0.5 0.1\n",
         "ends after 1 of 2 atoms"},
    };
    for (const auto& [text, fragment] : cases) {
        const auto e = error_of(write_text("bad.lmp", text));
        EXPECT_NE(e.find(fragment), std::string::npos) << text << " -> " << e;
        EXPECT_NE(e.find("line "), std::string::npos) << e;
    }
}
