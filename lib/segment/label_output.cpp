// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/label_output.hpp"

#include "core/error.hpp"
#include "core/text.hpp"
#include "volume/scan_io.hpp"
#include "volume/vdb_io.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace tomodem::segment {

namespace fs = std::filesystem;

namespace {

LabelOutput::Form form_of(const fs::path& path) {
    const std::string ext = to_lower(path.extension().string());
    if (ext == ".tif" || ext == ".tiff")
        return LabelOutput::Form::tiff;
    if (ext == ".mhd")
        return LabelOutput::Form::mhd;
    if (ext == ".nrrd")
        return LabelOutput::Form::nrrd;
    return LabelOutput::Form::vdb; // as before these forms existed, whatever the name
}

} // namespace

LabelOutput::LabelOutput(const fs::path& path, bool force)
    : form_(form_of(path)), out_(path, false, force) {
    if (form_ == Form::mhd) {
        raw_name_ = path.stem().string() + ".raw";
        raw_.emplace(path.parent_path() / raw_name_, false, force);
    }
}

namespace {

template <class T>
void write_form(LabelOutput::Form form, const fs::path& file, const fs::path& raw,
                const std::string& raw_name, const volume::Volume<T>& v,
                const std::string& provenance_json) {
    if (form == LabelOutput::Form::tiff)
        volume::write_multipage_tiff(file, v, provenance_json);
    else if (form == LabelOutput::Form::mhd)
        volume::write_mhd(file, raw, raw_name, v);
    else if (form == LabelOutput::Form::nrrd)
        volume::write_nrrd(file, v, provenance_json);
    else
        throw std::logic_error("LabelOutput::write is for TIFF, MetaImage and NRRD outputs");
}

} // namespace

void LabelOutput::write(const volume::Volume<std::uint8_t>& labels,
                        const std::string& provenance_json) {
    write_form(form_, out_.temp_path(), raw_ ? raw_->temp_path() : fs::path(), raw_name_, labels,
               provenance_json);
}

void LabelOutput::write(const volume::Volume<std::int32_t>& ids,
                        const std::string& provenance_json) {
    write_form(form_, out_.temp_path(), raw_ ? raw_->temp_path() : fs::path(), raw_name_, ids,
               provenance_json);
}

volume::Volume<std::uint8_t> read_labels(const fs::path& path, const std::string& vdb_grid) {
    if (to_lower(path.extension().string()) == ".vdb")
        return volume::read_vdb_labels(path, vdb_grid);
    const auto scan = volume::read_scan(path);
    const auto top = std::max_element(scan.gray.values.begin(), scan.gray.values.end());
    if (scan.rescaled() || (top != scan.gray.values.end() && *top > 255))
        throw InputError(fmt::format("'{}' is no label volume: its values are not whole codes "
                                     "from 0 to 255",
                                     path.string()));
    volume::Volume<std::uint8_t> labels(scan.gray.dims, scan.gray.voxel_size_m);
    std::transform(scan.gray.values.begin(), scan.gray.values.end(), labels.values.begin(),
                   [](std::uint16_t v) { return static_cast<std::uint8_t>(v); });
    return labels;
}

void LabelOutput::commit() {
    if (raw_)
        raw_->commit();
    out_.commit();
}

} // namespace tomodem::segment
