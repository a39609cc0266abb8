#pragma once
// Text packings as YADE (export.text: "#format x_y_z_r"), LIGGGHTS post-processing and most
// packing generators write them: one sphere per line, columns x y z r separated by commas or
// white space, '#' comments, an optional header row naming the columns.
#include "packing/packing.hpp"

#include <filesystem>
#include <optional>

namespace tomodem::packing {

struct TextImportOptions {
    double length_scale = 1.0; // metres per file unit (1e-3 for a file in mm)
    std::optional<Box> box;    // the specimen box; default: the spheres' bounding box
};

/// Reads a text packing; a malformed line is an InputError naming the line.
Packing read_text_packing(const std::filesystem::path& path, const TextImportOptions& options);

/// Writes "x y z r" (or with phase when tagged) as CSV with a header row, in metres.
void write_text_packing(const std::filesystem::path& path, const Packing& packing,
                        const std::string& provenance_json);

} // namespace tomodem::packing
