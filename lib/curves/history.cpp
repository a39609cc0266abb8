// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/history.hpp"

#include "core/error.hpp"
#include "curves/units.hpp"
#include "h5/file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace tomodem::curves {

const char* loading_name(Loading loading) {
    switch (loading) {
    case Loading::uniaxial_compression:
        return "uniaxial_compression";
    case Loading::uniaxial_tension:
        return "uniaxial_tension";
    case Loading::hydrostatic:
        return "hydrostatic";
    case Loading::triaxial:
        return "triaxial";
    case Loading::path:
        return "path";
    }
    return "?";
}

Loading parse_loading(const std::string& name) {
    for (Loading l : {Loading::uniaxial_compression, Loading::uniaxial_tension,
                      Loading::hydrostatic, Loading::triaxial, Loading::path})
        if (name == loading_name(l))
            return l;
    throw InputError("loading '" + name +
                     "' is not uniaxial_compression, uniaxial_tension, hydrostatic, triaxial or "
                     "path");
}

const char* stage_kind_name(StageKind kind) {
    switch (kind) {
    case StageKind::hydrostatic:
        return "hydrostatic";
    case StageKind::triaxial_compression:
        return "triaxial_compression";
    case StageKind::triaxial_extension:
        return "triaxial_extension";
    case StageKind::oedometric:
        return "oedometric";
    case StageKind::proportional:
        return "proportional";
    }
    return "?";
}

const char* strain_source_name(StrainSource source) {
    return source == StrainSource::gauges ? "gauges" : "platens";
}

const char* stress_dataset(StressSource source) {
    return source == StressSource::walls ? "/history/stress_walls" : "/history/stress_internal";
}

namespace {

constexpr const char* result_format = "tomodem-result";
constexpr int newest_format_version = 2;

class ResultReader {
public:
    ResultReader(const std::filesystem::path& path, TestHistory& h)
        : file_(h5::File::open_read(path)), h_(h) {}

    [[noreturn]] void bad(const std::string& what) const {
        throw InputError("'" + file_.path() + "': " + what);
    }

    std::string text(const char* name) const { return file_.string_attribute("/", name); }
    double number(const char* name) const { return file_.double_attribute("/", name); }

    /// The factor converting `dataset` to SI, from its "unit" attribute.
    double unit_factor(const std::string& dataset, bool is_stress) {
        const bool has = file_.has_attribute(dataset, "unit");
        if (!has && is_stress)
            bad(dataset + " has no 'unit' attribute (expected Pa)");
        const std::string unit = has ? file_.string_attribute(dataset, "unit") : "";
        const auto factor = is_stress ? stress_unit_to_pa(unit) : strain_unit_to_ratio(unit);
        if (!factor)
            bad(fmt::format("{} has unit '{}'; expected {}", dataset, unit,
                            is_stress ? "Pa (or kPa, MPa, GPa)" : "1 (or %)"));
        if (*factor != 1.0)
            h_.warnings.push_back(fmt::format("{}: {} is in {}, not {}; converted", file_.path(),
                                              dataset, unit, is_stress ? "Pa" : "1"));
        return *factor;
    }

    /// The `; `-separated items of an attribute of /history/stage; none if it is empty.
    std::vector<std::string> stage_list(const char* attribute) const {
        if (!file_.has_attribute("/history/stage", attribute))
            bad(fmt::format("/history/stage has no '{}' attribute: the stages of a path are "
                            "unknown",
                            attribute));
        const std::string text = file_.string_attribute("/history/stage", attribute);
        std::vector<std::string> items;
        for (std::size_t start = 0; !text.empty();) {
            const auto sep = text.find("; ", start);
            items.push_back(text.substr(start, sep - start));
            if (sep == std::string::npos)
                break;
            start = sep + 2;
        }
        return items;
    }

