// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The scene file of dem-run (TOML, SI units, angles in degrees): packing, phase materials,
// interface, loading, stop criteria, numerics and output, one reader per table, every key
// through the vocabulary of scene_keys.hpp (docs/scene.md lists them). Unknown keys, wrong types
// and missing required values are InputErrors that name the file, the line and the key.
#include "dem/scene.hpp"

#include <filesystem>
#include <string>

namespace tomodem::dem::io {

struct SceneFile {
    Scene scene;
    std::string text;                   // the file as read, stored in the result
    std::filesystem::path packing_path; // resolved against the scene's directory
    bool has_aggregate_material = false;
};

SceneFile read_scene(const std::filesystem::path& path);
/// Parses scene text; `name` is used in messages, `base` resolves a relative packing path.
SceneFile parse_scene(const std::string& text, const std::string& name,
                      const std::filesystem::path& base);

} // namespace tomodem::dem::io
