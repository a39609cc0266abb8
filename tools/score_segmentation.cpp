// SPDX-License-Identifier: GPL-3.0-or-later
// score-segmentation: a three-phase segmentation against a ground-truth label volume (e.g.
// make-phantom's truth): Dice per phase, phase-fraction errors, confusion matrix.
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "segment/components.hpp"
#include "segment/label_output.hpp"
#include "segment/scoring.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <iostream>
#include <optional>

using namespace tomodem;
using volume::Phase;

namespace {

/// Face-connected components of one phase as ids.
volume::Volume<std::int32_t> components_of(const volume::Volume<std::uint8_t>& phases, int phase) {
    volume::Volume<std::uint8_t> mask(phases.dims, phases.voxel_size_m, 0);
    for (std::size_t i = 0; i < mask.size(); ++i)
        mask.values[i] = phases.values[i] == phase;
    return segment::Components(mask).ids();
}

/// (segmented - truth) / truth count.
double count_error(const segment::ObjectScore& s) {
    if (s.truth_count == 0)
        return 0;
    return (static_cast<double>(s.segmented_count) - static_cast<double>(s.truth_count)) /
           static_cast<double>(s.truth_count);
}

nlohmann::json object_report(const segment::ObjectScore& s, double min_diameter_m) {
    auto matches = nlohmann::json::array();
    for (const auto& m : s.matches)
        matches.push_back({m.truth_id, m.truth_diameter_m, m.segmented_id, m.dice});
    return {{"truth_count", s.truth_count},
            {"segmented_count", s.segmented_count},
            {"count_error", count_error(s)},
            {"size_class_m", s.truth_grading.bin_width_m},
            {"min_diameter_m", min_diameter_m},
            {"truth_grading", s.truth_grading.volume_fraction},
            {"segmented_grading", s.segmented_grading.volume_fraction},
            {"grading_max_error", s.grading_max_error},
            {"matched_dice_mean", s.matched_dice_mean},
            {"matched_dice_median", s.matched_dice_median},
            {"matches",
             {{"columns", {"truth_id", "truth_equivalent_diameter_m", "segmented_id", "dice"}},
              {"rows", matches}}}};
}

} // namespace

