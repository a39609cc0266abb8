// SPDX-License-Identifier: GPL-3.0-or-later
// docs/read_with_python.py runs on files as the tools write them and reports what they hold.
#include "packing/packing.hpp"
#include "synthetic_result.hpp"
#include "test_support.hpp"
#include "vtk/vtk_xml.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

/// A python3 that has h5py and numpy: Debian's first (a user's PATH may put another first).
std::string python_with_h5py() {
    for (const char* python : {"/usr/bin/python3", "python3"})
        if (test::run_shell(std::string(python) + " -c 'import h5py, numpy'").exit_code == 0)
            return python;
    return "";
}

} // namespace

TEST(PythonExample, ReadsAResultAPackingAndASnapshot) {
    const std::string python = python_with_h5py();
    if (python.empty())
        GTEST_SKIP() << "no python3 with h5py and numpy (Debian: python3-h5py)";
    const auto dir = test::scratch_dir();
    test::SyntheticTest spec = test::uniaxial_compression();
    const auto truth = test::write_synthetic_result(dir / "result.h5", spec);

    packing::Packing p;
    p.box = {{0, 0, 0}, {1e-2, 1e-2, 1e-2}};
    for (int i = 0; i < 4; ++i)
        p.add({2e-3 * (i + 1), 5e-3, 5e-3}, 1e-3);
    p.phase = {1, 2, 2, 1};
    p.aggregate_id = {-1, 0, 3, -1};
    packing::write_packing(dir / "packing.h5", p, "{}");

    // A snapshot as dem-run writes it: spheres as points, links as lines with their state.
    vtk::PolyData d;
    d.points = {0, 0, 0, 1e-3, 0, 0, 2e-3, 0, 0};
    d.lines = {0, 1, 1, 2};
    d.point_data.push_back({"radius", 1, std::vector<double>{5e-4, 5e-4, 5e-4}});
    d.point_data.push_back({"id", 1, std::vector<std::int64_t>{0, 1, 2}});
    d.point_data.push_back({"phase", 1, std::vector<std::uint8_t>{1, 2, 1}});
    d.cell_data.push_back({"state", 1, std::vector<std::uint8_t>{0, 3}});
    const std::string command_line = "dem-run --scene 'a--b.toml' -o r.h5 --snapshots s.pvd";
    vtk::write_vtp(dir / "snapshot.vtp", d,
                   nlohmann::json{{"tool", "dem-run"}, {"command_line", command_line}}.dump());

    const auto r = test::run_shell(
        python + " " +
        test::shell_quote((test::source_dir() / "docs" / "read_with_python.py").string()) + " " +
        test::shell_quote((dir / "result.h5").string()) + " " +
        test::shell_quote((dir / "packing.h5").string()) + " " +
        test::shell_quote((dir / "snapshot.vtp").string()));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("result: uniaxial_compression at 0 MPa"), std::string::npos) << r.out;
    char peak[64];
    std::snprintf(peak, sizeof peak, "largest q = %.1f MPa", truth.peak_q / 1e6);
    EXPECT_NE(r.out.find(peak), std::string::npos) << r.out << " (expected " << peak << ")";
    EXPECT_NE(r.out.find("packing: 4 spheres (untagged 0, mortar 2, aggregate 2), 2 aggregates"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("snapshot: 3 spheres, 2 links and contacts; arrays radius id phase "
                         "state"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("snapshot made by: " + command_line + "\n"), std::string::npos) << r.out;
}
