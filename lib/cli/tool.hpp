// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The conventions every tomodem executable shares:
//   --help (stdout, exit 0), --version, --quiet, --report FILE (JSON of the figures computed),
//   --log FILE (information lines and warnings, timed, also with --quiet);
//   diagnostics on stderr as "<tool>: error: ..."; exit 0 ok, 1 failed run, 2 bad usage or input.
// A tool's main declares its options on app() and hands its work to run().
#include "cli/progress.hpp"
#include "provenance/provenance.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace tomodem::cli {

enum ExitStatus : int { exit_ok = 0, exit_failed = 1, exit_bad_input = 2 };

/// What a tool's body works with while it runs.
class Run {
public:
    /// `log`: where information lines and warnings also go, or null.
    Run(std::string tool, bool quiet, provenance::Provenance provenance,
        std::shared_ptr<std::FILE> log = nullptr)
        : tool_(std::move(tool)), quiet_(quiet), provenance_(std::move(provenance)),
          log_(std::move(log)) {}

    const std::string& tool() const { return tool_; }
    bool quiet() const { return quiet_; }
    const provenance::Provenance& provenance() const { return provenance_; }
    /// Records an input file or directory (size and SHA-256) in the provenance; an input that
    /// is also an output of the run is refused.
    void add_input(const std::string& path);
    /// Records an input the run reads whole before it replaces it as an output (a checkpoint
    /// resumed from and written again), without add_input's refusal.
    void add_input_it_replaces(const std::string& path);
    /// The JSON report; keys are the tool's figures, with units in their names.
    nlohmann::json& report() { return report_; }

    Progress progress(std::string label, std::uint64_t total) const {
        return Progress(tool_ + ": " + label, total, !quiet_);
    }
    /// A line on stderr unless --quiet, and in the log.
    void info(const std::string& message) const;
    /// Always printed, logged, and kept in the report under "warnings".
    void warn(const std::string& message);

private:
    void log(const std::string& line) const;

    std::string tool_;
    bool quiet_;
    provenance::Provenance provenance_;
    std::shared_ptr<std::FILE> log_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    nlohmann::json report_ = nlohmann::json::object();
};

class Tool {
public:
    Tool(std::string name, std::string summary);
    CLI::App& app() { return app_; }
    /// Declares --force, for a tool with a directory output (see AtomicOutput).
    void add_force_flag(bool& force);
    /// Parses argv, runs `body`, writes the report, and maps errors to exit statuses.
    int run(int argc, char** argv, const std::function<void(Run&)>& body);

private:
    std::string name_;
    CLI::App app_;
    bool quiet_ = false;
    std::string report_path_, log_path_;
};

} // namespace tomodem::cli
