// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/progress.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

namespace tomodem::cli {

using Clock = std::chrono::steady_clock;

std::string format_duration(double s) {
    if (s < 60)
        return fmt::format("{:.1f} s", s);
    const auto total = static_cast<long>(s + 0.5);
    if (total < 3600)
        return fmt::format("{} min {:02} s", total / 60, total % 60);
    return fmt::format("{} h {:02} min", total / 3600, (total % 3600) / 60);
}

Progress::Progress(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), tty_(::isatty(STDERR_FILENO)),
      start_(Clock::now()), last_print_(start_) {}

Progress::~Progress() {
    if (enabled_ && tty_ && !finished_)
        std::fputc('\n', stderr);
}

void Progress::update(std::uint64_t done, const std::string& detail) {
    if (!enabled_)
        return;
    const auto now = Clock::now();
    const auto interval = tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000);
    if (now - last_print_ < interval)
        return;
    last_print_ = now;
    print(done, detail, false);
}

void Progress::finish(const std::string& detail) {
    if (!enabled_ || finished_)
        return;
    finished_ = true;
    print(total_, detail, true);
}

void Progress::print(std::uint64_t done, const std::string& detail, bool final_line) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string line = label_ + ": ";
    if (final_line) {
        line += "done in " + format_duration(elapsed);
    } else if (total_ > 0) {
        const double fraction = static_cast<double>(done) / static_cast<double>(total_);
        line += fmt::format("{:5.1f} %", 100.0 * fraction);
        if (fraction > 0.01)
            line += ", ~" + format_duration(elapsed * (1 - fraction) / fraction) + " left";
    } else {
        line += fmt::format("{} done, {}", done, format_duration(elapsed));
    }
    if (!detail.empty())
        line += " | " + detail;
    if (tty_)
        std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final_line ? "\n" : "");
    else
        std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
}

} // namespace tomodem::cli
