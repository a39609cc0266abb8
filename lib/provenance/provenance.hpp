// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Provenance written into every output file: which tool and version made it, from what, when.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tomodem::provenance {

struct InputFile {
    std::string path;
    std::uintmax_t size_bytes = 0;
    std::string sha256; // of the file, or of the sorted (name, sha256) list for a directory
};

struct Provenance {
    std::string tool;
    std::string version;      // the release, MAJOR.MINOR.PATCH
    std::string git;          // git describe of the source tree at build time
    std::string command_line; // shell-quoted argv
    std::string created_utc;  // ISO 8601, e.g. 2026-12-13T09:30:00Z
    std::vector<InputFile> inputs;

    static Provenance capture(std::string tool, int argc, const char* const* argv);

    /// Records an input file or directory with its size and content hash; throws InputError if
    /// absent.
    void add_input(const std::filesystem::path& path);

    nlohmann::json to_json() const;
    std::string to_json_string() const { return to_json().dump(); }
};

/// Hex SHA-256 of a file's content; throws InputError if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

/// Current UTC time as ISO 8601 with a trailing Z.
std::string utc_now_iso8601();

/// Joins arguments into one line a POSIX shell would split back the same way.
std::string shell_join(int argc, const char* const* argv);

} // namespace tomodem::provenance