    /// /history/stage and its `kinds` and `ends`, for a path.
    void read_stages() {
        if (!file_.exists("/history/stage"))
            bad("a path result needs /history/stage (the stage of each row)");
        h_.stage = file_.read<std::int64_t>("/history/stage");
        const auto kinds = stage_list("kinds");
        const auto ends = stage_list("ends");
        if (ends.size() > kinds.size())
            bad(fmt::format("/history/stage lists {} ends for {} kinds", ends.size(),
                            kinds.size()));
        for (std::size_t t = 0; t < h_.stage.size(); ++t) {
            const std::int64_t s = h_.stage[t];
            if (s < 0 || s >= static_cast<std::int64_t>(kinds.size()))
                bad(fmt::format("/history/stage row {} is stage {}, but 'kinds' lists {} "
                                "stage(s) (0 to {})",
                                t, s, kinds.size(), static_cast<long>(kinds.size()) - 1));
            // dem-run gives every stage a row of its own, in order.
            if (t == 0 && s != 0)
                bad(fmt::format("/history/stage starts with stage {} at row 0; a path starts "
                                "with stage 0",
                                s));
            const std::int64_t previous = t > 0 ? h_.stage[t - 1] : 0;
            if (s < previous || s > previous + 1)
                bad(fmt::format("/history/stage goes from {} to {} at row {}: the stages must "
                                "follow each other from 0, each with rows",
                                previous, s, t));
        }
        const std::size_t reached =
            h_.stage.empty() ? 0 : static_cast<std::size_t>(h_.stage.back()) + 1;
        constexpr const char* unload = " (unload)";
        for (std::size_t i = 0; i < reached; ++i) {
            PathStage st;
            std::string name = kinds[i];
            if (name.size() > std::strlen(unload) &&
                name.compare(name.size() - std::strlen(unload), std::string::npos, unload) == 0) {
                st.unload = true;
                name.resize(name.size() - std::strlen(unload));
            }
            const auto known = {StageKind::hydrostatic, StageKind::triaxial_compression,
                                StageKind::triaxial_extension, StageKind::oedometric,
                                StageKind::proportional};
            const auto kind = std::find_if(known.begin(), known.end(),
                                           [&](StageKind k) { return name == stage_kind_name(k); });
            if (kind == known.end())
                bad(fmt::format("stage {} has kind '{}', not hydrostatic, triaxial_compression, "
                                "triaxial_extension, oedometric or proportional",
                                i, kinds[i]));
            st.kind = *kind;
            // A run stopped in a stage (max_steps, a signal) records no end for it.
            if (i < ends.size())
                st.end = ends[i];
            else if (i + 1 == reached && !h_.stop_reason.empty())
                st.end = h_.stop_reason;
            else
                bad(fmt::format("stage {} ({}) has rows but no end in 'ends'", i, kinds[i]));
            h_.stages.push_back(st);
        }
        if (reached < kinds.size())
            h_.warnings.push_back(fmt::format(
                "{}: the run stopped ({}) in stage {} of {}: the later stages have no rows",
                file_.path(), h_.stop_reason.empty() ? "no reason given" : h_.stop_reason,
                reached - 1, kinds.size()));
    }

    std::vector<Voigt> tensors(const std::string& dataset, bool is_stress) {
        std::vector<std::size_t> dims;
        const auto flat = file_.read<double>(dataset, &dims);
        if (dims.size() != 2 || dims[1] != 6)
            bad(dataset + " must have shape [T][6] (Voigt xx, yy, zz, yz, xz, xy)");
        const double f = unit_factor(dataset, is_stress);
        std::vector<Voigt> out(dims[0]);
        for (std::size_t t = 0; t < dims[0]; ++t)
            for (int c = 0; c < 6; ++c) {
                const double v = flat[6 * t + c];
                if (!std::isfinite(v))
                    bad(fmt::format("{} row {} is not finite", dataset, t));
                out[t][c] = f * v;
            }
        return out;
    }

