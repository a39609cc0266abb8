// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A material file: the body of a scene's [materials.mortar] or [materials.aggregate] table, as
// calibrate writes it and the pipelines paste it into the scenes they write (docs/scene.md):
// the density and every key of material_keys.hpp, in the file's units, one per line with its
// unit and symbol.
#include "dem/model/parameters.hpp"

#include <string>

namespace tomodem::dem::io {

/// The text of a material file; `header` (comment lines, each starting with '#') comes first.
std::string material_file_text(const model::InteractionMaterial& m, double density_kg_m3,
                               const std::string& header);

} // namespace tomodem::dem::io
