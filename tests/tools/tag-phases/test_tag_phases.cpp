// SPDX-License-Identifier: GPL-3.0-or-later
// tag-phases on the command line: the paper's 9449-sphere specimen on the bundled phantom
// (its ground truth stands in for segment-aggregates' output), and bad input.
#include "packing/packing.hpp"
#include "specimen_tool_checks.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

const fs::path truth = test::source_dir() / "sample_data" / "truth.vdb";

/// A 20 mm cube packed with about 9449 spheres (the paper's specimen), made in the test's own
/// scratch directory: ctest runs tests in parallel processes, so a shared one would race.
fs::path specimen_packing(const fs::path& dir) {
    test::run_ok("mesh-cube",
                 {"-q", "-o", (dir / "m.h5").string(), "--cube", "0.02", "--spheres", "9449"});
    test::run_ok("pack-spheres", {"-q", "-m", (dir / "m.h5").string(), "-o",
                                  (dir / "p.h5").string(), "--spheres", "9449"});
    return dir / "p.h5";
}

/// A packing of one sphere in a box of the given size (m), box at the origin.
fs::path one_sphere_packing(const fs::path& dir, double size, const std::string& name) {
    packing::Packing p;
    p.box = {{0, 0, 0}, {size, size, size}};
    p.add({size / 2, size / 2, size / 2}, size / 4);
    packing::write_packing(dir / name, p, "{}");
    return dir / name;
}

} // namespace

TEST(TagPhasesTool, ThePapersSpecimenKeepsThePhaseFractionsOfTheSegmentedCube) {
    const auto dir = test::scratch_dir();
    const auto specimen = specimen_packing(dir);
    const auto in = packing::read_packing(specimen);
    EXPECT_NEAR(static_cast<double>(in.size()) / 9449, 1, 0.05);
    // The paper's rule (phase at the centre) comes within about 0.6 % (the paper: 0.6 %); the
    // balanced rule brings every phase within the 0.5 % target.
    test::run_ok("tag-phases", {"-q", "-p", specimen.string(), "-l", truth.string(), "-o",
                                (dir / "c.h5").string(), "--report", (dir / "c.json").string()});
    const auto centre = test::read_json(dir / "c.json");
    EXPECT_EQ(centre["aggregate_id_source"], "connected components"); // a truth has no ids
    for (const char* phase : {"mortar", "aggregate", "pore"})
        EXPECT_LT(std::abs(centre["table1"][phase]["difference"].get<double>()), 0.01)
            << phase << ": " << centre["table1"][phase].dump();
    test::run_ok("tag-phases",
                 {"-q", "-p", specimen.string(), "-l", truth.string(), "-o",
                  (dir / "s.h5").string(), "--rule", "balanced", "--vtu",
                  (dir / "cells.vtu").string(), "--report", (dir / "r.json").string()});
    const auto j = test::read_json(dir / "r.json");
    for (const char* phase : {"mortar", "aggregate", "pore"}) {
        const auto& row = j["table1"][phase];
        EXPECT_LT(std::abs(row["difference"].get<double>()), 0.005) << phase << ": " << row.dump();
        EXPECT_GT(row["segmented_cube"].get<double>(), 0.01) << phase;
    }
    // Balancing only touches interface spheres: a few per cent of the spheres at most.
    EXPECT_GT(j["spheres_switched_by_balancing"].get<double>(), 0);
    EXPECT_LT(j["spheres_switched_by_balancing"].get<double>(),
              0.03 * static_cast<double>(in.size()));
    EXPECT_NEAR(j["cell_volume_over_box_volume"].get<double>(), 1, 1e-9);
    // Pore spheres are removed (the paper: 9449 -> 9113), about the pore fraction of them.
    const auto out = packing::read_packing(dir / "s.h5");
    const double removed =
        static_cast<double>(in.size() - out.size()) / static_cast<double>(in.size());
    EXPECT_NEAR(removed, j["table1"]["pore"]["segmented_cube"].get<double>(), 0.01);
    EXPECT_EQ(j["spheres_out"].get<std::size_t>(), out.size());
    EXPECT_GT(j["pores_in_cube"].get<int>(), 10);
    EXPECT_GT(j["pores_surviving_as_holes"].get<int>(), 0);
    EXPECT_LE(j["pores_surviving_as_holes"].get<int>(), j["pores_in_cube"].get<int>());
    // Phases and aggregate ids.
    ASSERT_EQ(out.aggregate_id.size(), out.size());
    std::set<std::int32_t> ids;
    for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_TRUE(out.phase[i] == 1 || out.phase[i] == 2);
        EXPECT_EQ(out.aggregate_id[i] >= 0, out.phase[i] == 2) << i;
        if (out.aggregate_id[i] >= 0)
            ids.insert(out.aggregate_id[i]);
    }
    EXPECT_EQ(static_cast<int>(ids.size()), j["aggregate_ids"].get<int>());
    EXPECT_GT(ids.size(), 20u);
    EXPECT_EQ(*ids.rbegin() + 1, static_cast<int>(ids.size())); // numbered 0..K-1
    // In the scan frame, centred on the cylinder's axis (the phantom: 32 mm wide, 128 voxels).
    EXPECT_NEAR(0.5 * (out.box.min[0] + out.box.max[0]), 0.016, 2.5e-4);
    std::ifstream vtu(dir / "cells.vtu");
    std::stringstream text;
    text << vtu.rdbuf();
    EXPECT_NE(text.str().find("NumberOfCells=\"" + std::to_string(in.size()) + "\""),
              std::string::npos);
}

