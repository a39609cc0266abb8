// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A segmentation scored against a ground-truth label volume (make-phantom's truth): the
// confusion matrix of phase codes, Dice per phase and the error of each phase fraction; and,
// with object ids on both sides (make-phantom --truth-objects), the objects of one phase:
// counts, grading curves and matched-object Dice.
#include "segment/phases.hpp"
#include "volume/volume.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace tomodem::segment {

struct Score {
    /// confusion[t][s]: voxels of truth phase t labelled s (volume::Phase codes 0..3).
    std::array<std::array<std::uint64_t, 4>, 4> confusion{};
    /// 2 |T ∩ S| / (|T| + |S|) per phase; 1 when a phase is absent from both.
    std::array<double, 4> dice{};
    /// Fractions of the specimen (phases 1..3) in the truth and in the segmentation; [0] = 0.
    std::array<double, 4> truth_fraction{}, segmented_fraction{};

    /// segmented - truth fraction, per phase 1..3 (absolute, not relative).
    double fraction_error(int phase) const {
        return segmented_fraction[static_cast<std::size_t>(phase)] -
               truth_fraction[static_cast<std::size_t>(phase)];
    }
};

/// Throws InputError if the volumes differ in size or hold labels other than 0..3.
Score score_segmentation(const volume::Volume<std::uint8_t>& truth,
                         const volume::Volume<std::uint8_t>& segmented);

/// Objects of one phase: ids 1..n in each volume, 0 for no object. Objects of equivalent
/// diameter below a minimum are left out of counts, gradings and matches on both sides (a
/// segmentation that removes debris by size would otherwise be charged with the truth's
/// fragments cut by the scan's faces), though a counted truth object may still match one.
struct ObjectScore {
    std::size_t truth_count = 0, segmented_count = 0; // counted objects
    /// Grading: volume fraction of the objects per class of equivalent diameter (classes of
    /// the same width from 0, both curves padded to the same length).
    SizeDistribution truth_grading, segmented_grading;
    double grading_max_error = 0; // max over classes of |segmented - truth| volume fraction
    /// Per counted truth object, in id order: its id, equivalent diameter, the
    /// segmented object it overlaps most (0 if none) and their Dice.
    struct Match {
        std::int32_t truth_id = 0, segmented_id = 0;
        double truth_diameter_m = 0, dice = 0;
    };
    std::vector<Match> matches;
    double matched_dice_mean = 0, matched_dice_median = 0;
};

/// Throws InputError if the volumes differ in size or voxel size, std::invalid_argument for a
/// class width that is not positive.
ObjectScore score_objects(const volume::Volume<std::int32_t>& truth_ids,
                          const volume::Volume<std::int32_t>& segmented_ids, double size_class_m,
                          double min_diameter_m = 0);

} // namespace tomodem::segment
