// SPDX-License-Identifier: GPL-3.0-or-later
// dem-run as a user runs it: help, scene errors naming key and line, a run whose result carries
// every name docs/formats.md documents, snapshots for ParaView, its XDMF description (loaded by
// ParaView itself when pvpython is installed), a forced unstable time step that fails cleanly,
// and an interrupted run that keeps its partial history.
#include "core/phase.hpp"
#include "h5/file.hpp"
#include "packing/packing.hpp"
#include "test_packings.hpp"
#include "test_support.hpp"
#include "test_xdmf.hpp"

#include <algorithm>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

const char* materials = R"(
[materials.mortar]
density = 2250
micro_young_modulus = 18e9
shear_normal_stiffness_ratio = 0.2
tensile_strength = 3.5e6
softening = 2
cohesion = 10e6
link_friction_angle = 30
contact_friction_angle = 20
)";

/// A small packing and a uniaxial compression scene next to it; `extra` is appended.
fs::path write_scene(const fs::path& dir, const std::string& loading,
                     const std::string& extra = "") {
    packing::write_packing(dir / "packing.h5", dem::test::jittered_fcc(3, 1e-3, 0.2, 0.25, 1),
                           "{}");
    std::ofstream(dir / "scene.toml") << "[packing]\nfile = \"packing.h5\"\n"
                                      << materials << loading << extra;
    return dir / "scene.toml";
}

const char* compression = R"(
[loading]
type = "uniaxial_compression"
axial_strain_rate = 20.0
[stop]
axial_strain = 2e-4
[output]
history_interval = 20
)";

/// Names in the `name` column of the first table after `marker` in docs/formats.md.
std::vector<std::string> documented_names(const std::string& marker) {
    std::vector<std::string> names;
    const std::regex tick("`([^`]+)`");
    for (const auto& row : test::formats_doc_table(marker))
        for (auto it = std::sregex_iterator(row.at(0).begin(), row.at(0).end(), tick);
             it != std::sregex_iterator(); ++it)
            names.push_back((*it)[1]);
    return names;
}

/// A named array of a .vtp we wrote (raw appended data: a UInt64 byte count, then the bytes).
template <class T> std::vector<T> vtp_array(const std::string& file, const std::string& name) {
    const auto at = file.find("Name=\"" + name + "\"");
    if (at == std::string::npos)
        return {};
    const auto o = file.find("offset=\"", at) + 8;
    const auto offset = std::stoull(file.substr(o, file.find('"', o) - o));
    const auto blob = file.find('_', file.find("<AppendedData encoding=\"raw\">")) + 1;
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, file.data() + blob + offset, sizeof bytes);
    std::vector<T> v(bytes / sizeof(T));
    std::memcpy(v.data(), file.data() + blob + offset + sizeof bytes, bytes);
    return v;
}

} // namespace