TEST(TagPhasesTool, VolumeRuleAndExplicitPlacement) {
    const auto dir = test::scratch_dir();
    const auto specimen = specimen_packing(dir);
    test::run_ok("tag-phases", {"-q", "-p", specimen.string(), "-l", truth.string(), "-o",
                                (dir / "s.h5").string(), "--rule", "volume", "--centre", "0.016",
                                "0.016", "0.017", "--report", (dir / "r.json").string()});
    const auto j = test::read_json(dir / "r.json");
    EXPECT_EQ(j["rule"], "volume");
    const auto out = packing::read_packing(dir / "s.h5");
    EXPECT_NEAR(out.box.min[2], 0.007, 1e-12);
    EXPECT_NEAR(out.box.max[2], 0.027, 1e-12);
    EXPECT_GT(j["spheres_removed_in_pores"].get<int>(), 0);
}

TEST(TagPhasesTool, BadInput) {
    const auto dir = test::scratch_dir();
    const auto out = dir / "s.h5";
    // A 25 mm cube does not fit in the 28.8 mm cylinder.
    test::expect_rejected("tag-phases",
                          {"-p", one_sphere_packing(dir, 0.025, "big.h5").string(), "-l",
                           truth.string(), "-o", out.string()},
                          out, "background voxels");
    test::expect_rejected("tag-phases",
                          {"-p", one_sphere_packing(dir, 0.01, "p.h5").string(), "-l",
                           truth.string(), "-o", out.string(), "--centre", "0.016", "0.016",
                           "0.030"},
                          out, "beyond the scan volume");
    // A packing in millimetres written as metres, and one in micrometres.
    test::expect_rejected("tag-phases",
                          {"-p", one_sphere_packing(dir, 20, "mm.h5").string(), "-l",
                           truth.string(), "-o", out.string()},
                          out, "are both in metres");
    test::expect_rejected("tag-phases",
                          {"-p", one_sphere_packing(dir, 2e-5, "um.h5").string(), "-l",
                           truth.string(), "-o", out.string()},
                          out, "less than two voxels");
    // An empty label volume, a volume without the grid, a grid with foreign codes.
    {
        volume::VdbWriter w("{}");
        w.add_labels("phases", volume::Volume<std::uint8_t>({16, 16, 16}, {1e-3, 1e-3, 1e-3}, 0));
        w.write(dir / "empty.vdb");
        volume::VdbWriter v("{}");
        v.add_labels("phases", volume::Volume<std::uint8_t>({16, 16, 16}, {1e-3, 1e-3, 1e-3}, 9));
        v.write(dir / "nine.vdb");
    }
    const auto p = one_sphere_packing(dir, 0.01, "p.h5").string();
    test::expect_rejected("tag-phases",
                          {"-p", p, "-l", (dir / "empty.vdb").string(), "-o", out.string()}, out,
                          "no specimen voxel");
    test::expect_rejected("tag-phases",
                          {"-p", p, "-l", (dir / "nine.vdb").string(), "-o", out.string()}, out,
                          "label 9");
    test::expect_rejected(
        "tag-phases", {"-p", p, "-l", truth.string(), "--grid", "aggregates", "-o", out.string()},
        out, "aggregates");
    test::expect_rejected("tag-phases",
                          {"-p", p, "-l", truth.string(), "-o", out.string(), "--rule", "mean"},
                          out, "mean");
}

