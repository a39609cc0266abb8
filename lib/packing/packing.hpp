// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The sphere packing exchanged between pack-spheres, tag-phases and dem-run, and its HDF5 file.
// Layout (docs/formats.md): /spheres/{position [N][3], radius [N], id [N], phase [N],
// aggregate_id [N]} and /box/{min, max}, lengths in metres, with format and provenance
// attributes on the root.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tomodem::packing {

struct Box {
    std::array<double, 3> min{0, 0, 0};
    std::array<double, 3> max{0, 0, 0};
    double volume() const { return (max[0] - min[0]) * (max[1] - min[1]) * (max[2] - min[2]); }
};

/// Phase per sphere uses the core/phase.hpp codes: 0 untagged, 1 mortar, 2 aggregate.
struct Packing {
    std::vector<std::array<double, 3>> position; // m
    std::vector<double> radius;                  // m
    std::vector<std::int64_t> id;                // stable ids, unique
    std::vector<std::uint8_t> phase;
    std::vector<std::int32_t> aggregate_id; // connected aggregate per sphere, -1 for none
    Box box;                                // the specimen box the packing fills, m

    std::size_t size() const { return radius.size(); }
    /// Appends an untagged sphere with the next id.
    void add(const std::array<double, 3>& centre, double r);
};

inline constexpr const char* packing_format = "tomodem-packing";
inline constexpr std::int64_t packing_format_version = 1;

/// Writes the packing; `provenance_json` goes into the root attribute "provenance".
void write_packing(const std::filesystem::path& path, const Packing& packing,
                   const std::string& provenance_json);

/// Reads and validates a packing: shapes, finite positions, positive radii, unique ids, known
/// phases, metre units, a non-empty box. Any problem is an InputError naming the dataset.
Packing read_packing(const std::filesystem::path& path);

/// Whether some sphere has the phase (a core/phase.hpp code).
bool has_phase(const Packing& packing, std::uint8_t phase);

/// Throws InputError naming the first inconsistency (used by the reader and the importer).
void validate(const Packing& packing, const std::string& source);

} // namespace tomodem::packing
