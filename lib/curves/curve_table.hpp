// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The stress-strain tables extract-curves reads (measured curves to overlay, histories from
// other codes or a press): '#' lines, one header row, comma-separated rows. Columns are
// recognised by name, compression positive, and converted to SI from their unit suffix:
//   eps_a, eps_t, eps_v       dimensionless, or _pct for percent
//   sigma_a, sigma_l, q, p    _Pa, _kPa, _MPa or _GPa (or no suffix with "# stress_unit: MPa")
//   stage                     0 hydrostatic ramp, 1 axial loading
//   step, time_s              the sample's step and time, s
// Other columns are ignored.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tomodem::curves {

enum class Quantity { eps_a, eps_t, eps_v, q, p, sigma_a, sigma_l, stage, step, time };

struct CurveTable {
    std::string source;
    std::map<std::string, std::string> metadata; // "# key: value" lines, in any place
    std::vector<std::string> header;
    std::map<Quantity, std::vector<double>> values; // SI, one per data row
    std::size_t rows = 0;

    bool has(Quantity q) const { return values.count(q) > 0; }
    /// The header names, comma-separated, for messages.
    std::string header_list() const;
};

/// Reads a table; `what` names the file's role in messages ("experimental curve", ...).
/// Missing or duplicated columns, unknown units and malformed rows are InputErrors naming the
/// file and line.
CurveTable read_curve_table(const std::filesystem::path& path, const std::string& what);

} // namespace tomodem::curves
