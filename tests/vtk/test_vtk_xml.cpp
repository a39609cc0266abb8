// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_support.hpp"
#include "vtk/vtk_xml.hpp"

#include <cstring>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace tomodem;

namespace {

/// Decodes the appended block of a file we wrote: (UInt64 size, bytes) per array, in order.
std::vector<std::string> appended_arrays(const std::string& file) {
    const auto start = file.find("<AppendedData encoding=\"raw\">");
    auto pos = file.find('_', start) + 1;
    std::vector<std::string> out;
    while (pos + 8 <= file.size()) {
        std::uint64_t n = 0;
        std::memcpy(&n, file.data() + pos, 8);
        if (pos + 8 + n > file.size())
            break;
        out.push_back(file.substr(pos + 8, n));
        pos += 8 + n;
        if (file.compare(pos, 1, "\n") == 0)
            break;
    }
    return out;
}

} // namespace

TEST(VtkXml, PolyDataOffsetsMatchTheAppendedBlock) {
    vtk::PolyData d;
    d.points = {0, 0, 0, 1, 0, 0, 0, 2, 0};
    d.point_data.push_back({"radius", 1, std::vector<double>{0.5, 0.25, 0.125}});
    d.point_data.push_back({"phase", 1, std::vector<std::uint8_t>{1, 2, 1}});
    const auto path = test::scratch_dir() / "s.vtp";
    vtk::write_vtp(path, d, R"({"a":"x--y"})");
    const auto file = test::read_file(path);
    EXPECT_NE(file.find("NumberOfPoints=\"3\" NumberOfVerts=\"3\""), std::string::npos);
    EXPECT_NE(file.find("Name=\"radius\""), std::string::npos);
    EXPECT_EQ(file.find("x--y"), std::string::npos) << "'--' must not appear in a comment";
    const auto arrays = appended_arrays(file);
    // Points, connectivity, offsets, radius, phase.
    ASSERT_EQ(arrays.size(), 5u);
    EXPECT_EQ(arrays[0].size(), 9 * sizeof(double));
    double r[3];
    std::memcpy(r, arrays[3].data(), sizeof r);
    EXPECT_DOUBLE_EQ(r[2], 0.125);
    EXPECT_EQ(arrays[4], std::string("\x01\x02\x01", 3));
}

TEST(VtkXml, LinesCarryCellData) {
    vtk::PolyData d;
    d.points = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    d.lines = {0, 1, 1, 2};
    d.cell_data.push_back({"force", 1, std::vector<float>{1.f, 2.f}});
    const auto path = test::scratch_dir() / "l.vtp";
    vtk::write_vtp(path, d);
    const auto file = test::read_file(path);
    EXPECT_NE(file.find("NumberOfVerts=\"0\" NumberOfLines=\"2\""), std::string::npos);
    EXPECT_NE(file.find("<CellData>"), std::string::npos);
}

TEST(VtkXml, UnstructuredGridAndCollection) {
    vtk::UnstructuredGrid g;
    g.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    g.connectivity = {0, 1, 2, 3};
    g.offsets = {4};
    g.types = {vtk::tetra};
    g.cell_data.push_back({"quality", 1, std::vector<double>{0.8}});
    const auto dir = test::scratch_dir();
    vtk::write_vtu(dir / "m.vtu", g);
    EXPECT_NE(test::read_file(dir / "m.vtu").find("NumberOfCells=\"1\""), std::string::npos);
    vtk::write_pvd(dir / "s.pvd", {{0.0, "a.vtp"}, {0.5, "b.vtp"}, {0.5, "w.vtp", 1}});
    const auto pvd = test::read_file(dir / "s.pvd");
    EXPECT_NE(pvd.find("timestep=\"0.5\" part=\"0\" file=\"b.vtp\""), std::string::npos);
    EXPECT_NE(pvd.find("timestep=\"0.5\" part=\"1\" file=\"w.vtp\""), std::string::npos);
    EXPECT_EQ(test::xml_error(dir / "s.pvd"), "");
}

