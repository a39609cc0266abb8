// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The loading history of one dem-run result file (docs/formats.md, "DEM result"), as stored:
// SI units, tension-positive Voigt components (xx, yy, zz, yz, xz, xy).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tomodem::curves {

/// The four fixed tests, and a path: a sequence of stages (docs/model.md, "Loading").
enum class Loading { uniaxial_compression, uniaxial_tension, hydrostatic, triaxial, path };

/// "uniaxial_compression", ... as in the result's `loading` attribute.
const char* loading_name(Loading loading);
/// Throws InputError for a name that is not one of the five loadings.
Loading parse_loading(const std::string& name);

/// Which stress the curves use: the walls' (force over current face area, what a press
/// measures) or the internal one (Love-Weber average over the contacts).
enum class StressSource { walls, internal };
const char* stress_dataset(StressSource source);

/// Which strain the curves use: the gauges' (the specimen's middle, what strain gauges and LVDTs
/// on a real specimen measure; independent of the wall stiffness and of how platens hold the
/// ends) or the platens' (from the wall or layer positions, end zones and wall penetration
/// included). Results of format version 1 have only the latter.
enum class StrainSource { gauges, platens };
const char* strain_source_name(StrainSource source);

using Voigt = std::array<double, 6>;

/// The kinds of a path's stages (docs/model.md, the stage table).
enum class StageKind {
    hydrostatic,
    triaxial_compression,
    triaxial_extension,
    oedometric,
    proportional
};
/// "hydrostatic", ... as dem-run names them in the `kinds` attribute.
const char* stage_kind_name(StageKind kind);

/// One stage of a path, from the attributes of /history/stage.
struct PathStage {
    StageKind kind = StageKind::hydrostatic;
    bool unload = false; // an axial stage run backwards
    /// Why it ended (`ends`); for the stage a stopped run was in, the run's stop_reason.
    std::string end;
};

struct TestHistory {
    std::string source;     // the file it was read from
    std::string provenance; // the result's own provenance (JSON text)
    Loading loading = Loading::uniaxial_compression;
    int axial_axis = 2;               // 0 x, 1 y, 2 z
    double confining_pressure_pa = 0; // magnitude, >= 0
    double strain_rate_per_s = 0;
    bool interrupted = false; // status "interrupted": the history stops early
    std::string status, stop_reason;
    StressSource stress_source = StressSource::walls;
    StrainSource strain_source = StrainSource::gauges; // the one read
    std::string strain_dataset;                        // where it was read from

    std::vector<std::int64_t> step;
    std::vector<double> time_s;
    std::vector<Voigt> strain;    // tension-positive, dimensionless
    std::vector<Voigt> stress_pa; // tension-positive
    /// /history/phase when the result has it: 0 hydrostatic ramp and hold, 1 axial loading.
    std::vector<std::int64_t> phase;
    /// Paths only: /history/stage, each row's index into `stages`, and the stages the rows
    /// reach (those a stopped run did not reach are left out, with a warning).
    std::vector<std::int64_t> stage;
    std::vector<PathStage> stages;

    /// Things the reader converted or noticed (non-SI units, an interrupted run).
    std::vector<std::string> warnings;

    std::size_t size() const { return step.size(); }
};

/// Reads and checks a dem-run result (format versions 1 and 2). Stresses or strains stored in
/// other known units (kPa, MPa, GPa; %) are converted to SI with a warning; unknown units, a
/// wrong format, mismatched lengths, non-finite values or fewer than 3 samples are InputErrors
/// naming the file and dataset. Gauge strains asked of a version-1 result fall back to the
/// platens' with a warning. A path needs /history/stage with its `kinds` and `ends`: a stage
/// index out of the kinds, indices that decrease, or a reached stage without an end are
/// InputErrors.
TestHistory read_result(const std::filesystem::path& path, StressSource stress_source,
                        StrainSource strain_source = StrainSource::gauges);

} // namespace tomodem::curves