TEST(DemRunTool, HelpNamesTheSceneAndTheOutput) {
    const auto r = test::run_tool("dem-run", {"--help"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("scene"), std::string::npos);
    EXPECT_NE(r.out.find("--output"), std::string::npos);
    EXPECT_NE(r.out.find("--snapshots"), std::string::npos);
}

TEST(DemRunTool, SceneErrorsNameTheKeyAndTheLine) {
    const auto dir = test::scratch_dir();
    struct Case {
        std::string extra, expected;
    };
    const std::vector<Case> cases = {
        {"[loading]\ntype = \"uniaxial_compression\"\naxial_strain_rat = 1\n[stop]\naxial_strain = "
         "1e-3\n",
         "unknown key 'loading.axial_strain_rat'"},
        {"[loading]\ntype = \"uniaxial_compression\"\n[stop]\naxial_strain = 1e-3\n",
         "missing key 'loading.axial_strain_rate'"},
        {"[loading]\ntype = \"biaxial\"\n", "'loading.type' = \"biaxial\" is not one of"},
        {"[loading]\ntype = \"uniaxial_compression\"\naxial_strain_rate = \"fast\"\n",
         "'loading.axial_strain_rate' must be a number"},
        {"[loading]\ntype = = 3\n", "scene.toml:"},
    };
    for (const auto& c : cases) {
        std::ofstream(dir / "scene.toml") << "[packing]\nfile = \"packing.h5\"\n"
                                          << materials << c.extra;
        const auto r = test::run_tool(
            "dem-run", {(dir / "scene.toml").string(), "-o", (dir / "r.h5").string()});
        EXPECT_EQ(r.exit_code, 2) << c.extra;
        EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err; // one line
        EXPECT_FALSE(fs::exists(dir / "r.h5"));
    }
    // The line of the offending key is given.
    std::ofstream(dir / "scene.toml")
        << "[packing]\nfile = \"packing.h5\"\n"
        << materials
        << "[loading]\ntype = \"uniaxial_compression\"\n"
           "axial_strain_rate = 1\nrate = 1\n[stop]\naxial_strain = 1e-3\n";
    const auto r =
        test::run_tool("dem-run", {(dir / "scene.toml").string(), "-o", (dir / "r.h5").string()});
    const int line =
        2 + static_cast<int>(std::count(materials, materials + std::strlen(materials), '\n')) + 4;
    EXPECT_NE(r.err.find("scene.toml:" + std::to_string(line) + ": unknown key 'loading.rate'"),
              std::string::npos)
        << r.err;
}

TEST(DemRunTool, MissingPackingIsBadInput) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "scene.toml") << "[packing]\nfile = \"nowhere.h5\"\n"
                                      << materials << compression;
    const auto r =
        test::run_tool("dem-run", {(dir / "scene.toml").string(), "-o", (dir / "r.h5").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("nowhere.h5"), std::string::npos) << r.err;
}

