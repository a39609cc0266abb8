// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/figures.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace tomodem::segment {

namespace {

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
    // A failed write is reported by the tool's one error line, not by OpenCV's log beside it.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    bool ok = false;
    try {
        ok = cv::imwrite(path.string(), image);
    } catch (const cv::Exception& e) {
        throw std::runtime_error("cannot write '" + path.string() + "': " + e.err);
    }
    if (!ok)
        throw std::runtime_error("cannot write '" + path.string() + "'");
}

const cv::Scalar phase_colour[4] = {{0, 0, 0}, {165, 165, 165}, {40, 170, 240}, {220, 110, 30}};
const char* const phase_label[4] = {"background", "mortar", "aggregate", "pore"};

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5,
          cv::Scalar colour = {0, 0, 0}) {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

/// 1, 2 or 5 times a power of ten, about range / 6.
double nice_step(double range) {
    const double raw = range / 6;
    const double p = std::pow(10, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * p >= raw)
            return m * p;
    return 10 * p;
}

std::string tick_label(double v, double step) {
    if (std::abs(v) >= 1e7)
        return fmt::format("{:.1e}", v);
    return step >= 1 ? fmt::format("{:.0f}", v) : fmt::format("{:.2g}", v);
}

} // namespace

void write_phase_slice_png(const std::filesystem::path& path,
                           const volume::Volume<std::uint16_t>& gray,
                           const volume::Volume<std::uint8_t>& labels, std::int64_t z) {
    const auto& d = gray.dims;
    if (labels.dims != d)
        throw std::invalid_argument("write_phase_slice_png: scan and labels differ in size");
    if (z < 0 || z >= d.nz)
        throw InputError(fmt::format("slice {} is outside the scan (0..{})", z, d.nz - 1));
    const int nx = static_cast<int>(d.nx), ny = static_cast<int>(d.ny);
    const std::size_t offset = static_cast<std::size_t>(z) * gray.slice_size();

    std::vector<std::uint16_t> sorted(gray.values.begin() + static_cast<std::ptrdiff_t>(offset),
                                      gray.values.begin() +
                                          static_cast<std::ptrdiff_t>(offset + gray.slice_size()));
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[sorted.size() / 200],
                 hi = sorted[sorted.size() - 1 - sorted.size() / 200];
    const double scale = hi > lo ? 255 / (hi - lo) : 0;

    cv::Mat left(ny, nx, CV_8UC3), right(ny, nx, CV_8UC3);
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
            const std::size_t i = offset +
                                  static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) +
                                  static_cast<std::size_t>(x);
            const auto g =
                static_cast<std::uint8_t>(std::clamp((gray.values[i] - lo) * scale, 0.0, 255.0));
            left.at<cv::Vec3b>(y, x) = {g, g, g};
            const auto& c = phase_colour[std::min<int>(labels.values[i], 3)];
            right.at<cv::Vec3b>(y, x) = {static_cast<std::uint8_t>(c[0]),
                                         static_cast<std::uint8_t>(c[1]),
                                         static_cast<std::uint8_t>(c[2])};
        }
    // Square pixels, and at least about 400 pixels tall so small scans stay legible.
    const double sx = gray.voxel_size_m[0], sy = gray.voxel_size_m[1], s = std::min(sx, sy);
    const double grow = std::max(1.0, std::ceil(400.0 / (ny * sy / s)));
    const cv::Size size(static_cast<int>(std::lround(nx * sx / s * grow)),
                        static_cast<int>(std::lround(ny * sy / s * grow)));
    cv::resize(left, left, size, 0, 0, cv::INTER_NEAREST);
    cv::resize(right, right, size, 0, 0, cv::INTER_NEAREST);

    const int gap = 10, header = 30, legend = 40;
    cv::Mat page(header + size.height + legend, 2 * size.width + gap, CV_8UC3,
                 cv::Scalar(255, 255, 255));
    left.copyTo(page(cv::Rect(0, header, size.width, size.height)));
    right.copyTo(page(cv::Rect(size.width + gap, header, size.width, size.height)));
    text(page, fmt::format("slice z = {} of {}: gray levels (left), phases (right)", z, d.nz),
         {5, 20});
    int x = 5;
    for (int p = 0; p < 4; ++p) {
        const int y = header + size.height + 12;
        cv::rectangle(page, cv::Rect(x, y, 16, 16), phase_colour[p], cv::FILLED);
        cv::rectangle(page, cv::Rect(x, y, 16, 16), {0, 0, 0}, 1);
        text(page, phase_label[p], {x + 22, y + 13});
        x += 130;
    }
    write_png(path, page);
}

