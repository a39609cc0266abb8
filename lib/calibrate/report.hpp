// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The JSON report blocks of calibrate --report (docs/calibration.md, "Report"): for each step,
// its targets, what it achieved and their relative errors, and every evaluation it ran, with
// wall times. SI units; angles in degrees, as the names say.
#include "calibrate/compaction.hpp"
#include "calibrate/elastic.hpp"
#include "calibrate/friction.hpp"
#include "calibrate/interface.hpp"
#include "calibrate/strength.hpp"

#include <nlohmann/json.hpp>

namespace tomodem::calibrate {

nlohmann::json report(const ElasticTargets& targets, const ElasticCalibration& c);
nlohmann::json report(const CompactionTargets& targets, const CompactionCalibration& c);
nlohmann::json report(const StrengthTargets& targets, const StrengthCalibration& c);
nlohmann::json report(const FrictionTargets& targets, const FrictionCalibration& c);
nlohmann::json report(const InterfaceTargets& targets, const InterfaceCalibration& c);

} // namespace tomodem::calibrate
