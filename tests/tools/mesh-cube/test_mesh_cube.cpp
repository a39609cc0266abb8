// SPDX-License-Identifier: GPL-3.0-or-later
// mesh-cube on the command line: outputs, report, the documented file layout, bad input.
#include "h5/file.hpp"
#include "mesh/mesh_file.hpp"
#include "specimen_tool_checks.hpp"

#include <regex>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

TEST(MeshCubeTool, HelpAndVersion) {
    auto r = test::run_tool("mesh-cube", {"--help"});
    EXPECT_EQ(r.exit_code, 0);
    for (const char* option :
         {"--cube", "--box", "--edge-length", "--spheres", "--vtu", "--report"})
        EXPECT_NE(r.out.find(option), std::string::npos) << option;
    r = test::run_tool("mesh-cube", {"--version"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("tomodem"), std::string::npos);
}

TEST(MeshCubeTool, MeshesForATargetNumberOfSpheresAndReportsQuality) {
    const auto dir = test::scratch_dir();
    test::run_ok("mesh-cube",
                 {"-q", "-o", (dir / "m.h5").string(), "--cube", "0.01", "--spheres", "3000",
                  "--vtu", (dir / "m.vtu").string(), "--report", (dir / "r.json").string()});
    const auto m = mesh::read_mesh(dir / "m.h5");
    const auto j = test::read_json(dir / "r.json");
    EXPECT_EQ(j["nodes"].get<std::size_t>(), m.nodes.size());
    EXPECT_EQ(j["tetrahedra"].get<std::size_t>(), m.tetrahedra.size());
    EXPECT_NEAR(j["mesh_volume_over_box_volume"].get<double>(), 1, 1e-9);
    EXPECT_NEAR(j["edge_length_m"]["mean"].get<double>() / j["target_edge_m"].get<double>(), 1,
                0.05);
    EXPECT_GT(j["dihedral_angle_deg"]["min"].get<double>(), 5);
    EXPECT_LT(j["dihedral_angle_deg"]["min"].get<double>(),
              j["dihedral_angle_deg"]["mean"].get<double>());
    EXPECT_TRUE(j.contains("slivers"));
    EXPECT_EQ(m.box.max, (std::array<double, 3>{0.01, 0.01, 0.01}));
    EXPECT_TRUE(fs::exists(dir / "m.vtu"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(MeshCubeTool, WritesWhatDocsFormatsSays) {
    const auto dir = test::scratch_dir();
    test::run_ok("mesh-cube", {"-q", "-o", (dir / "m.h5").string(), "--box", "0.01", "0.008",
                               "0.012", "--edge-length", "0.004"});
    // Every dataset of the "Tetrahedral mesh" table and every root attribute it lists is in
    // the file.
    std::ifstream in(test::source_dir() / "docs" / "formats.md");
    std::string line, table, attribute_lines;
    bool inside = false, in_attributes = false;
    while (std::getline(in, line)) {
        if (line.rfind("## ", 0) == 0)
            inside = line.find("Tetrahedral mesh") != std::string::npos;
        if (!inside)
            continue;
        if (line.rfind("Root attributes:", 0) == 0)
            in_attributes = true;
        else if (line.empty())
            in_attributes = false;
        if (in_attributes)
            attribute_lines += line + " ";
        if (line.rfind("| `", 0) == 0)
            table += line.substr(0, line.find('|', 2)) + "\n";
    }
    const auto f = h5::File::open_read(dir / "m.h5");
    std::size_t datasets = 0, attributes = 0;
    const std::regex tick("`([a-z_/]+)`");
    for (auto it = std::sregex_iterator(table.begin(), table.end(), tick);
         it != std::sregex_iterator(); ++it) {
        EXPECT_TRUE(f.exists((*it)[1])) << (*it)[1] << " is documented but not written";
        ++datasets;
    }
    for (auto it = std::sregex_iterator(attribute_lines.begin(), attribute_lines.end(), tick);
         it != std::sregex_iterator(); ++it) {
        if ((*it)[1] == "m")
            continue; // the value of length_unit
        EXPECT_TRUE(f.has_attribute("/", (*it)[1])) << (*it)[1] << " is documented but not written";
        ++attributes;
    }
    EXPECT_GE(datasets, 4u);
    EXPECT_GE(attributes, 6u);
    EXPECT_EQ(f.string_attribute("/", "format"), mesh::mesh_format);
}

TEST(MeshCubeTool, BadInput) {
    const auto dir = test::scratch_dir();
    const auto out = dir / "m.h5";
    test::expect_rejected("mesh-cube", {"-o", out.string(), "--cube", "-0.01"}, out,
                          "--cube: must be a finite number > 0");
    test::expect_rejected("mesh-cube",
                          {"-o", out.string(), "--edge-length", "0.002", "--spheres", "100"}, out,
                          "excludes");
    test::expect_rejected("mesh-cube", {"-o", out.string(), "--spheres", "20"}, out, "too few");
    test::expect_rejected("mesh-cube", {"-o", out.string(), "--edge-length", "1e-6"}, out,
                          "tetrahedra");
    test::expect_rejected("mesh-cube", {"-o", out.string(), "--edge-length", "0.05"}, out,
                          "exceeds the smallest box extent");
    test::expect_rejected("mesh-cube", {"-o", (dir / "no" / "m.h5").string()}, dir / "no" / "m.h5",
                          "no");
}
