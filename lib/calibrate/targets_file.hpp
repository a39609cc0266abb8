// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A targets file: the macroscopic properties one material is calibrated to, each with its
// source, so a calibration says what it was fitted to and on whose authority (docs/calibration.md,
// "Targets file"). A source that starts with "assumption" marks a value no reference gives.
#include "calibrate/friction.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::calibrate {

struct SourcedValue {
    double value = 0; // SI
    std::string source;
};

struct SourcedTriaxialLimit {
    TriaxialTarget target;
    std::string source;
};

struct TargetsFile {
    std::string material; // what the targets describe
    std::optional<SourcedValue> young_modulus, poisson_ratio, compressive_strength,
        tensile_strength;
    std::optional<std::filesystem::path> hydrostatic_curve; // relative paths: to the file's folder
    std::string hydrostatic_curve_source;
    std::vector<SourcedTriaxialLimit> triaxial_limits;
    // "both" or "compressive" (calibrate/strength.hpp), with the reason for it.
    std::optional<std::string> strength_priority;
    std::string strength_priority_source;
};

/// Whether `source` marks an assumption.
bool is_assumption(const std::string& source);

/// Reads a targets file. Throws InputError, naming the file and line, for TOML that does not
/// parse, an unknown key, a value of the wrong type or outside its range, or a target without a
/// source.
TargetsFile read_targets_file(const std::filesystem::path& path);

} // namespace tomodem::calibrate
