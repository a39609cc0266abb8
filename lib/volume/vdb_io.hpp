// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// OpenVDB files exchanged between stages. Grid kinds:
//   gray   FloatGrid  gray levels of a scan;
//   mask   BoolGrid   a binary mask (pores, specimen, aggregates): true voxels active;
//   labels Int32Grid  a phase-label volume (see Phase), 0 = background inactive.
// Every grid carries the voxel size in metres in its transform (voxel centres at
// (i + 1/2) * voxel size), the dense extent as metadata "volume_dims", and the writing tool's
// provenance as metadata "provenance" (JSON). OpenVDB headers stay inside vdb_io.cpp.
#include "volume/volume.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace tomodem::volume {

/// Extra per-grid metadata, e.g. the threshold a mask came from.
struct GridMetadata {
    std::map<std::string, double> numbers;
    std::map<std::string, std::string> strings;
};

struct VdbGridInfo {
    std::string name;
    std::string type; // "float", "bool", "int32", or OpenVDB's type name for others
    GridMetadata metadata;
};

class VdbWriter {
public:
    explicit VdbWriter(std::string provenance_json);
    ~VdbWriter();
    VdbWriter(const VdbWriter&) = delete;
    VdbWriter& operator=(const VdbWriter&) = delete;

    void add_gray(const std::string& name, const Volume<float>& gray,
                  const GridMetadata& meta = {});
    void add_gray(const std::string& name, const Volume<std::uint16_t>& gray,
                  const GridMetadata& meta = {});
    /// Non-zero voxels become active (true).
    void add_mask(const std::string& name, const Volume<std::uint8_t>& mask,
                  const GridMetadata& meta = {});
    void add_labels(const std::string& name, const Volume<std::uint8_t>& labels,
                    const GridMetadata& meta = {});
    /// Object ids (0 = no object), as an Int32Grid like the labels.
    void add_ids(const std::string& name, const Volume<std::int32_t>& ids,
                 const GridMetadata& meta = {});
    void write(const std::filesystem::path& path);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Lists the grids of a file; throws InputError if it is missing or not a VDB file.
std::vector<VdbGridInfo> list_vdb_grids(const std::filesystem::path& path);
/// Whether `path` is a .vdb file holding a grid of that name (false for any other form).
bool has_vdb_grid(const std::filesystem::path& path, const std::string& name);

/// Each reader throws InputError naming the file and grid if the grid is absent or of another type.
Volume<float> read_vdb_gray(const std::filesystem::path& path, const std::string& name);
Volume<std::uint8_t> read_vdb_mask(const std::filesystem::path& path, const std::string& name);
Volume<std::uint8_t> read_vdb_labels(const std::filesystem::path& path, const std::string& name);
/// Object ids of an Int32Grid; throws InputError for a negative id.
Volume<std::int32_t> read_vdb_ids(const std::filesystem::path& path, const std::string& name);

} // namespace tomodem::volume
