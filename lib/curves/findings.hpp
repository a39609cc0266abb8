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

/// The finding that at high confinement the limit state depends little on the mortar's strength
/// (id mortar_strength): `weakened` are tests of the same campaign with the mortar's T and C0
/// halved. It compares the change of the uniaxial compressive strength with that of q at the
/// highest confinement both sets hold, and holds when the latter is under a quarter of the
/// former [design: "much less"]; undecided when a limit of the four is a lower bound. Empty
/// when either set lacks a uniaxial compression or a triaxial test at a shared confinement.
std::vector<Finding> mortar_strength_finding(const std::vector<const LimitStates*>& tests,
                                             const std::vector<const LimitStates*>& weakened);

} // namespace tomodem::curves