int main(int argc, char** argv) {
    cli::Tool tool("score-segmentation",
                   "Score a phase volume (0 background, 1 mortar, 2 aggregate, 3 pore) against a "
                   "ground truth: Dice per phase, phase fractions of the specimen and their "
                   "errors, confusion matrix; with --truth-objects, the aggregates and pores as "
                   "objects too. Prints a table; --report writes the figures.");
    std::string segmented, truth, truth_objects, grid = "phases", truth_grid = "phases";
    double size_class_mm = 1, min_size_mm = 0, min_pore_mm = 0;
    auto& app = tool.app();
    app.add_option("segmented", segmented,
                   "Segmentation: .vdb (Int32Grid), or an 8-bit slice directory, .tif/.tiff, "
                   ".mhd or .nrrd of phase codes")
        ->required();
    app.add_option("-t,--truth", truth, "Ground truth, in the same forms")->required();
    app.add_option("--grid", grid, "Grid of a .vdb segmentation")->capture_default_str();
    app.add_option("--truth-grid", truth_grid, "Grid of a .vdb truth")->capture_default_str();
    app.add_option("--truth-objects", truth_objects,
                   "Object truth (.vdb, Int32Grids 'aggregate_ids' and 'pore_ids', as make-phantom "
                   "--truth-objects writes): adds object counts, grading curves (volume fraction "
                   "per class of equivalent diameter) and each truth object's Dice with the "
                   "segmented object it overlaps most. Segmented aggregates are the "
                   "segmentation's 'aggregate_ids' grid (segment-aggregates), or the "
                   "face-connected components of its aggregate phase without one; segmented "
                   "pores are the components of its pore phase");
    app.add_option("--size-class", size_class_mm, "Width of the grading's size classes, mm")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--min-aggregate-size", min_size_mm,
                   "Aggregates of smaller equivalent diameter, truth or segmented, are left out "
                   "of the object scores, mm (set it to segment-aggregates' "
                   "--min-aggregate-size, 1.5 by default: else the truth's aggregates cut to "
                   "fragments by the scan's faces count as misses)")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--min-pore-size", min_pore_mm,
                   "Pores of smaller equivalent diameter, truth or segmented, are left out of the "
                   "object scores, mm: a pore of a voxel or two, blurred, is no darker than the "
                   "mortar's texture, so no threshold can find it (docs/pipelines.md)")
        ->capture_default_str()
        ->check(cli::non_negative());

    return tool.run(argc, argv, [&](cli::Run& run) {
        run.add_input(segmented);
        run.add_input(truth);
        if (!(size_class_mm > 0))
            throw InputError("--size-class must be positive");
        if (!(min_size_mm >= 0))
            throw InputError("--min-aggregate-size must be >= 0");
        const auto phases = segment::read_labels(segmented, grid);
        const auto s = segment::score_segmentation(segment::read_labels(truth, truth_grid), phases);
        std::cout << fmt::format("{:<11}{:>8}{:>14}{:>14}{:>14}\n", "phase", "Dice", "truth frac",
                                 "segm. frac", "error");
        for (int p = Phase::background; p < phase_count; ++p) {
            const auto u = static_cast<std::size_t>(p);
            if (p == Phase::background)
                std::cout << fmt::format("{:<11}{:>8.4f}\n", volume::phase_name(p), s.dice[u]);
            else
                std::cout << fmt::format("{:<11}{:>8.4f}{:>13.3f}%{:>13.3f}%{:>+13.3f}%\n",
                                         volume::phase_name(p), s.dice[u],
                                         100 * s.truth_fraction[u], 100 * s.segmented_fraction[u],
                                         100 * s.fraction_error(p));
        }
        std::cout << "confusion matrix (rows: truth, columns: segmentation; voxels)\n";
        std::cout << fmt::format("{:<11}", "");
        for (int p = Phase::background; p < phase_count; ++p)
            std::cout << fmt::format("{:>12}", volume::phase_name(p));
        std::cout << '\n';
        for (int t = Phase::background; t < phase_count; ++t) {
            std::cout << fmt::format("{:<11}", volume::phase_name(t));
            for (int g = Phase::background; g < phase_count; ++g)
                std::cout << fmt::format(
                    "{:>12}",
                    s.confusion[static_cast<std::size_t>(t)][static_cast<std::size_t>(g)]);
            std::cout << '\n';
        }

        std::optional<segment::ObjectScore> objects[2]; // aggregates, pores
        if (!truth_objects.empty()) {
            run.add_input(truth_objects);
            const double size_class_m = size_class_mm * 1e-3, min_m = min_size_mm * 1e-3;
            objects[0] =
                segment::score_objects(volume::read_vdb_ids(truth_objects, "aggregate_ids"),
                                       volume::has_vdb_grid(segmented, "aggregate_ids")
                                           ? volume::read_vdb_ids(segmented, "aggregate_ids")
                                           : components_of(phases, Phase::aggregate),
                                       size_class_m, min_m);
            objects[1] = segment::score_objects(volume::read_vdb_ids(truth_objects, "pore_ids"),
                                                components_of(phases, Phase::pore), size_class_m,
                                                min_pore_mm * 1e-3);
            std::cout << fmt::format(
                "objects ({:g} mm size classes; aggregates from {:g} mm, pores from {:g} mm)\n",
                size_class_mm, min_size_mm, min_pore_mm);
            std::cout << fmt::format("{:<11}{:>8}{:>11}{:>13}{:>13}{:>15}\n", "phase", "truth",
                                     "segmented", "count error", "grading err", "matched Dice");
            for (int k = 0; k < 2; ++k) {
                const auto& o = *objects[k];
                std::cout << fmt::format("{:<11}{:>8}{:>11}{:>+12.1f}%{:>12.2f}%{:>15.4f}\n",
                                         k == 0 ? "aggregate" : "pore", o.truth_count,
                                         o.segmented_count, 100 * count_error(o),
                                         100 * o.grading_max_error, o.matched_dice_mean);
            }
        }

        auto& r = run.report();
        if (objects[0]) {
            r["objects"]["aggregate"] = object_report(*objects[0], min_size_mm * 1e-3);
            r["objects"]["pore"] = object_report(*objects[1], min_pore_mm * 1e-3);
        }
        for (int p = Phase::background; p < phase_count; ++p) {
            const auto u = static_cast<std::size_t>(p);
            auto& e = r["phases"][volume::phase_name(p)];
            e["dice"] = s.dice[u];
            if (p > 0) {
                e["truth_fraction"] = s.truth_fraction[u];
                e["segmented_fraction"] = s.segmented_fraction[u];
                e["fraction_error"] = s.fraction_error(p);
            }
        }
        auto matrix = nlohmann::json::array();
        for (const auto& row : s.confusion) {
            auto line = nlohmann::json::array();
            for (const auto v : row)
                line.push_back(v);
            matrix.push_back(line);
        }
        r["confusion_matrix"] = matrix;
        r["confusion_matrix_axes"] = "rows truth, columns segmentation, phase codes 0..3";
    });
}
