// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/history_csv.hpp"

#include "core/error.hpp"
#include "core/text.hpp"
#include "curves/curve_table.hpp"

#include <cmath>
#include <fmt/format.h>
#include <hdf5.h>

namespace tomodem::curves {

namespace {

std::string meta(const CurveTable& t, const char* key) {
    const auto it = t.metadata.find(key);
    return it == t.metadata.end() ? "" : it->second;
}

double meta_number(const CurveTable& t, const char* key, double fallback) {
    const std::string text = meta(t, key);
    if (text.empty())
        return fallback;
    double v = 0;
    if (!parse_double(text, v) || !std::isfinite(v))
        throw InputError(
            fmt::format("'{}': '# {}: {}' is not a finite number", t.source, key, text));
    return v;
}

} // namespace

TestHistory read_history_csv(const std::filesystem::path& path) {
    CurveTable t = read_curve_table(path, "stress-strain history");
    const std::string& src = t.source;
    TestHistory h;
    h.source = src;
    h.stress_source = StressSource::walls;
    h.strain_dataset = "the CSV's strain columns";

    const std::string loading = meta(t, "loading");
    if (loading.empty())
        throw InputError(fmt::format("'{}': no '# loading: ...' line (uniaxial_compression, "
                                     "uniaxial_tension, hydrostatic or triaxial)",
                                     src));
    h.loading = parse_loading(loading);
    // A CSV carries no stage kinds and ends to analyse a path by.
    if (h.loading == Loading::path)
        throw InputError(fmt::format("'{}': a loading path is analysed from its dem-run result "
                                     "(the stage kinds and ends are not in a CSV)",
                                     src));
    h.confining_pressure_pa = meta_number(t, "confining_pressure_MPa", 0) * 1e6;
    if (h.confining_pressure_pa < 0)
        throw InputError(
            fmt::format("'{}': confining_pressure_MPa must be a magnitude (>= 0)", src));
    if (h.loading == Loading::triaxial && !(h.confining_pressure_pa > 0))
        throw InputError(fmt::format("'{}': a triaxial test needs a '# confining_pressure_MPa: "
                                     "...' line with a positive value",
                                     src));
    h.strain_rate_per_s = meta_number(t, "strain_rate_per_s", 0);
    // Our curve CSVs say "completed (reason)" and keep the result's provenance.
    const std::string status = meta(t, "status");
    const auto paren = status.find(" (");
    h.status = status.empty() ? "completed" : status.substr(0, paren);
    if (paren != std::string::npos && status.back() == ')')
        h.stop_reason = status.substr(paren + 2, status.size() - paren - 3);
    if (h.status != "completed" && h.status != "interrupted")
        throw InputError(
            fmt::format("'{}': status '{}' is not 'completed' or 'interrupted'", src, h.status));
    h.interrupted = h.status == "interrupted";
    h.provenance = meta(t, "source_provenance");
    if (h.provenance.empty())
        h.provenance = meta(t, "provenance");
    const std::string sign = meta(t, "sign_convention");
    double to_compression = 1;
    if (sign.rfind("tension positive", 0) == 0)
        to_compression = -1;
    else if (!sign.empty() && sign.rfind("compression positive", 0) != 0)
        throw InputError(fmt::format("'{}': sign_convention '{}' is not 'compression positive' "
                                     "or 'tension positive'",
                                     src, sign));

    auto& v = t.values;
    const auto has = [&](Quantity q) { return t.has(q); };
    const bool hydrostatic = h.loading == Loading::hydrostatic;
    const std::size_t n = t.rows;
    std::vector<double> eps_a(n), eps_t(n), sigma_a(n), sigma_l(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (has(Quantity::eps_a) && has(Quantity::eps_t)) {
            eps_a[i] = v[Quantity::eps_a][i];
            eps_t[i] = v[Quantity::eps_t][i];
        } else if (has(Quantity::eps_a) && has(Quantity::eps_v)) {
            eps_a[i] = v[Quantity::eps_a][i];
            eps_t[i] = (v[Quantity::eps_v][i] - eps_a[i]) / 2;
        } else if (hydrostatic && has(Quantity::eps_v)) {
            eps_a[i] = eps_t[i] = v[Quantity::eps_v][i] / 3;
        } else {
            throw InputError(fmt::format(
                "'{}': columns [{}] give no strains: expected eps_a with eps_t or eps_v{}", src,
                t.header_list(), hydrostatic ? ", or eps_v alone" : ""));
        }
        if (has(Quantity::sigma_a) && has(Quantity::sigma_l)) {
            sigma_a[i] = v[Quantity::sigma_a][i];
            sigma_l[i] = v[Quantity::sigma_l][i];
        } else if (has(Quantity::q) && has(Quantity::sigma_l)) {
            sigma_l[i] = v[Quantity::sigma_l][i];
            sigma_a[i] = sigma_l[i] + v[Quantity::q][i];
        } else if (has(Quantity::q) && has(Quantity::p)) {
            sigma_l[i] = v[Quantity::p][i] - v[Quantity::q][i] / 3;
            sigma_a[i] = v[Quantity::p][i] + 2 * v[Quantity::q][i] / 3;
        } else if (hydrostatic && has(Quantity::p)) {
            sigma_a[i] = sigma_l[i] = v[Quantity::p][i];
        } else {
            throw InputError(fmt::format(
                "'{}': columns [{}] give no stresses: expected sigma_a and sigma_l, or q with "
                "sigma_l or p{} (with a unit suffix such as _MPa)",
                src, t.header_list(), hydrostatic ? ", or p alone" : ""));
        }
    }
    if (n < 3)
        throw InputError(
            fmt::format("'{}': the history has {} sample(s); at least 3 are needed", src, n));
    // Tension-positive tensors with the load along z, as dem-run stores them.
    for (std::size_t i = 0; i < n; ++i) {
        const double a = -to_compression * eps_a[i], l = -to_compression * eps_t[i];
        const double sa = -to_compression * sigma_a[i], sl = -to_compression * sigma_l[i];
        h.strain.push_back({l, l, a, 0, 0, 0});
        h.stress_pa.push_back({sl, sl, sa, 0, 0, 0});
        h.step.push_back(has(Quantity::step) ? static_cast<std::int64_t>(v[Quantity::step][i])
                                             : static_cast<std::int64_t>(i));
        h.time_s.push_back(has(Quantity::time) ? v[Quantity::time][i] : 0.0);
    }
    for (std::size_t i = 1; i < n; ++i)
        if (!(h.time_s[i] >= h.time_s[i - 1]))
            throw InputError(fmt::format("'{}': time_s decreases at data row {}", src, i + 1));
    if (has(Quantity::stage)) {
        // Stage 1 starts on the row the axial loading starts from (as our curve CSV writes
        // it); dem-run's phase turns 1 on the row after, the first of the loading.
        const auto& stage = v[Quantity::stage];
        std::size_t first = n;
        for (std::size_t i = 0; i < n; ++i) {
            if (stage[i] != 0 && stage[i] != 1)
                throw InputError(fmt::format("'{}': stage {} is not 0 (hydrostatic ramp) or 1 "
                                             "(axial loading)",
                                             src, stage[i]));
            if (stage[i] == 1 && first == n)
                first = i;
            if (stage[i] == 0 && first < n)
                throw InputError(fmt::format("'{}': stage returns to 0 at data row {} after the "
                                             "axial loading started",
                                             src, i + 1));
        }
        for (std::size_t i = 0; i < n; ++i)
            h.phase.push_back(first < n && i > first ? 1 : 0);
    }
    if (h.interrupted)
        h.warnings.push_back(fmt::format("{}: the test was interrupted{}: the curves stop early",
                                         src,
                                         h.stop_reason.empty() ? "" : " (" + h.stop_reason + ")"));
    return h;
}

HistoryFormat parse_history_format(const std::string& name) {
    if (name == "auto")
        return HistoryFormat::automatic;
    if (name == "result")
        return HistoryFormat::result;
    if (name == "csv")
        return HistoryFormat::csv;
    throw InputError("input format '" + name + "' is not auto, result or csv");
}

TestHistory read_history(const std::filesystem::path& path, StressSource stress_source,
                         StrainSource strain_source, HistoryFormat format) {
    if (format == HistoryFormat::automatic) {
        // An .h5 that is not HDF5 is a damaged result, not a CSV.
        const std::string ext = path.extension().string();
        format = ext == ".h5" || ext == ".hdf5" || H5Fis_hdf5(path.c_str()) > 0
                     ? HistoryFormat::result
                     : HistoryFormat::csv;
    }
    if (format == HistoryFormat::result)
        return read_result(path, stress_source, strain_source);
    if (stress_source != StressSource::walls)
        throw InputError(fmt::format("'{}': a CSV history has one stress; --stress internal "
                                     "applies to dem-run results",
                                     path.string()));
    return read_history_csv(path);
}

} // namespace tomodem::curves
