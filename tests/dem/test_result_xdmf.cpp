// SPDX-License-Identifier: GPL-3.0-or-later
// The XDMF description of a result against the result itself: every DataItem names a dataset
// that exists with the declared dimensions and number type, the history is one point per row
// with every /history dataset as columns, the snapshots' spheres appear only when there are
// snapshots, at their times, and names that XML must escape (the file's, the provenance's "--")
// come through.
#include "dem/io/result_file.hpp"
#include "h5/file.hpp"
#include "test_support.hpp"
#include "test_xdmf.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace tomodem;
using namespace tomodem::dem;
namespace fs = std::filesystem;

namespace {

std::vector<loading::HistoryRecord> history(std::size_t rows) {
    std::vector<loading::HistoryRecord> h(rows);
    for (std::size_t i = 0; i < rows; ++i) {
        h[i].step = static_cast<std::int64_t>(10 * i);
        h[i].time = 1e-7 * static_cast<double>(i) / 3; // not short in decimal
        for (std::size_t c = 0; c < 6; ++c)
            h[i].strain_gauges[c] = -1e-5 * static_cast<double>(i * 6 + c);
        h[i].contacts = static_cast<std::int64_t>(i);
    }
    return h;
}

io::SphereSnapshots spheres(const std::vector<loading::HistoryRecord>& h,
                            const std::vector<std::size_t>& rows, std::size_t n) {
    io::SphereSnapshots s;
    for (std::size_t i = 0; i < n; ++i) {
        s.radius.push_back(1e-3 * static_cast<double>(i + 1));
        s.id.push_back(static_cast<std::int64_t>(100 + i));
        s.phase.push_back(static_cast<std::uint8_t>(1 + i % 2));
        s.aggregate_id.push_back(i % 2 ? 0 : -1);
    }
    for (auto row : rows) {
        io::SphereSnapshot at;
        at.step = h[row].step;
        at.time = h[row].time;
        for (std::size_t i = 0; i < 3 * n; ++i) {
            at.position.push_back(static_cast<double>(row + i));
            at.displacement.push_back(1e-6 * static_cast<double>(i));
            at.velocity.push_back(-1e-3 * static_cast<double>(i));
        }
        at.volume.assign(n, 1e-9);
        at.stress.assign(6 * n, -1e6);
        s.at.push_back(at);
    }
    return s;
}

const char* provenance =
    R"({"tool":"dem-run","command_line":"dem-run --threads 1 -o 'a&b<c>.h5'"})";

io::ResultMetadata metadata() {
    io::ResultMetadata m;
    m.provenance_json = provenance;
    return m;
}

/// The history's columns as write_result_xdmf names them.
std::vector<std::string> history_columns() {
    std::vector<std::string> names = {"step", "time", "time_step", "phase", "stage"};
    for (const char* t : {"strain_gauges", "strain_platens", "stress_walls", "stress_internal"})
        for (const char* c : {"xx", "yy", "zz", "yz", "xz", "xy"})
            names.push_back(std::string(t) + "_" + c);
    for (const char* w : {"x-", "x+", "y-", "y+", "z-", "z+"})
        names.push_back(std::string("wall_position_") + w);
    names.push_back("unbalanced_force_ratio");
    for (const char* e :
         {"boundary_work", "elastic", "damping", "friction", "fracture", "compaction", "kinetic"})
        names.push_back(std::string("energy_") + e);
    for (const char* l : {"links_intact", "links_broken_tension", "links_broken_shear", "contacts"})
        names.push_back(l);
    return names;
}

} // namespace

TEST(ResultXdmf, WithoutSnapshotsItDescribesTheHistoryAlone) {
    const auto dir = test::scratch_dir();
    // A name XML must escape, in a DataItem's text.
    const std::string name = "a&b<c>.h5";
    const auto h = history(7);
    const io::SphereSnapshots none;
    io::write_result(dir / name, metadata(), h, &none);
    io::write_result_xdmf(dir / "a.xmf", name, h.size(), &none, provenance);

    const auto check = test::check_xdmf(dir / "a.xmf");
    EXPECT_TRUE(check.problems.empty()) << fmt::format("{}", fmt::join(check.problems, "\n"));
    ASSERT_EQ(check.grids.size(), 1u);
    EXPECT_EQ(check.grids[0].name, "history");
    EXPECT_EQ(check.grids[0].points, h.size());
    EXPECT_FALSE(check.grids[0].has_time);
    EXPECT_EQ(check.grids[0].attributes, history_columns());
    EXPECT_TRUE(check.collections.empty());
    EXPECT_FALSE(h5::File::open_read(dir / name).exists("/snapshots"));
    // The comment may not hold "--", and reads back as the provenance.
    EXPECT_EQ(check.provenance_json.find("--"), std::string::npos) << check.provenance_json;
    EXPECT_EQ(nlohmann::json::parse(check.provenance_json), nlohmann::json::parse(provenance));
}

TEST(ResultXdmf, SnapshotsAreSphereCloudsAtTheirHistoryTimes) {
    const auto dir = test::scratch_dir();
    const auto h = history(9);
    const std::vector<std::size_t> rows = {2, 5, 8};
    const std::size_t n = 4;
    const auto s = spheres(h, rows, n);
    io::write_result(dir / "r.h5", metadata(), h, &s);
    io::write_result_xdmf(dir / "r.xmf", "r.h5", h.size(), &s, provenance);

    const auto check = test::check_xdmf(dir / "r.xmf");
    EXPECT_TRUE(check.problems.empty()) << fmt::format("{}", fmt::join(check.problems, "\n"));
    ASSERT_EQ(check.grids.size(), 1 + rows.size());
    const std::vector<std::string> steps = {"step_000000020", "step_000000050", "step_000000080"};
    EXPECT_EQ(check.collections.at("spheres"), steps);
    const auto f = h5::File::open_read(dir / "r.h5");
    const auto times = f.read<double>("/history/time");
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const auto& g = check.grids[1 + k];
        EXPECT_EQ(g.name, steps[k]);
        EXPECT_EQ(g.points, n);
        ASSERT_TRUE(g.has_time);
        EXPECT_EQ(g.time, times[rows[k]]) << g.name; // exactly: written in its shortest exact form
        const std::vector<std::string> arrays = {"radius",       "id",           "phase",
                                                 "aggregate_id", "displacement", "velocity",
                                                 "volume",       "stress"};
        EXPECT_EQ(g.attributes, arrays);
        EXPECT_EQ(f.read<double>("/snapshots/" + steps[k] + "/position"), s.at[k].position);
    }
    EXPECT_EQ(f.read<std::int64_t>("/snapshots/step"), (std::vector<std::int64_t>{20, 50, 80}));
    EXPECT_EQ(f.read<std::int32_t>("/snapshots/aggregate_id"), s.aggregate_id);
}