    void read() {
        if (!file_.has_attribute("/", "format") || text("format") != result_format)
            bad(fmt::format(
                "not a dem-run result (root attribute format must be '{}'{})", result_format,
                file_.has_attribute("/", "format") ? ", not '" + text("format") + "'" : ""));
        const double version = number("format_version");
        if (version != 1 && version != newest_format_version)
            bad(fmt::format("format_version {} is not supported (this reader knows 1 to {})",
                            version, newest_format_version));
        h_.loading = parse_loading(text("loading"));
        const double axis = number("axial_axis");
        if (axis != 0 && axis != 1 && axis != 2)
            bad(fmt::format("axial_axis {} is not 0, 1 or 2", axis));
        h_.axial_axis = static_cast<int>(axis);
        h_.confining_pressure_pa = number("confining_pressure");
        if (!std::isfinite(h_.confining_pressure_pa) || h_.confining_pressure_pa < 0)
            bad(fmt::format("confining_pressure {} Pa is not a non-negative magnitude",
                            h_.confining_pressure_pa));
        if (h_.loading == Loading::triaxial && h_.confining_pressure_pa <= 0)
            bad("a triaxial test needs a positive confining_pressure");
        h_.strain_rate_per_s = number("strain_rate");
        h_.status = text("status");
        h_.stop_reason = file_.has_attribute("/", "stop_reason") ? text("stop_reason") : "";
        if (file_.has_attribute("/", "provenance"))
            h_.provenance = text("provenance");
        if (h_.status == "interrupted") {
            h_.interrupted = true;
        } else if (h_.status != "completed") {
            bad("status '" + h_.status + "' is not 'completed' or 'interrupted'");
        }

        h_.step = file_.read<std::int64_t>("/history/step");
        h_.time_s = file_.read<double>("/history/time");
        if (version == 1) {
            if (h_.strain_source == StrainSource::gauges)
                h_.warnings.push_back(fmt::format(
                    "{}: a format-1 result has no gauge strains; the curves use the platens' "
                    "strains (wall or layer positions), which include the wall penetration",
                    file_.path()));
            h_.strain_source = StrainSource::platens;
            h_.strain_dataset = "/history/strain";
        } else {
            h_.strain_dataset =
                std::string("/history/strain_") + strain_source_name(h_.strain_source);
        }
        h_.strain = tensors(h_.strain_dataset, false);
        h_.stress_pa = tensors(stress_dataset(h_.stress_source), true);
        if (file_.exists("/history/phase"))
            h_.phase = file_.read<std::int64_t>("/history/phase");
        if (h_.loading == Loading::path)
            read_stages();
        const std::size_t n = h_.step.size();
        for (const auto& [name, size] :
             {std::pair<const char*, std::size_t>{"/history/time", h_.time_s.size()},
              {h_.strain_dataset.c_str(), h_.strain.size()},
              {stress_dataset(h_.stress_source), h_.stress_pa.size()},
              {"/history/phase", h_.phase.empty() ? n : h_.phase.size()},
              {"/history/stage", h_.stage.empty() ? n : h_.stage.size()}})
            if (size != n)
                bad(fmt::format("{} has {} rows but /history/step has {}", name, size, n));
        if (n < 3)
            bad(fmt::format("the history has {} sample(s); at least 3 are needed", n));
        for (std::size_t t = 1; t < n; ++t)
            if (!(h_.time_s[t] >= h_.time_s[t - 1]))
                bad(fmt::format("/history/time decreases at row {}", t));
        if (h_.interrupted)
            h_.warnings.push_back(fmt::format(
                "{}: the run was interrupted ({}) after {} samples (step {}): the curves stop "
                "early and limit states beyond that point are missing",
                file_.path(), h_.stop_reason.empty() ? "no reason given" : h_.stop_reason, n,
                h_.step.back()));
    }

private:
    h5::File file_;
    TestHistory& h_;
};

} // namespace

TestHistory read_result(const std::filesystem::path& path, StressSource stress_source,
                        StrainSource strain_source) {
    TestHistory h;
    h.source = path.string();
    h.stress_source = stress_source;
    h.strain_source = strain_source;
    ResultReader(path, h).read();
    return h;
}

} // namespace tomodem::curves
