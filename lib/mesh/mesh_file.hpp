// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The tetrahedral mesh file written by mesh-cube and read by pack-spheres (docs/formats.md,
// "Tetrahedral mesh"): /nodes/position [N][3] (m), /tetrahedra/nodes [M][4] (0-based node
// indices), /box/{min, max} (m), root attributes format, format_version, length_unit,
// node_count, tetrahedron_count, provenance.
#include "mesh/tet_mesh.hpp"

#include <filesystem>
#include <string>

namespace tomodem::mesh {

inline constexpr const char* mesh_format = "tomodem-tet-mesh";
inline constexpr std::int64_t mesh_format_version = 1;

void write_mesh(const std::filesystem::path& path, const TetMesh& mesh,
                const std::string& provenance_json);

/// Reads, validates (see validate()) and reorients a mesh; problems are InputErrors.
TetMesh read_mesh(const std::filesystem::path& path);

/// ParaView file: tetrahedra with cell data "min_dihedral_deg" and "volume_m3".
void write_mesh_vtu(const std::filesystem::path& path, const TetMesh& mesh,
                    const std::string& provenance_json);

} // namespace tomodem::mesh
