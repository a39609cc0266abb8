// SPDX-License-Identifier: GPL-3.0-or-later
// Every name documented in docs/formats.md must be present in a file the tools produce, and
// every stop reason dem-run writes must be documented there.
#include "core/stop_reasons.hpp"
#include "h5/file.hpp"
#include "test_support.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

/// formats_doc_table's rows with the backticks removed.
std::vector<std::vector<std::string>> table_after(const std::string& marker) {
    auto rows = test::formats_doc_table(marker);
    for (auto& row : rows)
        for (auto& cell : row)
            cell.erase(std::remove(cell.begin(), cell.end(), '`'), cell.end());
    return rows;
}

/// Backticked names on the line that starts with `prefix` (e.g. "Root attributes:") in a section.
std::vector<std::string> names_on_line(const std::string& heading, const std::string& prefix) {
    std::ifstream in(test::source_dir() / "docs" / "formats.md");
    std::string line, text;
    bool in_section = false, collecting = false;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) == 0)
            in_section = line.find(heading) != std::string::npos;
        if (in_section && line.rfind(prefix, 0) == 0)
            collecting = true;
        else if (collecting && line.empty())
            break;
        if (collecting)
            text += line + " ";
    }
    std::vector<std::string> names;
    const std::regex tick("`([A-Za-z_/]+)`");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), tick);
         it != std::sregex_iterator(); ++it)
        names.push_back((*it)[1]);
    return names;
}

