// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Progress of long work on stderr: one rewriting line on a terminal, a plain line every few
// seconds otherwise (logs, Make), nothing with --quiet.
#include <chrono>
#include <cstdint>
#include <string>

namespace tomodem::cli {

class Progress {
public:
    Progress(std::string label, std::uint64_t total, bool enabled);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// Cheap enough to call every step: it only prints when the refresh interval has passed.
    void update(std::uint64_t done, const std::string& detail = {});
    /// Prints the final line with the total time.
    void finish(const std::string& detail = {});

private:
    void print(std::uint64_t done, const std::string& detail, bool final_line);

    std::string label_;
    std::uint64_t total_;
    bool enabled_;
    bool tty_;
    bool finished_ = false;
    std::chrono::steady_clock::time_point start_, last_print_;
};

/// "1 h 02 min", "3 min 05 s", "12.3 s".
std::string format_duration(double seconds);

} // namespace tomodem::cli
