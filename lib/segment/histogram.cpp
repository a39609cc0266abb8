// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <omp.h>
#include <stdexcept>

namespace tomodem::segment {

std::uint64_t Histogram::total() const {
    return std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
}

namespace {

void check_mask(const volume::Dims& d, const volume::Volume<std::uint8_t>* mask) {
    if (mask && mask->dims != d)
        throw std::invalid_argument("histogram: the mask and the volume differ in size");
}

/// Per-thread histograms merged at the end: counts are integers, so the sum is exact and
/// independent of the thread count.
template <class Binner>
void fill(Histogram& h, std::size_t n, const std::uint8_t* mask, const Binner& bin_of) {
    const std::size_t bins = h.counts.size();
#pragma omp parallel
    {
        std::vector<std::uint64_t> local(bins + 2, 0); // [0] below, [bins + 1] above
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
            if (!mask || mask[i])
                ++local[bin_of(i)];
#pragma omp critical
        {
            h.below += local[0];
            h.above += local[bins + 1];
            for (std::size_t b = 0; b < bins; ++b)
                h.counts[b] += local[b + 1];
        }
    }
}

} // namespace

Histogram gray_histogram(const volume::Volume<std::uint16_t>& gray,
                         const volume::Volume<std::uint8_t>* mask) {
    check_mask(gray.dims, mask);
    Histogram h;
    h.counts.assign(65536, 0);
    const std::uint16_t* g = gray.values.data();
    fill(h, gray.size(), mask ? mask->values.data() : nullptr,
         [g](std::size_t i) { return std::size_t{g[i]} + 1; });
    return h;
}

Histogram value_histogram(const volume::Volume<float>& values,
                          const volume::Volume<std::uint8_t>* mask, double lo, double hi,
                          std::size_t bins) {
    check_mask(values.dims, mask);
    if (bins == 0 || !(hi > lo))
        throw std::invalid_argument("histogram: need bins > 0 and hi > lo");
    Histogram h;
    h.lo = lo;
    h.bin_width = (hi - lo) / static_cast<double>(bins);
    h.counts.assign(bins, 0);
    const float* v = values.values.data();
    const double scale = 1 / h.bin_width;
    fill(h, values.size(), mask ? mask->values.data() : nullptr, [=](std::size_t i) {
        const double t = (v[i] - lo) * scale;
        if (t < 0)
            return std::size_t{0};
        if (t >= static_cast<double>(bins))
            return bins + 1;
        return static_cast<std::size_t>(t) + 1;
    });
    return h;
}

double quantile(const Histogram& h, double fraction) {
    const auto total = static_cast<double>(h.total());
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i < h.bins(); ++i) {
        if (static_cast<double>(cumulative) >= fraction * total)
            return h.bin_lower(i);
        cumulative += h.counts[i];
    }
    return h.hi();
}

OtsuSplit otsu_split(const Histogram& h) {
    const std::size_t n = h.bins();
    double total = 0, total_moment = 0, total_moment2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double c = static_cast<double>(h.counts[i]), x = static_cast<double>(i);
        total += c;
        total_moment += c * x;
        total_moment2 += c * x * x;
    }
    std::size_t best = 0;
    double best_score = -1, w0 = 0, m0 = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        w0 += static_cast<double>(h.counts[i]);
        m0 += static_cast<double>(h.counts[i]) * static_cast<double>(i);
        const double w1 = total - w0;
        if (w0 == 0 || w1 == 0)
            continue;
        const double diff = m0 / w0 - (total_moment - m0) / w1;
        const double score = w0 * w1 * diff * diff;
        if (score > best_score) {
            best_score = score;
            best = i;
        }
    }
    if (best_score < 0)
        throw std::invalid_argument("otsu: the histogram has fewer than two non-empty bins");
    const double mean = total_moment / total;
    const double total_variance = total_moment2 / total - mean * mean;
    return {best, best_score / (total * total) / total_variance};
}

namespace {

/// Indices of local maxima; a plateau counts once, at its first bin (as in skimage).
std::vector<std::size_t> local_maxima(const std::vector<double>& h) {
    std::vector<std::size_t> out;
    bool rising = true;
    for (std::size_t i = 0; i + 1 < h.size(); ++i) {
        if (rising && h[i + 1] < h[i]) {
            rising = false;
            out.push_back(i);
        } else if (!rising && h[i + 1] > h[i]) {
            rising = true;
        }
    }
    return out;
}

/// One pass of a 3-bin mean with reflected edges (scipy's uniform_filter1d, mode 'reflect').
void smooth3(std::vector<double>& h, std::vector<double>& tmp) {
    const std::size_t n = h.size();
    tmp.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double left = h[i == 0 ? 0 : i - 1];
        const double right = h[i + 1 == n ? n - 1 : i + 1];
        tmp[i] = (left + h[i] + right) / 3;
    }
    h.swap(tmp);
}

} // namespace

TwoPeaks find_two_peaks(const Histogram& h, double min_peak_mass, int max_smoothing_passes) {
    TwoPeaks r;
    r.smoothed.assign(h.counts.begin(), h.counts.end());
    std::vector<double> tmp;
    std::vector<std::size_t> maxima;
    const std::uint64_t total = h.total();
    if (total == 0 || h.bins() < 3) {
        r.failure = "the histogram is empty";
        return r;
    }
    for (r.smoothing_passes = 1; r.smoothing_passes <= max_smoothing_passes; ++r.smoothing_passes) {
        smooth3(r.smoothed, tmp);
        maxima = local_maxima(r.smoothed);
        if (maxima.size() < 3)
            break;
    }
    if (maxima.size() != 2) {
        r.failure = maxima.size() < 2 ? "the histogram has a single peak"
                                      : "the histogram still has " + std::to_string(maxima.size()) +
                                            " peaks after " + std::to_string(max_smoothing_passes) +
                                            " smoothing passes";
        return r;
    }
    r.low_peak = maxima[0];
    r.high_peak = maxima[1];
    const auto first = r.smoothed.begin() + static_cast<std::ptrdiff_t>(r.low_peak);
    const auto last = r.smoothed.begin() + static_cast<std::ptrdiff_t>(r.high_peak) + 1;
    r.valley = static_cast<std::size_t>(std::min_element(first, last) - r.smoothed.begin());
    const std::uint64_t below = std::accumulate(
        h.counts.begin(), h.counts.begin() + static_cast<std::ptrdiff_t>(r.valley) + 1,
        std::uint64_t{0});
    const double low_mass = static_cast<double>(below) / static_cast<double>(total);
    if (low_mass < min_peak_mass || 1 - low_mass < min_peak_mass) {
        r.failure = "one of the two peaks holds less than " +
                    std::to_string(static_cast<int>(std::lround(100 * min_peak_mass))) +
                    " % of the voxels";
        return r;
    }
    r.found = true;
    return r;
}

} // namespace tomodem::segment
