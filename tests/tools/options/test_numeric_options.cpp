// SPDX-License-Identifier: GPL-3.0-or-later
// Every numeric option of every tool refuses what it cannot mean (NaN, infinities, negative or
// zero counts, fractions outside [0, 1]) with one line naming the option, before any work
// (tests/cli/test_option_checks.cpp: which values pass).
#include "test_support.hpp"

#include <algorithm>
#include <gtest/gtest.h>

using namespace tomodem;
namespace fs = std::filesystem;

namespace {

enum class Kind { positive, non_negative, fraction, finite };

struct Case {
    std::string tool, option;
    Kind kind;
    /// The option's other values, when it takes several (the bad one comes last).
    std::vector<std::string> before = {};
};

std::vector<std::string> bad_values(Kind kind) {
    switch (kind) {
    case Kind::positive:
        return {"nan", "inf", "-1", "0", "1,5"};
    case Kind::non_negative:
        return {"nan", "-inf", "-1", "-0.5"};
    case Kind::fraction:
        return {"nan", "-0.1", "1.5"};
    case Kind::finite:
        return {"nan", "inf", "-inf"};
    }
    return {};
}

/// The arguments each tool needs besides the option (nothing is read before the check).
std::vector<std::string> required_args(const std::string& tool, const fs::path& dir) {
    const std::string d = dir.string();
    const std::string existing = (test::source_dir() / "sample_data" / "truth.vdb").string();
    if (tool == "convert-scan" || tool == "import-packing")
        return {d + "/in.tif", d + "/out.tif"};
    if (tool == "calibrate")
        return {d + "/scene.toml", "-o", d + "/m.toml"};
    if (tool == "dem-run")
        return {d + "/scene.toml", "-o", d + "/r.h5"};
    if (tool == "extract-curves")
        return {existing, "-o", d + "/c.csv"};
    if (tool == "make-phantom")
        return {"-o", d + "/scan", "-t", d + "/truth.vdb"};
    if (tool == "mesh-cube")
        return {"-o", d + "/m.h5"};
    if (tool == "pack-spheres")
        return {"-m", d + "/m.h5", "-o", d + "/p.h5"};
    if (tool == "segment-aggregates")
        return {d + "/scan", "--pores", d + "/p.vdb", "-o", d + "/a.vdb"};
    if (tool == "segment-pores")
        return {d + "/scan", "-o", d + "/p.vdb"};
    if (tool == "score-segmentation")
        return {existing, "-t", existing};
    return {"-p", d + "/p.h5", "-l", d + "/l.vdb", "-o", d + "/t.h5"}; // tag-phases
}

const std::vector<Case> cases = {
    {"calibrate", "--young-modulus", Kind::positive},
    {"calibrate", "--poisson-ratio", Kind::fraction},
    {"calibrate", "--young-tolerance", Kind::fraction},
    {"calibrate", "--run-steps", Kind::positive},
    {"calibrate", "--max-runs", Kind::positive},
    {"calibrate", "--threads", Kind::non_negative},
    {"convert-scan", "--voxel-size", Kind::positive, {"1e-4", "1e-4"}},
    {"convert-scan", "--bin", Kind::positive},
    {"dem-run", "--threads", Kind::non_negative},
    {"dem-run", "--max-steps", Kind::positive},
    {"dem-run", "--checkpoint-every", Kind::positive},
    {"dem-run", "--checkpoint-minutes", Kind::positive},
    {"extract-curves", "--smoothing", Kind::non_negative},
    {"extract-curves", "--peak-drop", Kind::fraction},
    {"extract-curves", "--plateau-slope", Kind::non_negative},
    {"extract-curves", "--confinement-tolerance", Kind::fraction},
    {"import-packing", "--box", Kind::finite, {"0", "0", "0", "1", "1"}},
    {"import-packing", "--density", Kind::positive},
    {"make-phantom", "--size", Kind::positive},
    {"make-phantom", "--slices", Kind::positive},
    {"make-phantom", "--voxel-size", Kind::positive},
    {"make-phantom", "--mortar", Kind::fraction},
    {"make-phantom", "--aggregates", Kind::fraction},
    {"make-phantom", "--pores", Kind::fraction},
    {"make-phantom", "--aggregate-min-diameter", Kind::positive},
    {"make-phantom", "--aggregate-max-diameter", Kind::positive},
    {"make-phantom", "--pore-min-diameter", Kind::positive},
    {"make-phantom", "--pore-max-diameter", Kind::positive},
    {"make-phantom", "--noise", Kind::non_negative},
    {"make-phantom", "--blur", Kind::non_negative},
    {"make-phantom", "--cupping", Kind::fraction},
    {"make-phantom", "--seed", Kind::non_negative},
    {"mesh-cube", "--cube", Kind::positive},
    {"mesh-cube", "--box", Kind::positive, {"0.01", "0.01"}},
    {"mesh-cube", "--edge-length", Kind::positive},
    {"mesh-cube", "--spheres", Kind::positive},
    {"mesh-cube", "--radius-ratio", Kind::positive},
    {"pack-spheres", "--radius-ratio", Kind::positive},
    {"pack-spheres", "--mean-radius-factor", Kind::positive},
    {"pack-spheres", "--spheres", Kind::positive},
    {"pack-spheres", "--max-overlap-rate", Kind::non_negative},
    {"pack-spheres", "--seed", Kind::non_negative},
    {"pack-spheres", "--threads", Kind::non_negative},
    {"segment-aggregates", "--window", Kind::positive},
    {"segment-aggregates", "--threshold", Kind::finite},
    {"segment-aggregates", "--min-aggregate-size", Kind::non_negative},
    {"segment-aggregates", "--grain-h", Kind::non_negative},
    {"segment-aggregates", "--slice", Kind::non_negative},
    {"segment-aggregates", "--voxel-size", Kind::positive},
    {"segment-pores", "--min-pore-voxels", Kind::non_negative},
    {"segment-pores", "--voxel-size", Kind::positive},
    {"score-segmentation", "--size-class", Kind::positive},
    {"score-segmentation", "--min-aggregate-size", Kind::non_negative},
    {"tag-phases", "--centre", Kind::finite, {"0", "0"}},
    {"tag-phases", "--threads", Kind::non_negative},
};

} // namespace

TEST(NumericOptions, EveryToolRefusesNonFiniteNegativeAndZeroValuesWithOneLine) {
    const auto dir = test::scratch_dir();
    for (const auto& c : cases) {
        for (const auto& bad : bad_values(c.kind)) {
            auto args = required_args(c.tool, dir);
            args.push_back(c.option);
            args.insert(args.end(), c.before.begin(), c.before.end());
            args.push_back(bad);
            const auto r = test::run_tool(c.tool, args);
            const std::string what = c.tool + " " + c.option + " " + bad;
            EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << "\n" << r.err;
            // Among several values CLI11 takes "-inf" for an option, and says so.
            if (!c.before.empty() && bad == "-inf")
                continue;
            EXPECT_EQ(r.err.rfind(c.tool + ": error: " + c.option + ": must be a finite number", 0),
                      0u)
                << what << "\n"
                << r.err;
            EXPECT_NE(r.err.find("'" + bad + "'"), std::string::npos) << what << "\n" << r.err;
        }
    }
    EXPECT_TRUE(fs::is_empty(dir)); // no tool got as far as writing
}