TEST(DemRunTool, ResultCarriesEveryDocumentedNameAndSnapshotsOpenInParaView) {
    const auto dir = test::scratch_dir();
    const auto scene =
        write_scene(dir, compression, "snapshot_strains = [1e-4]\nsnapshot_at_end = true\n");
    const auto r =
        test::run_tool("dem-run", {scene.string(), "-o", (dir / "result.h5").string(), "--report",
                                   (dir / "report.json").string(), "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("links per sphere"), std::string::npos) << r.err;
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());

    const auto f = h5::File::open_read(dir / "result.h5");
    const auto datasets = documented_names("## DEM result");
    ASSERT_GE(datasets.size(), 15u);
    for (const auto& name : datasets) {
        ASSERT_TRUE(f.exists(name)) << name << " is documented but not written";
        EXPECT_EQ(f.shape(name)[0], f.shape("/history/step")[0]) << name;
    }
    const auto attributes = documented_names("Root attributes of the DEM result");
    ASSERT_GE(attributes.size(), 9u);
    for (const auto& a : attributes)
        EXPECT_TRUE(f.has_attribute("/", a)) << a << " is documented but not written";
    EXPECT_EQ(f.string_attribute("/", "format"), "tomodem-result");
    EXPECT_EQ(f.string_attribute("/", "status"), "completed");
    EXPECT_EQ(f.string_attribute("/", "stop_reason"), "axial_strain");
    EXPECT_EQ(f.string_attribute("/", "loading"), "uniaxial_compression");
    EXPECT_EQ(f.double_attribute("/", "axial_axis"), 2.0);
    EXPECT_NE(f.string_attribute("/", "scene").find("uniaxial_compression"), std::string::npos);
    for (const char* d : {"/history/stress_walls", "/history/stress_internal", "/history/time",
                          "/history/energy/boundary_work"})
        EXPECT_TRUE(f.has_attribute(d, "unit")) << d;
    // Compression shortens the specimen and loads it in compression (tension positive).
    const auto strain = f.read<double>("/history/strain_platens");
    const auto gauges = f.read<double>("/history/strain_gauges");
    const auto stress = f.read<double>("/history/stress_walls");
    EXPECT_LT(strain[strain.size() - 4], -1.9e-4);
    EXPECT_LT(gauges[gauges.size() - 4], 0.0);
    EXPECT_GT(gauges[gauges.size() - 4], strain[strain.size() - 4]); // no wall penetration
    EXPECT_LT(stress[stress.size() - 4], 0.0);

    std::ifstream rep(dir / "report.json");
    const auto j = nlohmann::json::parse(rep);
    EXPECT_NEAR(j.at("links_per_sphere").get<double>(), 12.0, 0.1);
    EXPECT_GT(j.at("cohesive_radius_factor").get<double>(), 1.0);
    EXPECT_TRUE(j.at("cohesive_radius_factor_auto").get<bool>());
    EXPECT_LT(std::abs(j.at("energy_balance_error_relative").get<double>()), 0.01);

    // result.pvd names two snapshots that exist in result_vtp/.
    const auto pvd = test::read_file(dir / "result.pvd");
    const std::regex entry("file=\"(result_vtp/step_[0-9]+\\.vtp)\"");
    int count = 0;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry);
         it != std::sregex_iterator(); ++it, ++count) {
        const auto vtp = test::read_file(dir / (*it)[1].str());
        EXPECT_NE(vtp.find("<VTKFile type=\"PolyData\""), std::string::npos);
        for (const char* array : {"radius", "displacement", "state", "normal_force"})
            EXPECT_NE(vtp.find(std::string("Name=\"") + array + "\""), std::string::npos) << array;
    }
    EXPECT_EQ(count, 2);

    // The snapshots' datasets docs/formats.md lists, for each snapshot.
    const auto snapshot_steps = f.read<std::int64_t>("/snapshots/step");
    ASSERT_EQ(snapshot_steps.size(), 2u);
    const auto snapshot_datasets = documented_names("Snapshot datasets of the DEM result");
    ASSERT_GE(snapshot_datasets.size(), 11u);
    for (auto name : snapshot_datasets)
        for (const auto step : snapshot_steps) {
            const auto at = name.find("<step>");
            const auto path =
                at == std::string::npos ? name : name.replace(at, 6, fmt::format("{:09d}", step));
            EXPECT_TRUE(f.exists(path)) << path << " is documented but not written";
        }

    // result.xmf: the history, then the spheres at each snapshot's history time; every dataset
    // it names is in the result as declared.
    const auto xmf = test::check_xdmf(dir / "result.xmf");
    EXPECT_TRUE(xmf.problems.empty()) << fmt::format("{}", fmt::join(xmf.problems, "\n"));
    const auto steps = f.read<std::int64_t>("/history/step");
    const auto times = f.read<double>("/history/time");
    ASSERT_EQ(xmf.grids.size(), 3u);
    EXPECT_EQ(xmf.grids[0].name, "history");
    EXPECT_EQ(xmf.grids[0].points, steps.size());
    EXPECT_FALSE(xmf.grids[0].has_time);
    for (std::size_t k = 0; k < 2; ++k) {
        const auto& g = xmf.grids[1 + k];
        EXPECT_EQ(g.name, fmt::format("step_{:09d}", snapshot_steps[k]));
        EXPECT_EQ(g.points, f.shape("/snapshots/radius")[0]);
        const auto row = std::find(steps.begin(), steps.end(), snapshot_steps[k]) - steps.begin();
        ASSERT_LT(static_cast<std::size_t>(row), steps.size()) << snapshot_steps[k];
        ASSERT_TRUE(g.has_time);
        EXPECT_EQ(g.time, times[static_cast<std::size_t>(row)]) << g.name;
    }
    EXPECT_EQ(nlohmann::json::parse(xmf.provenance_json),
              nlohmann::json::parse(f.string_attribute("/", "provenance")));
}