// A label volume made elsewhere (Fiji, porespy) comes as an 8-bit TIFF or MetaImage: tag-phases
// reads it as it reads the .vdb, and tags the same phases.
TEST(TagPhasesTool, LabelsAsTiffOrMetaImageTagAsTheVdb) {
    const auto dir = test::scratch_dir();
    test::run_ok("mesh-cube",
                 {"-q", "-o", (dir / "m.h5").string(), "--cube", "0.02", "--spheres", "2000"});
    test::run_ok("pack-spheres", {"-q", "-m", (dir / "m.h5").string(), "-o",
                                  (dir / "p.h5").string(), "--spheres", "2000"});
    auto tag = [&](const fs::path& labels, const std::string& out) {
        test::run_ok("tag-phases", {"-q", "-p", (dir / "p.h5").string(), "-l", labels.string(),
                                    "-o", (dir / out).string()});
        return packing::read_packing(dir / out);
    };
    const auto from_vdb = tag(truth, "vdb.h5");
    for (const std::string form : {"truth.tif", "truth.mhd"}) {
        test::run_ok("convert-scan",
                     {"-q", truth.string(), (dir / form).string(), "--grid", "phases"});
        const auto other = tag(dir / form, form + ".h5");
        ASSERT_EQ(other.size(), from_vdb.size()) << form;
        EXPECT_EQ(other.phase, from_vdb.phase) << form;
    }
    // A gray-level scan is no label volume: one line, nothing written.
    volume::Volume<std::uint16_t> gray({8, 8, 8}, {1e-3, 1e-3, 1e-3}, 30000);
    volume::write_multipage_tiff(dir / "gray.tif", gray, 16, "");
    const auto r =
        test::run_tool("tag-phases", {"-p", (dir / "p.h5").string(), "-l",
                                      (dir / "gray.tif").string(), "-o", (dir / "no.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is no label volume"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "no.h5"));
}

// segment-aggregates writes its grains' ids beside TIFF, MetaImage or NRRD phases
// (--aggregate-ids), as the .vdb's; tag-phases given them numbers the aggregate spheres as from the
// .vdb, where from the phases alone touching grains become one aggregate.
TEST(TagPhasesTool, AggregateIdsBesideTiffMetaImageOrNrrdPhasesTagAsTheVdb) {
    const auto dir = test::scratch_dir();
    const std::string scan = (dir / "scan").string(), pores = (dir / "pores.vdb").string();
    test::run_ok("make-phantom", {"-q", "--size", "64", "--seed", "5108", "--touching-aggregates",
                                  "-o", scan, "-t", (dir / "truth.vdb").string()});
    test::run_ok("segment-pores", {"-q", scan, "-o", pores});
    test::run_ok("segment-aggregates",
                 {"-q", scan, "--pores", pores, "-o", (dir / "phases.vdb").string()});
    const auto vdb_ids = volume::read_vdb_ids(dir / "phases.vdb", "aggregate_ids");
    for (const std::string form : {".tif", ".mhd", ".nrrd"})
        test::run_ok("segment-aggregates",
                     {"-q", scan, "--pores", pores, "-o", (dir / ("phases" + form)).string(),
                      "--aggregate-ids", (dir / ("ids" + form)).string()});
    test::run_ok("mesh-cube",
                 {"-q", "-o", (dir / "m.h5").string(), "--cube", "0.008", "--spheres", "2000"});
    test::run_ok("pack-spheres", {"-q", "-m", (dir / "m.h5").string(), "-o",
                                  (dir / "p.h5").string(), "--spheres", "2000"});
    auto tag = [&](std::vector<std::string> labels, const std::string& out) {
        std::vector<std::string> args = {"-q", "-p", (dir / "p.h5").string(), "-o",
                                         (dir / out).string()};
        args.insert(args.end(), labels.begin(), labels.end());
        test::run_ok("tag-phases", args);
        return packing::read_packing(dir / out);
    };
    auto aggregates = [](const packing::Packing& p) {
        std::set<std::int32_t> ids(p.aggregate_id.begin(), p.aggregate_id.end());
        ids.erase(-1);
        return ids.size();
    };
    const auto from_vdb = tag({"-l", (dir / "phases.vdb").string()}, "vdb.h5");
    for (const std::string form : {".tif", ".mhd", ".nrrd"}) {
        SCOPED_TRACE(form);
        const auto ids = volume::read_id_volume(dir / ("ids" + form));
        EXPECT_EQ(ids.values, vdb_ids.values);
        const auto with_ids = tag({"-l", (dir / ("phases" + form)).string(), "--aggregate-ids",
                                   (dir / ("ids" + form)).string()},
                                  "ids" + form + ".h5");
        EXPECT_EQ(with_ids.phase, from_vdb.phase);
        EXPECT_EQ(with_ids.aggregate_id, from_vdb.aggregate_id);
        const auto without = tag({"-l", (dir / ("phases" + form)).string()}, form + ".h5");
        std::printf("%s: %zu aggregates with the ids, %zu from the phases alone\n", form.c_str(),
                    aggregates(with_ids), aggregates(without));
        EXPECT_LT(aggregates(without), aggregates(with_ids));
    }
    test::expect_rejected("segment-aggregates",
                          {scan, "--pores", pores, "-o", (dir / "x.tif").string(),
                           "--aggregate-ids", (dir / "x.vdb").string()},
                          dir / "x.tif", "--aggregate-ids writes .tif/.tiff, .mhd or .nrrd");
}
