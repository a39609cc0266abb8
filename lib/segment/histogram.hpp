// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Histograms of a volume inside a mask, and the thresholds read off them: the valley between two
// peaks (the paper's aggregate threshold, "the minimal value between both peaks"), Otsu's split
// (air against material) and quantiles (the porosity-matched pore threshold).
#include "volume/volume.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace tomodem::segment {

/// Equal-width bins over [lo, lo + bins * bin_width); values outside are counted apart.
struct Histogram {
    double lo = 0, bin_width = 1;
    std::vector<std::uint64_t> counts;
    std::uint64_t below = 0, above = 0;

    std::size_t bins() const { return counts.size(); }
    double bin_lower(std::size_t i) const { return lo + static_cast<double>(i) * bin_width; }
    double bin_centre(std::size_t i) const { return bin_lower(i) + 0.5 * bin_width; }
    double hi() const { return bin_lower(counts.size()); }
    /// Values counted in the bins (not those below or above).
    std::uint64_t total() const;
};

/// One bin per gray level 0..65535 over the voxels where mask != 0 (all voxels without a mask).
Histogram gray_histogram(const volume::Volume<std::uint16_t>& gray,
                         const volume::Volume<std::uint8_t>* mask = nullptr);

/// `bins` bins over [lo, hi) of the voxels where mask != 0.
Histogram value_histogram(const volume::Volume<float>& values,
                          const volume::Volume<std::uint8_t>* mask, double lo, double hi,
                          std::size_t bins);

/// The smallest bin edge below which at least `fraction` of the binned values lie.
double quantile(const Histogram& h, double fraction);

/// Otsu's split: the lower class ends at `last_low_bin` when the between-class variance is
/// largest; `effectiveness` (eta, between-class over total variance, in [0, 1]) says how well two
/// classes explain the histogram: 2/pi for one Gaussian, near 1 for two well-separated peaks.
struct OtsuSplit {
    std::size_t last_low_bin = 0;
    double effectiveness = 0;
};
/// Throws std::invalid_argument with fewer than two non-empty bins.
OtsuSplit otsu_split(const Histogram& h);

/// Result of the two-peak valley search.
struct TwoPeaks {
    bool found = false;
    std::string failure;      // why not, when !found
    std::size_t low_peak = 0; // bins of the two maxima of the smoothed histogram
    std::size_t high_peak = 0;
    std::size_t valley = 0;       // bin of the minimum between them
    int smoothing_passes = 0;     // 3-bin mean filters applied
    std::vector<double> smoothed; // the histogram the peaks were found on
};

/// skimage's threshold_minimum: smooth with a 3-bin mean (edges reflected) until fewer than
/// three local maxima remain; if exactly two remain, the valley is the lowest smoothed bin
/// between them. A peak holding less than `min_peak_mass` of the counts on its side of the
/// valley is not a peak (a tail bump), so that case fails too.
TwoPeaks find_two_peaks(const Histogram& h, double min_peak_mass = 0.01,
                        int max_smoothing_passes = 10000);

} // namespace tomodem::segment