TEST(DemRunTool, AResultWithoutSnapshotsIsDescribedWithoutThem) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression);
    const auto r = test::run_tool(
        "dem-run", {scene.string(), "-o", (dir / "result.h5").string(), "--threads", "1", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto f = h5::File::open_read(dir / "result.h5");
    EXPECT_FALSE(f.exists("/snapshots"));
    EXPECT_FALSE(fs::exists(dir / "result.pvd"));
    const auto xmf = test::check_xdmf(dir / "result.xmf");
    EXPECT_TRUE(xmf.problems.empty()) << fmt::format("{}", fmt::join(xmf.problems, "\n"));
    ASSERT_EQ(xmf.grids.size(), 1u);
    EXPECT_EQ(xmf.grids[0].name, "history");
    EXPECT_EQ(xmf.grids[0].points, f.shape("/history/step")[0]);
    EXPECT_TRUE(xmf.collections.empty());
}

TEST(DemRunTool, ParaViewsXdmfReaderShowsTheHistoryAndTheSpheres) {
    if (test::run_shell("command -v pvpython >/dev/null").exit_code != 0)
        GTEST_SKIP() << "pvpython not found: ParaView (Debian package paraview, about 440 MB) is "
                        "not installed by make deps";
    const auto dir = test::scratch_dir();
    const auto scene =
        write_scene(dir, compression, "snapshot_strains = [1e-4]\nsnapshot_at_end = true\n");
    const auto r = test::run_tool(
        "dem-run", {scene.string(), "-o", (dir / "result.h5").string(), "--threads", "1", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // ParaView's own reader, at the last time step: each block's point count and arrays (their
    // components), and the history's time and the spheres' ids as read.
    std::ofstream(dir / "load.py") << R"(
import sys, json
from paraview import simple, servermanager
reader = simple.XDMFReader(FileNames=[sys.argv[1]])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
reader.UpdatePipeline(times[-1])
data = servermanager.Fetch(reader)
out = {"times": times}
for i in range(data.GetNumberOfBlocks()):
    block = data.GetBlock(i)
    p = block.GetPointData()
    arrays = {p.GetArrayName(k): p.GetArray(k).GetNumberOfComponents()
              for k in range(p.GetNumberOfArrays())}
    key = "time" if "time" in arrays else "id"
    out[data.GetMetaData(i).Get(data.NAME())] = {
        "points": block.GetNumberOfPoints(), "arrays": arrays,
        key: [p.GetArray(key).GetValue(k) for k in range(block.GetNumberOfPoints())]}
print(json.dumps(out))
)";
    const auto pv = test::run_shell("cd " + test::shell_quote(dir.string()) +
                                    " && pvpython load.py result.xmf 2>&1");
    ASSERT_EQ(pv.exit_code, 0) << pv.out;
    const auto j = nlohmann::json::parse(pv.out.substr(pv.out.rfind("\n{") + 1));
    const auto f = h5::File::open_read(dir / "result.h5");
    EXPECT_EQ(j.at("times").get<std::vector<double>>(), f.read<double>("/snapshots/time"));
    const auto& history = j.at("history");
    EXPECT_EQ(history.at("time").get<std::vector<double>>(), f.read<double>("/history/time"));
    for (const char* a : {"step", "stress_walls_zz", "strain_gauges_xy", "energy_kinetic",
                          "wall_position_z+", "contacts"})
        EXPECT_EQ(history.at("arrays").value(a, 0), 1) << a;
    const auto& spheres = j.at("spheres");
    EXPECT_EQ(spheres.at("id").get<std::vector<std::int64_t>>(),
              f.read<std::int64_t>("/snapshots/id"));
    const std::map<std::string, int> components = {
        {"radius", 1},       {"id", 1},       {"phase", 1},  {"aggregate_id", 1},
        {"displacement", 3}, {"velocity", 3}, {"volume", 1}, {"stress", 6}};
    using Components = std::map<std::string, int>;
    EXPECT_EQ(spheres.at("arrays").get<Components>(), components);
}

TEST(DemRunTool, SnapshotsEveryNStepsHoldTheWallsTheAggregatesAndTheSphereStresses) {
    const auto dir = test::scratch_dir();
    // Aggregates on a third of the spheres, three of them, so the ids are worth checking.
    auto pk = dem::test::jittered_fcc(3, 1e-3, 0.2, 0.25, 1);
    pk.aggregate_id.assign(pk.size(), -1);
    for (std::size_t i = 0; i < pk.size(); i += 3) {
        pk.phase[i] = Phase::aggregate;
        pk.aggregate_id[i] = static_cast<std::int32_t>(i % 9 / 3);
    }
    packing::write_packing(dir / "packing.h5", pk, "{}");
    std::string aggregate = materials;
    aggregate.replace(aggregate.find("mortar"), 6, "aggregate");
    std::ofstream(dir / "scene.toml") << "[packing]\nfile = \"packing.h5\"\n"
                                      << materials << aggregate << R"(
[loading]
type = "hydrostatic"
confining_pressure = 5e6
pressure_rate = 1e10
[output]
history_interval = 7
snapshot_interval = 150
)";
    const auto r =
        test::run_tool("dem-run", {(dir / "scene.toml").string(), "-o",
                                   (dir / "result.h5").string(), "--max-steps", "400", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto f = h5::File::open_read(dir / "result.h5");
    const auto steps = f.read<std::int64_t>("/history/step");
    const auto walls = f.read<double>("/history/wall_position");
    const auto internal = f.read<double>("/history/stress_internal");
    ASSERT_GE(steps.back(), 300);

    // Every 150th step and none other, each with its spheres and its walls in the collection.
    const auto pvd = test::read_file(dir / "result.pvd");
    const std::regex entry("part=\"([01])\" file=\"(result_vtp/(step|walls)_([0-9]+)\\.vtp)\"");
    std::vector<std::int64_t> sphere_steps, wall_steps;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry);
         it != std::sregex_iterator(); ++it) {
        EXPECT_EQ((*it)[1] == "1", (*it)[3] == "walls") << (*it)[0];
        EXPECT_TRUE(fs::exists(dir / (*it)[2].str())) << (*it)[2];
        ((*it)[3] == "walls" ? wall_steps : sphere_steps).push_back(std::stoll((*it)[4]));
    }
    std::vector<std::int64_t> expected;
    for (std::int64_t s = 150; s <= steps.back(); s += 150)
        expected.push_back(s);
    EXPECT_EQ(sphere_steps, expected);
    EXPECT_EQ(wall_steps, expected);

    std::map<std::int64_t, std::int32_t> aggregate_of;
    for (std::size_t i = 0; i < pk.size(); ++i)
        aggregate_of[pk.id[i]] = pk.aggregate_id[i];
    for (const auto step : expected) {
        const auto row =
            static_cast<std::size_t>(std::find(steps.begin(), steps.end(), step) - steps.begin());
        ASSERT_LT(row, steps.size()) << "no history row at step " << step;
        const std::string name = fmt::format("{:09d}.vtp", step);
        const auto wall_file = test::read_file(dir / "result_vtp" / ("walls_" + name));
        EXPECT_NE(wall_file.find("<!-- provenance: "), std::string::npos);
        EXPECT_NE(wall_file.find("NumberOfPolys=\"6\""), std::string::npos);
        // Each wall's four corners lie on its plane, at the history row's position, and span
        // the box of the others.
        const auto corners = vtp_array<double>(wall_file, "Points");
        const auto index = vtp_array<std::uint8_t>(wall_file, "wall");
        ASSERT_EQ(corners.size(), 6u * 4 * 3);
        ASSERT_EQ(index.size(), 6u);
        for (std::size_t q = 0; q < 6; ++q) {
            const std::size_t w = index[q], axis = w / 2;
            for (std::size_t k = 0; k < 4; ++k)
                for (std::size_t a = 0; a < 3; ++a) {
                    const double x = corners[12 * q + 3 * k + a];
                    if (a == axis)
                        EXPECT_EQ(x, walls[6 * row + w]) << step << " wall " << w;
                    else
                        EXPECT_TRUE(x == walls[6 * row + 2 * a] || x == walls[6 * row + 2 * a + 1]);
                }
        }

        const auto spheres = test::read_file(dir / "result_vtp" / ("step_" + name));
        EXPECT_NE(spheres.find("<!-- provenance: "), std::string::npos);
        const auto ids = vtp_array<std::int64_t>(spheres, "id");
        const auto aggregates = vtp_array<std::int32_t>(spheres, "aggregate_id");
        ASSERT_EQ(aggregates.size(), ids.size());
        for (std::size_t i = 0; i < ids.size(); ++i)
            EXPECT_EQ(aggregates[i], aggregate_of.at(ids[i])) << "sphere " << ids[i];
        // sum_i V_i sigma_i is the specimen's Love-Weber moment, stress_internal x its volume.
        // The snapshot sees the spheres one step on from the history row's measure (the
        // positions advance after the forces are measured), so they agree to a step's change
        // of a stress still rising: under 1 % this far into the ramp. test_dem_snapshots checks
        // the sum to round-off on a state that does not move.
        const auto volume = vtp_array<double>(spheres, "volume");
        const auto stress = vtp_array<double>(spheres, "stress");
        ASSERT_EQ(volume.size(), ids.size());
        ASSERT_EQ(stress.size(), 6 * ids.size());
        double total_volume = 0;
        std::array<double, 6> moment{};
        for (std::size_t i = 0; i < ids.size(); ++i) {
            total_volume += volume[i];
            for (std::size_t c = 0; c < 6; ++c)
                moment[c] += volume[i] * stress[6 * i + c];
        }
        // ParaView's order xx yy zz xy yz xz against the history's xx yy zz yz xz xy.
        const std::size_t history_component[] = {0, 1, 2, 5, 3, 4};
        const double scale = std::abs(internal[6 * row]) * total_volume;
        ASSERT_GT(scale, 0);
        for (std::size_t c = 0; c < 6; ++c)
            EXPECT_NEAR(moment[c], internal[6 * row + history_component[c]] * total_volume,
                        2e-2 * scale)
                << "step " << step << " component " << c;
    }
}

TEST(DemRunTool, AClampedRunWritesNoWallFile) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, R"(
[loading]
type = "uniaxial_tension"
axial_strain_rate = 20.0
[stop]
axial_strain = 1e-4
[output]
history_interval = 20
snapshot_at_end = true
)");
    const auto r = test::run_tool(
        "dem-run", {scene.string(), "-o", (dir / "result.h5").string(), "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto pvd = test::read_file(dir / "result.pvd");
    EXPECT_NE(pvd.find("step_"), std::string::npos);
    EXPECT_EQ(pvd.find("walls_"), std::string::npos) << pvd;
    for (const auto& e : fs::directory_iterator(dir / "result_vtp"))
        EXPECT_NE(e.path().filename().string().rfind("step_", 0), std::string::npos) << e.path();
}

TEST(DemRunTool, APathRunsItsStagesInOrderAndSaysWhyEachEnded) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, R"(
[loading]
type = "path"
[[loading.stage]]
kind = "hydrostatic"
mean_stress = 2e6
stress_rate = 2e10
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = 20.0
stop_axial_strain = 2e-4
[[loading.stage]]
kind = "triaxial_compression"
axial_strain_rate = 20.0
unload = true
stop_deviator = 0.5e6
[output]
history_interval = 20
)");
    const auto r = test::run_tool(
        "dem-run", {scene.string(), "-o", (dir / "result.h5").string(), "--threads", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto f = h5::File::open_read(dir / "result.h5");
    EXPECT_EQ(f.string_attribute("/", "loading"), "path");
    EXPECT_EQ(f.string_attribute("/", "stop_reason"), "deviator");
    EXPECT_EQ(f.string_attribute("/history/stage", "kinds"),
              "hydrostatic; triaxial_compression; triaxial_compression (unload)");
    // (The hold of so short a ramp ends by its time limit, which the reason says.)
    EXPECT_TRUE(std::regex_match(f.string_attribute("/history/stage", "ends"),
                                 std::regex("pressure_reached[^;]*; axial_strain; deviator")))
        << f.string_attribute("/history/stage", "ends");
    // Rows of each stage, in order.
    const auto stage = f.read<std::int64_t>("/history/stage");
    EXPECT_TRUE(std::is_sorted(stage.begin(), stage.end()));
    for (std::int64_t s : {0, 1, 2})
        EXPECT_GT(std::count(stage.begin(), stage.end(), s), 1) << s;
    const auto phase = f.read<std::int64_t>("/history/phase");
    for (std::size_t i = 0; i < stage.size(); ++i)
        EXPECT_EQ(phase[i], stage[i] == 0 ? 0 : 1);
}

TEST(DemRunTool, ATimeStepAboveTheCriticalOneFailsWithoutOutput) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression, "[numerics]\ntime_step = 1e-5\n");
    const auto r = test::run_tool("dem-run", {scene.string(), "-o", (dir / "result.h5").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("exceeds the critical time step"), std::string::npos) << r.err;
    // One error line, after the information lines.
    const auto error_line = r.err.find("dem-run: error: ");
    ASSERT_NE(error_line, std::string::npos);
    EXPECT_EQ(r.err.find('\n', error_line), r.err.size() - 1);
    EXPECT_FALSE(fs::exists(dir / "result.h5"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(DemRunTool, AnInterruptedRunWritesItsPartialHistory) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, R"(
[loading]
type = "uniaxial_compression"
axial_strain_rate = 1e-3
[stop]
axial_strain = 1e-2
)");
    const std::string out = (dir / "result.h5").string();
    for (int sig : {SIGINT, SIGHUP}) {
        fs::remove(out);
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const std::string bin = std::string(TOMODEM_BIN_DIR) + "/dem-run";
            const int null = ::open("/dev/null", O_WRONLY);
            ::dup2(null, STDERR_FILENO);
            ::execl(bin.c_str(), bin.c_str(), scene.c_str(), "-o", out.c_str(), "--threads", "1",
                    static_cast<char*>(nullptr));
            ::_exit(127);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));
        ::kill(pid, sig);
        int status = 0;
        ::waitpid(pid, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
        EXPECT_EQ(WTERMSIG(status), sig);
        const auto f = h5::File::open_read(out);
        EXPECT_EQ(f.string_attribute("/", "status"), "interrupted");
        EXPECT_GE(f.shape("/history/step")[0], 2u);
        EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    }
}

