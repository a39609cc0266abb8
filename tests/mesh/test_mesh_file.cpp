// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "h5/file.hpp"
#include "mesh/mesh_file.hpp"
#include "mesh_fixtures.hpp"
#include "test_support.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace tomodem;

TEST(MeshFile, RoundTripKeepsNodesTetrahedraAndBox) {
    const auto dir = test::scratch_dir();
    auto m = test::kuhn_cube(0.02);
    for (auto& p : m.nodes)
        p[2] += 0.01;
    m.box.min[2] += 0.01;
    m.box.max[2] += 0.01;
    mesh::write_mesh(dir / "m.h5", m, "{\"tool\":\"test\"}");
    const auto r = mesh::read_mesh(dir / "m.h5");
    EXPECT_EQ(r.nodes, m.nodes);
    EXPECT_EQ(r.tetrahedra, m.tetrahedra);
    EXPECT_EQ(r.box.min, m.box.min);
    EXPECT_EQ(r.box.max, m.box.max);
    const auto f = h5::File::open_read(dir / "m.h5");
    EXPECT_EQ(f.string_attribute("/", "provenance"), "{\"tool\":\"test\"}");
    EXPECT_EQ(f.string_attribute("/nodes/position", "unit"), "m");
}

TEST(MeshFile, ReaderNamesTheProblem) {
    const auto dir = test::scratch_dir();
    auto expect_error = [&](const std::filesystem::path& p, const std::string& part) {
        try {
            mesh::read_mesh(p);
            ADD_FAILURE() << "no error for " << p;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    expect_error(dir / "missing.h5", "missing.h5");
    std::ofstream(dir / "text.h5") << "not hdf5\n";
    expect_error(dir / "text.h5", "text.h5");
    {
        auto f = h5::File::create(dir / "other.h5");
        f.set_attribute("/", "format", std::string("tomodem-packing"));
    }
    expect_error(dir / "other.h5", "not a tomodem tetrahedral mesh");
    auto m = test::kuhn_cube();
    m.nodes[7] = m.nodes[3]; // two tetrahedra collapse
    mesh::write_mesh(dir / "flat.h5", m, "{}");
    expect_error(dir / "flat.h5", "zero volume");
    {
        auto f = h5::File::create(dir / "mm.h5");
        f.set_attribute("/", "format", std::string(mesh::mesh_format));
        f.write("/nodes/position", std::vector<double>(24, 1.0), {8, 3}, "mm");
    }
    expect_error(dir / "mm.h5", "expected metres");
}

TEST(MeshFile, VtuHasOneTetraPerTetrahedron) {
    const auto dir = test::scratch_dir();
    mesh::write_mesh_vtu(dir / "m.vtu", test::kuhn_cube(), "{\"tool\":\"test\"}");
    std::ifstream in(dir / "m.vtu");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_NE(text.find("NumberOfPoints=\"8\" NumberOfCells=\"6\""), std::string::npos);
    EXPECT_NE(text.find("min_dihedral_deg"), std::string::npos);
    EXPECT_NE(text.find("\"tool\":\"test\""), std::string::npos);
}
