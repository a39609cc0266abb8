// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Text packings, so packings move between tomodem and the codes researchers already use:
//   csv          ours: x_m,y_m,z_m,radius_m,id,phase[,aggregate_id] with a header row; also any
//                column file (commas, semicolons or blanks; an optional header row naming x, y,
//                z and r or d in any order), as most packing generators write them
//   yade         what YADE's ymport.text / ymport.textExt read and export.text writes: blank
//                separated, no header row, "#format x_y_z_r" (ours "#format x_y_z_r_attrs",
//                with id, phase and aggregate id as attributes after the radius)
//   lammps_data  a LAMMPS / LIGGGHTS data file for atom_style sphere (read_data)
//   lammps_dump  a LAMMPS / LIGGGHTS dump custom file (id type x y z radius mol)
// LAMMPS numbers from 1 where tomodem numbers from 0: atom ID = id + 1, atom type = phase + 1,
// molecule = aggregate id + 1 (0: no aggregate). docs/formats.md describes each layout.
#include "packing/packing.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace tomodem::packing {

enum class TextFormat { csv, yade, lammps_data, lammps_dump };

/// "csv", "yade", "lammps-data", "lammps-dump".
const char* text_format_name(TextFormat format);
/// The format a file name implies: .csv; .txt or .yade; .data or .lmp; .dump or .lammpstrj.
std::optional<TextFormat> text_format_of_extension(const std::filesystem::path& path);
/// The format of an existing file from its first lines: a LAMMPS dump ("ITEM: TIMESTEP"), a
/// LAMMPS data file (an "N atoms" header line) or columns (csv and yade share one reader).
TextFormat detect_text_format(const std::filesystem::path& path);

struct TextImportOptions {
    double length_scale = 1.0; // metres per file unit (1e-3 for a file in mm)
    std::optional<Box> box;    // the specimen box; default: the file's, else the spheres' bounds
    std::optional<TextFormat> format; // default: detect_text_format
};

/// Reads a text packing; a malformed line is an InputError naming the file and line.
Packing read_text_packing(const std::filesystem::path& path, const TextImportOptions& options);

struct TextExportOptions {
    TextFormat format = TextFormat::csv;
    /// LAMMPS data files need a density per atom (kg/m^3); the scene sets the real ones.
    double density_kg_m3 = 2400;
};

/// Writes the packing in metres (SI), every id, phase and aggregate id kept, so that
/// read_text_packing gives it back exactly.
void write_text_packing(const std::filesystem::path& path, const Packing& packing,
                        const std::string& provenance_json, const TextExportOptions& options);

} // namespace tomodem::packing