void write_histogram_png(const std::filesystem::path& path, const Histogram& h,
                         const std::vector<double>& smoothed,
                         const std::vector<HistogramMark>& marks, const std::string& title,
                         const std::string& x_label) {
    const int width = 900, height = 520, left = 80, right = 30, top = 50, bottom = 70;
    const int pw = width - left - right, ph = height - top - bottom;
    cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
    double ymax = 1;
    for (std::size_t i = 0; i < h.bins(); ++i)
        ymax = std::max(ymax, static_cast<double>(h.counts[i]));
    for (double v : smoothed)
        ymax = std::max(ymax, v);
    ymax *= 1.05;
    const double x0 = h.lo, x1 = h.hi();
    auto px = [&](double v) {
        return left + static_cast<int>(std::lround((v - x0) / (x1 - x0) * pw));
    };
    auto py = [&](double c) { return top + ph - static_cast<int>(std::lround(c / ymax * ph)); };

    for (std::size_t i = 0; i < h.bins(); ++i)
        cv::rectangle(img, cv::Point(px(h.bin_lower(i)), py(static_cast<double>(h.counts[i]))),
                      cv::Point(std::max(px(h.bin_lower(i + 1)) - 1, px(h.bin_lower(i))), py(0)),
                      {200, 200, 200}, cv::FILLED);
    if (smoothed.size() == h.bins()) {
        std::vector<cv::Point> curve;
        for (std::size_t i = 0; i < h.bins(); ++i)
            curve.emplace_back(px(h.bin_centre(i)), py(smoothed[i]));
        cv::polylines(img, curve, false, {140, 60, 0}, 2, cv::LINE_AA);
    }
    const cv::Scalar mark_colour[] = {{40, 140, 0}, {0, 0, 220}, {200, 0, 160}, {0, 140, 220}};
    for (std::size_t m = 0; m < marks.size(); ++m) {
        const auto& c = mark_colour[m % 4];
        const int x = px(std::clamp(marks[m].value, x0, x1));
        cv::line(img, {x, top}, {x, top + ph}, c, 2, cv::LINE_AA);
        const int ly = top + 18 + 20 * static_cast<int>(m);
        cv::line(img, {width - right - 300, ly - 5}, {width - right - 275, ly - 5}, c, 2);
        text(img, fmt::format("{} = {:.4g}", marks[m].label, marks[m].value),
             {width - right - 268, ly});
    }
    cv::rectangle(img, cv::Point(left, top), cv::Point(left + pw, top + ph), {0, 0, 0}, 1);
    const double xs = nice_step(x1 - x0);
    for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9; v += xs) {
        cv::line(img, {px(v), top + ph}, {px(v), top + ph + 5}, {0, 0, 0}, 1);
        text(img, tick_label(v, xs), {px(v) - 18, top + ph + 22}, 0.45);
    }
    const double ys = nice_step(ymax);
    for (double v = 0; v <= ymax; v += ys) {
        cv::line(img, {left - 5, py(v)}, {left, py(v)}, {0, 0, 0}, 1);
        text(img, tick_label(v, ys), {5, py(v) + 5}, 0.45);
    }
    text(img, title, {left, 30}, 0.6);
    text(img, x_label, {left + pw / 2 - 150, height - 20});
    text(img, "voxels", {5, top - 10}, 0.45);
    write_png(path, img);
}

} // namespace tomodem::segment
