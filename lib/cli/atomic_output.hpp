// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Outputs are written under a temporary name and moved into place only when the tool succeeds,
// so Make never mistakes a half-written file for a finished one, and an output never deletes
// what it did not create:
//   - a file output replaces only a regular file (through a symbolic link, the link is kept);
//     a directory, device, FIFO or socket at its path is refused;
//   - a directory output is created if absent; an existing empty directory is filled; an
//     existing non-empty one is refused unless `force`, and even then only the files the tool
//     writes are replaced, every other file is kept (see remove_stale);
//   - an output that is one of the run's inputs, or that two outputs of one run share, is refused;
//   - SIGINT, SIGTERM and SIGHUP remove the unfinished temporaries (see install_signal_handling).
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>

namespace tomodem::cli {

class AtomicOutput {
public:
    /// Checks that `final_path` can be written as described above; throws InputError naming
    /// the path otherwise. Creates the (empty) temporary file or directory.
    explicit AtomicOutput(std::filesystem::path final_path, bool is_directory = false,
                          bool force = false);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    AtomicOutput(AtomicOutput&& other) noexcept;
    AtomicOutput& operator=(AtomicOutput&&) = delete;

    /// Where to write; keeps the final extension so format-by-extension writers still work.
    const std::filesystem::path& temp_path() const { return temp_; }
    const std::filesystem::path& final_path() const { return final_; }

    /// For a directory output whose reader takes every file of a pattern (slices): commit()
    /// then also removes the files of the existing directory that `is_own_name` says this tool
    /// writes but this run did not, so no stale one from an earlier run is read with the new
    /// ones. Every other file is kept.
    void remove_stale(std::function<bool(const std::string& file_name)> is_own_name) {
        is_own_name_ = std::move(is_own_name);
    }

    /// Moves the temporary into place (for a directory: each file it holds).
    void commit();

private:
    std::filesystem::path final_;  // as the user named it, for messages
    std::filesystem::path target_; // where the result goes (a symbolic link resolved)
    std::filesystem::path temp_;
    bool is_directory_;
    bool into_existing_ = false; // a directory output filling a directory that exists
    bool committed_ = false;
    int slot_ = -1; // in the signal-cleanup table
    std::function<bool(const std::string&)> is_own_name_;
};

/// True if the two paths name one file (existing or not, symbolic links followed).
bool same_path(const std::filesystem::path& a, const std::filesystem::path& b);

/// Refuses (InputError) an input that is also one of this run's outputs; outputs made later
/// are checked against it too. Run::add_input calls it.
void note_input(const std::filesystem::path& input);

/// SIGINT, SIGTERM and SIGHUP remove every unfinished temporary and end the process by that
/// signal; SIGXFSZ is ignored, so a file-size limit is a write error rather than a kill.
/// Tool's constructor installs it for every tool.
void install_signal_handling();

/// For a tool that stops cleanly and writes partial results (dem-run): the first SIGINT,
/// SIGTERM or SIGHUP only records the signal, returned by stop_signal(); a second one removes
/// the temporaries and ends the process at once.
void defer_first_signal();
int stop_signal();

} // namespace tomodem::cli
