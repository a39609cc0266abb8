#pragma once
// Outputs are written under a temporary name beside the final one and renamed only when the
// tool succeeds, so Make never mistakes a half-written file for a finished one.
#include <filesystem>

namespace tomodem::cli {

class AtomicOutput {
public:
    /// Checks that `final_path` can be written (its directory exists, it is not a directory
    /// unless `is_directory`); throws InputError naming the path otherwise.
    explicit AtomicOutput(std::filesystem::path final_path, bool is_directory = false);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    AtomicOutput(AtomicOutput&& other) noexcept;
    AtomicOutput& operator=(AtomicOutput&&) = delete;

    /// Where to write; keeps the final extension so format-by-extension writers still work.
    const std::filesystem::path& temp_path() const { return temp_; }
    const std::filesystem::path& final_path() const { return final_; }

    /// Moves the temporary into place, replacing any previous output.
    void commit();

private:
    std::filesystem::path final_;
    std::filesystem::path temp_;
    bool is_directory_;
    bool committed_ = false;
};

} // namespace tomodem::cli