TEST(DemRunTool, TheSnapshotDirectoryKeepsWhatIsThere) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression, "snapshot_at_end = true\n");
    const std::string result = (dir / "result.h5").string();
    test::expect_directory_output_keeps_what_is_there(
        "dem-run",
        [&](const std::string& vtp_dir) {
            // The snapshots of NAME.pvd go in NAME_vtp/.
            const std::string pvd = vtp_dir.substr(0, vtp_dir.size() - 4) + ".pvd";
            return std::vector<std::string>{"-q", scene.string(), "-o", result, "--threads",
                                            "1",  "--snapshots",  pvd};
        },
        dir, "_vtp");
}

TEST(DemRunTool, AFailedResultWriteLeavesNoFile) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression);
    const auto out = dir / "result.h5";
    const auto r = test::run_tool_with_file_size_limit(
        4096, "dem-run", {"-q", scene.string(), "-o", out.string(), "--threads", "1"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("dem-run: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir / "result.xmf")); // it describes a result that is not there
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
    ASSERT_EQ(
        test::run_tool("dem-run", {"-q", scene.string(), "-o", out.string(), "--threads", "1"})
            .exit_code,
        0);
    ASSERT_GT(fs::file_size(out), 4096u); // the limit did cut the result short
}

TEST(DemRunTool, ADirectoryWhereTheDescriptionGoesIsRefusedBeforeTheRun) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression);
    fs::create_directory(dir / "result.xmf");
    const auto r = test::run_tool("dem-run", {scene.string(), "-o", (dir / "result.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("result.xmf"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("links per sphere"), std::string::npos) << "the run started: " << r.err;
    EXPECT_FALSE(fs::exists(dir / "result.h5"));
    EXPECT_TRUE(fs::is_directory(dir / "result.xmf"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(DemRunTool, AResultNameItsDescriptionCannotNameIsRefusedBeforeTheRun) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression);
    const auto r = test::run_tool("dem-run", {scene.string(), "-o", (dir / "a:b.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("holds a ':'"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("links per sphere"), std::string::npos) << "the run started: " << r.err;
    EXPECT_FALSE(fs::exists(dir / "a:b.h5"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}

TEST(DemRunTool, AResultOntoItsPackingOrItsReportIsRefused) {
    const auto dir = test::scratch_dir();
    const auto scene = write_scene(dir, compression);
    const auto before = fs::file_size(dir / "packing.h5");
    auto r = test::run_tool("dem-run", {scene.string(), "-o", (dir / "packing.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is also an input of this run"), std::string::npos) << r.err;
    EXPECT_EQ(fs::file_size(dir / "packing.h5"), before);
    r = test::run_tool("dem-run", {scene.string(), "-o", (dir / "r.h5").string(), "--report",
                                   (dir / "r.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is given for two outputs of this run"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "r.h5"));
    EXPECT_TRUE(test::leftover_temporaries(dir).empty());
}
