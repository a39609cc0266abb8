// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The readers and writers behind text_packing.hpp, one per family of layouts: columns (csv,
// yade) in text_packing.cpp, LAMMPS (data, dump) in lammps_packing.cpp.
#include "packing/text_packing.hpp"

#include <ostream>
#include <string>

namespace tomodem::packing::detail {

Packing read_columns(const std::filesystem::path& path, const TextImportOptions& options);
Packing read_lammps_data(const std::filesystem::path& path, const TextImportOptions& options);
Packing read_lammps_dump(const std::filesystem::path& path, const TextImportOptions& options);

void write_columns(std::ostream& out, const Packing& p, const std::string& provenance_json,
                   bool yade);
void write_lammps_data(std::ostream& out, const Packing& p, const std::string& provenance_json,
                       double density_kg_m3);
void write_lammps_dump(std::ostream& out, const Packing& p);

/// Gives the packing its box (options.box, else `file_box`, else the spheres' bounding box)
/// and validates it.
void finish(Packing& p, const std::optional<Box>& file_box, const TextImportOptions& options,
            const std::string& file);

/// True for a field such as "1,5": a number written with a decimal comma.
bool has_decimal_comma(std::string_view field);

} // namespace tomodem::packing::detail