// Each test makes its own files in its own scratch directory: ctest runs them in parallel.
fs::path make_phantom_files() {
    const auto dir = test::scratch_dir();
    const auto r =
        test::run_tool("make-phantom", {"--size", "32", "-o", (dir / "scan").string(), "-t",
                                        (dir / "truth.vdb").string(), "--truth-objects",
                                        (dir / "objects.vdb").string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir;
}

fs::path make_packing_file() {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "p.txt") << "0 0 0 1\n3 0 0 1\n";
    const auto r = test::run_tool("import-packing",
                                  {(dir / "p.txt").string(), (dir / "packing.h5").string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir / "packing.h5";
}

} // namespace

TEST(FormatsDoc, ScanSidecarKeysArePresent) {
    std::ifstream in(make_phantom_files() / "scan" / "scan.json");
    const auto j = nlohmann::json::parse(in);
    const auto rows = table_after("Slice-directory sidecar");
    ASSERT_GE(rows.size(), 3u);
    for (const auto& row : rows)
        EXPECT_TRUE(j.contains(row.at(0))) << row.at(0);
}

TEST(FormatsDoc, PackingDatasetsAndAttributesArePresent) {
    const auto f = h5::File::open_read(make_packing_file());
    const auto rows = table_after("## Sphere packing");
    ASSERT_GE(rows.size(), 6u);
    for (const auto& row : rows) {
        // "`/box/min`, `/box/max`" documents two datasets in one row.
        std::stringstream names(row.at(0));
        std::string name;
        while (std::getline(names, name, ',')) {
            name = std::regex_replace(name, std::regex("^\\s+|\\s+$"), "");
            if (name == "/spheres/aggregate_id")
                continue; // written by tag-phases only
            EXPECT_TRUE(f.exists(name)) << name << " is documented but not written";
        }
    }
    const auto attributes = names_on_line("Sphere packing", "Root attributes:");
    ASSERT_GE(attributes.size(), 4u);
    for (const auto& a : attributes)
        EXPECT_TRUE(f.has_attribute("/", a)) << a << " is documented but not written";
}

TEST(FormatsDoc, VdbGridsOfEveryProducerArePresent) {
    const auto dir = make_phantom_files();
    const auto scan = (dir / "scan").string();
    auto r = test::run_tool("segment-pores", {scan, "-o", (dir / "pores.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("segment-aggregates", {scan, "--pores", (dir / "pores.vdb").string(), "-o",
                                              (dir / "aggregates.vdb").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::map<std::string, fs::path> producers = {
        {"make-phantom truth", dir / "truth.vdb"},
        {"make-phantom object truth", dir / "objects.vdb"},
        {"segment-pores output", dir / "pores.vdb"},
        {"segment-aggregates output", dir / "aggregates.vdb"}};
    const std::map<std::string, std::string> types = {
        {"BoolGrid", "bool"}, {"Int32Grid", "int32"}, {"FloatGrid", "float"}};
    const auto rows = table_after("## VDB volumes");
    ASSERT_GE(rows.size(), 5u);
    for (const auto& row : rows) {
        const auto it = producers.find(row.at(0));
        ASSERT_NE(it, producers.end()) << "no producer for the row '" << row.at(0) << "'";
        const auto grids = volume::list_vdb_grids(it->second);
        const auto g =
            std::find_if(grids.begin(), grids.end(),
                         [&](const volume::VdbGridInfo& info) { return info.name == row.at(1); });
        ASSERT_NE(g, grids.end()) << row.at(0) << ": grid " << row.at(1) << " not written";
        EXPECT_EQ(g->type, types.at(row.at(2))) << row.at(1);
        for (const char* meta : {"volume_dims", "voxel_size_unit", "provenance"})
            EXPECT_TRUE(g->metadata.strings.count(meta) || g->metadata.numbers.count(meta))
                << row.at(1) << " lacks " << meta;
    }
}

TEST(FormatsDoc, TextPackingColumnsAreTheExportHeader) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "p.csv")
        << "x,y,z,r,id,phase,aggregate_id\n0,0,0,1,4,2,0\n3,0,0,1,5,1,-1\n";
    auto r =
        test::run_tool("import-packing", {(dir / "p.csv").string(), (dir / "p.h5").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_tool("import-packing",
                       {(dir / "p.h5").string(), (dir / "out.csv").string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(dir / "out.csv");
    std::string line;
    while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    }
    std::vector<std::string> documented;
    for (const auto& row : table_after("Columns of the `csv` export")) {
        std::stringstream names(row.at(0));
        std::string name;
        while (std::getline(names, name, ','))
            documented.push_back(std::regex_replace(name, std::regex("^\\s+|\\s+$"), ""));
    }
    std::string expected;
    for (const auto& name : documented)
        expected += (expected.empty() ? "" : ",") + name;
    EXPECT_EQ(line, expected);
}

namespace {

/// The backticked words of the line of docs/formats.md that starts with `start`.
std::vector<std::string> backticked_on_line_starting(const std::string& start) {
    std::ifstream in(test::source_dir() / "docs" / "formats.md");
    std::string line;
    while (std::getline(in, line) && line.rfind(start, 0) != 0) {
    }
    std::vector<std::string> words;
    for (std::size_t open = line.find('`'); open != std::string::npos;) {
        const std::size_t close = line.find('`', open + 1);
        if (close == std::string::npos)
            break;
        words.push_back(line.substr(open + 1, close - open - 1));
        open = line.find('`', close + 1);
    }
    return words;
}

} // namespace

TEST(FormatsDoc, EveryStopReasonIsDocumented) {
    const auto run_reasons = backticked_on_line_starting("| `stop_reason` |");
    const auto stage_ends = backticked_on_line_starting("| `/history/stage` |");
    ASSERT_FALSE(run_reasons.empty());
    ASSERT_FALSE(stage_ends.empty());
    const auto documented = [](const std::vector<std::string>& words, std::string_view reason) {
        return std::find(words.begin(), words.end(), reason) != words.end();
    };
    for (const auto reason : stop_reason::all) {
        EXPECT_TRUE(documented(run_reasons, reason)) << reason << " (stop_reason)";
        // A run ends without ending its stage only at max_steps or on a signal.
        if (reason != stop_reason::max_steps && reason != stop_reason::interrupted) {
            EXPECT_TRUE(documented(stage_ends, reason)) << reason << " (ends)";
        }
    }
}
