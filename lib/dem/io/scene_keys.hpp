// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The vocabulary of the scene file as one table, after YADE's attribute tables: every key of
// every table with its unit, whether it is required, its range, its default and its meaning.
// The parser (scene_file.cpp) reads keys only through it (so ranges and units are checked and
// named in one place), the defaults are those of a default-constructed Scene (scene.hpp), and
// docs/scene.md shows the tables scene_keys_markdown() prints (`dem-run --scene-keys`; a test
// checks that the two agree). The material keys are model::material_keys.
#include "core/bounds.hpp"
#include "dem/scene.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace tomodem::dem::io {

enum class KeyKind { number, whole_number, number_or_auto, choice, flag, number_list, path };

struct SceneKey {
    std::string_view table; // "numerics"
    std::string_view name;  // "damping"
    KeyKind kind;
    std::string_view unit; // in the file; "–" for none
    // Empty: optional, with the default below; otherwise when it is required, in words.
    std::string_view required;
    Bounds bounds; // of a number, in file units
    std::string_view doc;
    std::string (*shown_default)(const Scene&) = nullptr; // null: no default (required or none)
    std::vector<std::string_view> choices = {};           // for KeyKind::choice
};

/// Every key but the material ones, in document order.
const std::vector<SceneKey>& scene_keys();
/// The key `name` of `table`; throws std::logic_error if the vocabulary has no such key.
const SceneKey& scene_key(std::string_view table, std::string_view name);

/// The tables of docs/scene.md, one markdown table per scene table with a `## [table]` title.
std::string scene_keys_markdown();

} // namespace tomodem::dem::io