TEST(VtkXml, ACollectionEscapesItsFileNames) {
    // dem-run names the .vtp folder after the user's .pvd, which may hold any character.
    const auto dir = test::scratch_dir();
    vtk::write_pvd(dir / "s.pvd", {{0.0, "a&b<\"c\">_vtp/step.vtp"}});
    EXPECT_EQ(test::xml_error(dir / "s.pvd"), "");
    EXPECT_NE(
        test::read_file(dir / "s.pvd").find("file=\"a&amp;b&lt;&quot;c&quot;&gt;_vtp/step.vtp\""),
        std::string::npos);
}

TEST(VtkXml, QuadsArePolysWithTheirCellData) {
    vtk::PolyData d;
    d.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    d.quads = {0, 1, 2, 3, 4, 5, 6, 7};
    d.cell_data.push_back({"wall", 1, std::vector<std::uint8_t>{4, 5}});
    const auto path = test::scratch_dir() / "q.vtp";
    vtk::write_vtp(path, d);
    const auto file = test::read_file(path);
    EXPECT_NE(file.find("NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfPolys=\"2\""),
              std::string::npos);
    const auto polys = file.find("<Polys>");
    ASSERT_NE(polys, std::string::npos);
    EXPECT_EQ(file.find("<Verts>"), std::string::npos);
    // Arrays in order: points, connectivity, offsets, wall.
    const auto arrays = appended_arrays(file);
    ASSERT_EQ(arrays.size(), 4u);
    std::vector<std::int64_t> connectivity(8), offsets(2);
    ASSERT_EQ(arrays[1].size(), 8 * sizeof(std::int64_t));
    ASSERT_EQ(arrays[2].size(), 2 * sizeof(std::int64_t));
    std::memcpy(connectivity.data(), arrays[1].data(), arrays[1].size());
    std::memcpy(offsets.data(), arrays[2].data(), arrays[2].size());
    EXPECT_EQ(connectivity, d.quads);
    EXPECT_EQ(offsets, (std::vector<std::int64_t>{4, 8}));
    EXPECT_EQ(arrays[3], std::string("\x04\x05"));
}

TEST(VtkXml, ProvenanceCommentGivesBackTheCommandLineExactly) {
    // Options, a lone dash, dash runs and a trailing dash: every shape "--" takes on a command
    // line. The comment may not hold "--", and the JSON in it must parse to the same text.
    const std::string command_lines[] = {"dem-run --scene s.toml --resume ck.h5 -q",
                                         "tool --label 'a--b---c' - x-", "tool ---- -- --",
                                         "extract-curves --title '--> not a comment end'"};
    const auto dir = test::scratch_dir();
    for (const auto& command_line : command_lines) {
        nlohmann::json provenance = {{"tool", "t"}, {"command_line", command_line}};
        vtk::PolyData d;
        d.points = {0, 0, 0};
        for (int kind = 0; kind < 3; ++kind) {
            const auto path = dir / (kind == 0 ? "p.vtp" : kind == 1 ? "p.vtu" : "p.pvd");
            if (kind == 0)
                vtk::write_vtp(path, d, provenance.dump());
            else if (kind == 1)
                vtk::write_vtu(path, vtk::UnstructuredGrid{}, provenance.dump());
            else
                vtk::write_pvd(path, {{0.0, "p.vtp"}}, provenance.dump());
            const auto file = test::read_file(path);
            const std::string open = "<!-- provenance: ";
            const auto start = file.find(open);
            ASSERT_NE(start, std::string::npos) << path;
            const auto end = file.find(" -->", start);
            const auto comment = file.substr(start + 4, end - start - 4);
            EXPECT_EQ(comment.find("--"), std::string::npos) << comment;
            const auto back =
                nlohmann::json::parse(file.substr(start + open.size(), end - start - open.size()));
            EXPECT_EQ(back["command_line"], command_line) << path;
        }
    }
}
