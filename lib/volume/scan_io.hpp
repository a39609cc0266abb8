#pragma once
// Reading and writing CT scans as gray-level volumes:
//   - a directory of 8- or 16-bit single-channel TIFF/PNG slices, in natural name order;
//   - a multipage TIFF;
//   - a raw volume with a MetaImage .mhd header (MET_UCHAR or MET_USHORT; ElementSpacing in mm);
//   - a .vdb file holding a FloatGrid of gray levels.
// Gray levels are kept as read (0..255 or 0..65535) in 16-bit storage; bit_depth says which.
#include "volume/volume.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace tomodem::volume {

struct Scan {
    Volume<std::uint16_t> gray;
    int bit_depth = 16;
    std::string format;            // "slices", "multipage-tiff", "mhd", "vdb"
    bool voxel_size_known = false; // from the file or a sidecar, not defaulted
};

struct ScanReadOptions {
    /// Overrides (or supplies, for slices without a scan.json) the voxel size, in metres.
    std::optional<std::array<double, 3>> voxel_size_m;
    /// Name of the FloatGrid when reading a .vdb.
    std::string vdb_grid = "gray";
};

/// Reads any supported scan; a missing, truncated, mis-sized or wrong-type input throws
/// InputError with a one-line message that names the offending file.
Scan read_scan(const std::filesystem::path& path, const ScanReadOptions& options = {});

/// Writes slice_0000.tif ... into an existing (empty) directory, plus scan.json with the voxel
/// size and provenance. bit_depth 8 requires values <= 255.
void write_tiff_slices(const std::filesystem::path& dir, const Volume<std::uint16_t>& gray,
                       int bit_depth, const std::string& provenance_json);

/// Writes all slices as pages of one TIFF file.
void write_multipage_tiff(const std::filesystem::path& file, const Volume<std::uint16_t>& gray,
                          int bit_depth);

/// Writes the raw data to `raw_file`, then the .mhd `header` whose ElementDataFile is
/// `element_data_file` (the raw file's final name relative to the header).
void write_mhd(const std::filesystem::path& header, const std::filesystem::path& raw_file,
               const std::string& element_data_file, const Volume<std::uint16_t>& gray,
               int bit_depth);

/// Name of the sidecar written beside slices: {"voxel_size_m": [...], "provenance": {...}}.
inline constexpr const char* slice_sidecar_name = "scan.json";

} // namespace tomodem::volume
