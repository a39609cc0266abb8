// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A loading path analysed stage by stage, as a lab reads a multi-stage test (Gabet et al. 2008
// on R30A7): the state each stage starts from and ends at, its modulus over a range of its
// stress change, the limit state of an axial loading stage that reaches one, and the residual
// volumetric strain a hydrostatic unload leaves (the compaction). Compression positive, SI;
// strains from the first row of the test.
#include "curves/curve.hpp"
#include "curves/history.hpp"
#include "curves/limit_states.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::curves {

/// Which way a stage drives its stress measure: a hydrostatic ramp up or down (or a hold), an
/// axial stage forwards or, `unload = true`, backwards.
enum class Ramp { loading, unloading, hold };
const char* ramp_name(Ramp ramp);

/// The slope a stage's kind gives (modulus_name): dq/deps_a of a triaxial stage (Young's
/// modulus, with Poisson's ratio -deps_t/deps_a: the lateral stress is held, the lateral strain
/// free), dsigma_a/deps_a of an oedometric one (the constrained modulus), dq/deps_a of a
/// proportional one (along its stress path), dp/deps_v of a hydrostatic one (bulk modulus).
struct StageModulus {
    double modulus_pa = 0, r2 = 0;
    std::optional<double> poisson_ratio; // triaxial stages
    double r2_poisson = 0;
    double from_pa = 0, to_pa = 0; // the range of |stress change| from the stage's start fitted
    std::size_t points = 0;
};

/// The JSON key of a stage's modulus: young_modulus_GPa, constrained_modulus_GPa,
/// deviatoric_stiffness_GPa or bulk_modulus_GPa.
const char* modulus_name(StageKind kind);

struct StageAnalysis {
    std::size_t index = 0;
    PathStage stage;
    Ramp ramp = Ramp::loading;
    std::size_t first_row = 0, last_row = 0; // the stage's own rows
    /// The state it started from (the previous stage's last row; row 0 for the first stage)
    /// and the one it ended at, strains from the first row of the test.
    StatePoint start, end;
    std::optional<StageModulus> modulus; // empty: too few samples in the fitting range
    /// An axial loading stage with a peak or a plateau, or ended past its peak: the limit
    /// states of find_limit_states on the stage (rows and strains of the test).
    std::optional<LimitStates> limit_states;
};

struct PathAnalysis {
    std::vector<StageAnalysis> stages;
    std::vector<std::string> warnings;
};

/// The stages of a path. Each modulus is a least-squares line over the samples of the stage's
/// branch (its start to its largest stress change) whose stress change from the start lies in
/// `range` (fractions of that largest change, or stress changes in Pa).
PathAnalysis analyse_path(const TestHistory& history, const Curve& curve, const FitRange& range,
                          const LimitStateOptions& options);

/// The `stages` array of a path's limit-state JSON (docs/formats.md).
nlohmann::json to_json(const PathAnalysis& analysis, const FitRange& range);

} // namespace tomodem::curves
