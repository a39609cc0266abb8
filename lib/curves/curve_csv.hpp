// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Curve tables: the CSV extract-curves writes (compression positive, MPa, '#' metadata lines,
// one header row), the experimental CSVs it overlays, and the summary of limit states.
#include "curves/curve.hpp"
#include "curves/findings.hpp"
#include "curves/history.hpp"
#include "curves/limit_states.hpp"
#include "curves/path_stages.hpp"

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace tomodem::curves {

/// Header row of the curve CSV.
inline constexpr const char* curve_csv_columns =
    "step,time_s,stage,eps_a,eps_t,eps_v,sigma_a_MPa,sigma_l_MPa,p_MPa,q_MPa";

/// Writes one test's curves; `loading_start` is the first row of the axial loading (stage 1;
/// a path's stage column is its stage index), `provenance` the JSON of the run writing the file.
void write_curve_csv(std::ostream& out, const TestHistory& history, const Curve& curve,
                     std::size_t loading_start, const std::string& provenance);

/// A measured (or previously computed) curve to overlay, compression positive, SI.
struct ReferenceCurve {
    std::string source, label;
    std::optional<double> confining_pressure_pa;
    std::vector<double> eps_a, eps_t, eps_v, q, p; // empty when the file has no such column
};

/// Reads a CSV with '#' comments and one header row. Recognised columns (others are ignored):
/// eps_a, eps_t, eps_v (dimensionless, or with the suffix _pct), and q, p, sigma_a, sigma_l
/// with a stress unit suffix (_Pa, _kPa, _MPa, _GPa); q and p are derived from sigma_a and
/// sigma_l when absent. It must give eps_a and q, or eps_v and p; a path's curves are refused.
/// Metadata lines
/// "# label: ..." and "# confining_pressure_MPa: ..." set the legend and the colour match. A
/// `stage` column (a curve CSV of ours) keeps only the axial loading, strains from its start.
/// Missing or ambiguous columns and malformed rows are InputErrors naming the file and line.
ReferenceCurve read_reference_csv(const std::filesystem::path& path);

/// One row of the summary table.
struct SummaryRow {
    std::string test; // a short name: the result file's stem or its folder
    const TestHistory* history = nullptr;
    const LimitStates* states = nullptr;
};

/// Limit states against confinement, one row per test, NaN where a state does not apply, with
/// the findings on them (findings.hpp) as comment lines.
void write_summary_csv(std::ostream& out, const std::vector<SummaryRow>& rows,
                       const std::vector<Finding>& findings, const std::string& provenance);

/// The stages of one path.
struct StageRows {
    std::string test;
    const PathAnalysis* path = nullptr;
};

/// One row per stage of each path: its kind, ramp, end, start and end states, modulus (named
/// by modulus_name), residual volumetric strain and limit state; NaN where one does not apply.
void write_stages_csv(std::ostream& out, const std::vector<StageRows>& tests,
                      const std::string& provenance);

} // namespace tomodem::curves
