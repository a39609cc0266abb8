// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Reading and writing CT scans as gray-level volumes:
//   - a directory of single-channel TIFF or PNG slices, in natural name order;
//   - a multipage TIFF (libtiff: 8/16/32-bit signed or unsigned integers, 32-bit floats);
//   - a raw volume with a MetaImage .mhd header (MET_UCHAR/CHAR/USHORT/SHORT/UINT/INT/FLOAT;
//     ElementSpacing in mm; Offset, the first voxel's centre, is reported, not applied, and
//     written as half a voxel, where tomodem's frame has it);
//   - an NRRD file (.nrrd, or a detached .nhdr header): raw or gzip data, the same element types,
//     spacings or space directions in their units (millimetres when none is given);
//   - a .vdb file holding a FloatGrid of gray levels.
// The segmentation works on 16-bit gray levels. Intensities that are all integers in 0..65535
// are kept as they are; any others (negatives, fractions, values above 65535) are mapped
// linearly from [min, max] onto 0..65535, and intensity_offset/intensity_scale give the way back.
#include "volume/roi.hpp"
#include "volume/volume.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::volume {

struct Scan {
    Volume<std::uint16_t> gray;
    int bit_depth = 16;
    std::string format;            // "slices", "multipage-tiff", "mhd", "nrrd", "vdb"
    std::string element_type;      // as stored: "uint8", "int8", "uint16", ..., "float32"
    bool voxel_size_known = false; // from the file, a sidecar or --voxel-size, not defaulted
    /// intensity as stored = intensity_offset + intensity_scale * gray
    double intensity_offset = 0, intensity_scale = 1;
    /// What the reader assumed or changed, for the tool to warn about (one line each).
    std::vector<std::string> notes;
    /// The source's dimensions and the box of them that `gray` holds (the whole source unless
    /// ScanReadOptions::roi was given).
    Dims source_dims;
    Box box;
    /// A MetaImage's Offset: where the file's frame puts the first voxel's centre, m (not
    /// applied: tomodem's frame has that voxel's corner at 0).
    std::optional<std::array<double, 3>> file_first_voxel_centre_m;
    bool rescaled() const { return intensity_offset != 0 || intensity_scale != 1; }
};

struct ScanReadOptions {
    /// Overrides (or supplies, for a scan that does not state it) the voxel size, in metres.
    std::optional<std::array<double, 3>> voxel_size_m;
    /// Name of the FloatGrid when reading a .vdb.
    std::string vdb_grid = "gray";
    /// A scan without a voxel size (and no voxel_size_m) is an InputError unless this is false.
    bool require_voxel_size = true;
    /// Only these voxels (parse_roi). A slice directory or multipage TIFF is read from the
    /// box's first to last slice only; other forms are read whole, then cut. Intensities that
    /// are mapped onto 0..65535 (see above) are mapped over the [min, max] of what was read.
    std::optional<RoiSpec> roi = std::nullopt;
};

/// Reads any supported scan (the ROI's voxels, if one is given); a missing, truncated, mis-sized or
/// wrong-type input, or one without a voxel size (see require_voxel_size), or an ROI outside the
/// scan, throws InputError with a one-line message that names the offending file.
Scan read_scan(const std::filesystem::path& path, const ScanReadOptions& options = {});

/// An id volume (one non-negative integer per voxel, such as aggregate ids: segment-aggregates
/// --aggregate-ids, or a watershed's regions from porespy or MorphoLibJ) from a slice directory,
/// multipage TIFF or MetaImage of 8-, 16- or 32-bit integers, read as stored, with its voxel
/// size. Throws InputError naming the file for floats, negative values or a missing voxel size.
Volume<std::int32_t> read_id_volume(const std::filesystem::path& path);

/// Cuts `scan` (read whole, or as a box holding `roi`) to `roi`, a box of its source; an ROI
/// outside the source throws InputError.
void cut_to_roi(Scan& scan, const RoiSpec& roi);

/// Writes slice_0000.tif ... into an existing (empty) directory, plus scan.json with the voxel
/// size, the dimensions (which read_scan checks the slices against) and provenance. bit_depth 8
/// requires values <= 255.
void write_tiff_slices(const std::filesystem::path& dir, const Volume<std::uint16_t>& gray,
                       int bit_depth, const std::string& provenance_json);

/// Whether write_tiff_slices names files so: "slice_" with four or more digits, ".tif".
bool is_written_slice_name(const std::string& file_name);

/// Writes all slices as pages of one TIFF file with the voxel size in its resolution tags and
/// an ImageJ description (unit, z spacing; also the provenance).
void write_multipage_tiff(const std::filesystem::path& file, const Volume<std::uint16_t>& gray,
                          int bit_depth, const std::string& provenance_json);
/// An 8-bit mask or label volume, the same way.
void write_multipage_tiff(const std::filesystem::path& file, const Volume<std::uint8_t>& labels,
                          const std::string& provenance_json);

/// An id volume, the same way, as 16-bit samples when every id fits, else 32-bit. Throws
/// std::invalid_argument for a negative id.
void write_multipage_tiff(const std::filesystem::path& file, const Volume<std::int32_t>& ids,
                          const std::string& provenance_json);

/// Writes the raw data to `raw_file`, then the .mhd `header` whose ElementDataFile is
/// `element_data_file` (the raw file's final name relative to the header).
void write_mhd(const std::filesystem::path& header, const std::filesystem::path& raw_file,
               const std::string& element_data_file, const Volume<std::uint16_t>& gray,
               int bit_depth);
/// An 8-bit mask or label volume (MET_UCHAR), the same way.
void write_mhd(const std::filesystem::path& header, const std::filesystem::path& raw_file,
               const std::string& element_data_file, const Volume<std::uint8_t>& labels);

/// An id volume (MET_USHORT when every id fits in 16 bits, else MET_UINT), the same way.
void write_mhd(const std::filesystem::path& header, const std::filesystem::path& raw_file,
               const std::string& element_data_file, const Volume<std::int32_t>& ids);

/// One .nrrd file: a header (type, sizes, spacings in mm, the provenance as a comment), then
/// the raw little-endian voxels, read by 3D Slicer, ITK, ParaView, Fiji and pynrrd. Gray levels
/// as 8- or 16-bit samples.
void write_nrrd(const std::filesystem::path& file, const Volume<std::uint16_t>& gray, int bit_depth,
                const std::string& provenance_json);
/// An 8-bit mask or label volume, the same way.
void write_nrrd(const std::filesystem::path& file, const Volume<std::uint8_t>& labels,
                const std::string& provenance_json);
/// An id volume (16-bit when every id fits, else 32-bit), the same way.
void write_nrrd(const std::filesystem::path& file, const Volume<std::int32_t>& ids,
                const std::string& provenance_json);

/// Name of the sidecar written beside slices: {"voxel_size_m": [...], "provenance": {...}}.
inline constexpr const char* slice_sidecar_name = "scan.json";

} // namespace tomodem::volume
