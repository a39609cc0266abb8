// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Where a segmentation tool writes its mask or label volume, chosen by the output's extension:
// .tif/.tiff (one 8-bit multipage TIFF, read by Fiji, porespy and ParaView), .mhd (MetaImage
// header with a .raw beside it), .nrrd (one file, read by 3D Slicer, ITK and ParaView), any
// other name a VDB file (grids the caller adds to a
// VdbWriter). Every file goes through cli::AtomicOutput. read_labels reads any of these back,
// and label volumes made elsewhere (Fiji, porespy) in the scan forms.
#include "cli/atomic_output.hpp"
#include "volume/volume.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace tomodem::segment {

class LabelOutput {
public:
    enum class Form { vdb, tiff, mhd, nrrd };

    /// Throws InputError for a path AtomicOutput refuses.
    explicit LabelOutput(const std::filesystem::path& path, bool force = false);

    Form form() const { return form_; }
    /// Where the caller writes its VDB file (Form::vdb).
    const std::filesystem::path& temp_path() const { return out_.temp_path(); }
    /// Writes `labels` with its voxel size (and, in a TIFF, the provenance) (Form::tiff, mhd,
    /// nrrd).
    void write(const volume::Volume<std::uint8_t>& labels, const std::string& provenance_json);
    /// Writes an id volume as 16-bit samples, or 32-bit when an id needs them (Form::tiff, mhd,
    /// nrrd).
    void write(const volume::Volume<std::int32_t>& ids, const std::string& provenance_json);
    void commit();

private:
    Form form_;
    cli::AtomicOutput out_;
    std::optional<cli::AtomicOutput> raw_;
    std::string raw_name_;
};

/// A label volume (codes 0..255): the Int32Grid `vdb_grid` of a .vdb file, or an 8-bit (or
/// 16-bit, with codes under 256) slice directory, multipage TIFF or MetaImage with its voxel
/// size. Throws InputError naming the file for a missing grid or voxel size, or a code above
/// 255.
volume::Volume<std::uint8_t> read_labels(const std::filesystem::path& path,
                                         const std::string& vdb_grid);

} // namespace tomodem::segment
