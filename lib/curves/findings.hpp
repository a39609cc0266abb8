// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The paper's qualitative findings on concrete under confinement (docs/calibration.md,
// "Findings"), checked on the limit states of a campaign's compression tests (uniaxial
// compression and triaxial tests): each finding is a statement with the measured numbers and a
// verdict. A lower-bound limit (a test stopped before its limit state) can leave a finding
// undecided, and the verdict says so rather than guess.
#include "curves/limit_states.hpp"

#include <string>
#include <vector>

namespace tomodem::curves {

enum class Verdict { holds, fails, undecided };
const char* verdict_name(Verdict v);

struct Finding {
    std::string id; // strength_rises, peak_then_plateau, transition_persists, ductility_rises
    Verdict verdict = Verdict::undecided;
    std::string statement; // one line, with the numbers (MPa, strains)
};

/// The findings on the compression tests among `tests` (at least two confinements; none else).
std::vector<Finding> confinement_findings(const std::vector<const LimitStates*>& tests);

} // namespace tomodem::curves
