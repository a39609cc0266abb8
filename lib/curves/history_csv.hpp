// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A test history from a stress-strain CSV written by another code or by a press, so that its
// limit states come from the same analysis as a dem-run result's (docs/formats.md, "Histories
// from other codes"). The table (curve_table.hpp) is compression positive unless its
// "# sign_convention:" line says "tension positive"; metadata lines give the test:
//   # loading: uniaxial_compression | uniaxial_tension | hydrostatic | triaxial   (required)
//   # confining_pressure_MPa: 50          (required for triaxial tests)
//   # strain_rate_per_s, # status (completed or interrupted), # stress_unit   (optional)
// Columns: eps_a with eps_t or eps_v (a hydrostatic test may give eps_v alone: isotropic
// strains), and sigma_a with sigma_l, or q with sigma_l or p (a hydrostatic test may give p
// alone); stage (0 hydrostatic ramp, 1 from the row the axial loading starts on), step and
// time_s are optional. extract-curves' own curve CSV (-o) is such a file.
#include "curves/history.hpp"

#include <filesystem>
#include <string>

namespace tomodem::curves {

/// Reads a CSV history as a dem-run result read by read_result would be: tension-positive
/// tensors, loading axis z. Missing metadata or columns are InputErrors naming the file and
/// what to add.
TestHistory read_history_csv(const std::filesystem::path& path);

enum class HistoryFormat { automatic, result, csv };
/// "auto", "result" or "csv"; an InputError otherwise.
HistoryFormat parse_history_format(const std::string& name);

/// read_result or read_history_csv; `automatic` takes HDF5 files (and any .h5 or .hdf5 file)
/// for results. `stress_source` and `strain_source` apply to results only (a CSV history has
/// one stress and one strain).
TestHistory read_history(const std::filesystem::path& path, StressSource stress_source,
                         StrainSource strain_source, HistoryFormat format);

} // namespace tomodem::curves
