// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/curve_csv.hpp"

#include "core/error.hpp"
#include "core/text.hpp"
#include "curves/curve_table.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>

namespace tomodem::curves {

namespace {

const char* axis_name(int axis) {
    return axis == 0 ? "x" : axis == 1 ? "y" : "z";
}

std::string one_line(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r')
            c = ' ';
    return s;
}

} // namespace

void write_curve_csv(std::ostream& out, const TestHistory& h, const Curve& c,
                     std::size_t loading_start, const std::string& provenance) {
    const int a = h.axial_axis;
    out << "# tomodem test curves (extract-curves)\n"
        << "# source: " << h.source << '\n'
        << "# provenance: " << provenance << '\n';
    if (!h.provenance.empty())
        out << "# source_provenance: " << one_line(h.provenance) << '\n';
    out << "# loading: " << loading_name(h.loading) << '\n'
        << fmt::format("# confining_pressure_MPa: {:.9g}\n", h.confining_pressure_pa / 1e6)
        << fmt::format("# strain_rate_per_s: {:.9g}\n", h.strain_rate_per_s)
        << "# status: " << h.status
        << (h.stop_reason.empty() ? "" : " (" + one_line(h.stop_reason) + ")") << '\n'
        << "# stress: " << stress_dataset(h.stress_source) << '\n'
        << "# strain: " << h.strain_dataset << " (" << strain_source_name(h.strain_source) << ")\n"
        << "# sign_convention: compression positive (dem-run stores tension positive)\n"
        << fmt::format("# axes: axial = {}, transverse = mean of {} and {}; eps_v = eps_a + 2 "
                       "eps_t; p = (sigma_a + 2 sigma_l)/3; q = sigma_a - sigma_l\n",
                       axis_name(a), axis_name((a + 1) % 3), axis_name((a + 2) % 3))
        << "# units: strains dimensionless, measured from the first row; stresses MPa; time s\n";
    const bool path = h.loading == Loading::path;
    if (path) {
        std::string kinds, ends;
        for (const auto& st : h.stages) {
            kinds += fmt::format("{}{}{}", kinds.empty() ? "" : "; ", stage_kind_name(st.kind),
                                 st.unload ? " (unload)" : "");
            ends += (ends.empty() ? "" : "; ") + one_line(st.end);
        }
        out << "# stage: the index of the path's stage, from 0 (stage_kinds, stage_ends)\n"
            << "# stage_kinds: " << kinds << '\n'
            << "# stage_ends: " << ends << '\n';
    } else {
        out << "# stage: 0 hydrostatic ramp, 1 axial loading (from row " << loading_start << ")\n";
    }
    out << curve_csv_columns << '\n';
    for (std::size_t i = 0; i < c.size(); ++i)
        out << fmt::format("{},{:.9g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n",
                           h.step[i], h.time_s[i],
                           path ? h.stage[i] : std::int64_t{i >= loading_start}, c.eps_a[i],
                           c.eps_t[i], c.eps_v[i], c.sigma_a[i] / 1e6, c.sigma_l[i] / 1e6,
                           c.p[i] / 1e6, c.q[i] / 1e6);
}

ReferenceCurve read_reference_csv(const std::filesystem::path& path) {
    CurveTable t = read_curve_table(path, "experimental curve");
    ReferenceCurve r;
    r.source = t.source;
    r.label = path.stem().string();
    const std::string& src = r.source;
    if (const auto loading = t.metadata.find("loading");
        loading != t.metadata.end() && loading->second == loading_name(Loading::path))
        throw InputError("'" + src +
                         "': the curves of a loading path have no single axial "
                         "loading to overlay");
    if (const auto label = t.metadata.find("label"); label != t.metadata.end())
        r.label = label->second;
    double v = 0;
    if (const auto c = t.metadata.find("confining_pressure_MPa");
        c != t.metadata.end() && parse_double(c->second, v))
        r.confining_pressure_pa = v * 1e6;
    auto& values = t.values;
    const auto has = [&](Quantity q) { return t.has(q); };
    if (!has(Quantity::q) && has(Quantity::sigma_a) && has(Quantity::sigma_l)) {
        const auto& sa = values[Quantity::sigma_a];
        const auto& sl = values[Quantity::sigma_l];
        auto& q = values[Quantity::q];
        for (std::size_t i = 0; i < sa.size(); ++i)
            q.push_back(sa[i] - sl[i]);
        if (!has(Quantity::p)) {
            auto& p = values[Quantity::p];
            for (std::size_t i = 0; i < sa.size(); ++i)
                p.push_back((sa[i] + 2 * sl[i]) / 3);
        }
    }
    const bool deviatoric = has(Quantity::eps_a) && has(Quantity::q);
    const bool volumetric = has(Quantity::eps_v) && has(Quantity::p);
    if (!deviatoric && !volumetric)
        throw InputError(fmt::format(
            "'{}': columns [{}] give no curve: expected eps_a and q_<unit> (deviatoric tests) or "
            "eps_v and p_<unit> (hydrostatic tests), stress units Pa, kPa, MPa or GPa",
            src, t.header_list()));
    if (t.rows < 2)
        throw InputError("'" + src + "': fewer than two data rows");

    // Our own curve CSVs carry the hydrostatic ramp too: keep the axial loading only.
    std::size_t first = 0;
    if (has(Quantity::stage)) {
        const auto& stage = values[Quantity::stage];
        while (first < stage.size() && stage[first] < 0.5)
            ++first;
        if (first == stage.size())
            throw InputError("'" + src + "': no row of stage 1 (axial loading)");
    }
    const auto take = [&](Quantity q, bool shift) {
        std::vector<double> out;
        if (!has(q))
            return out;
        const auto& column = values[q];
        for (std::size_t i = first; i < column.size(); ++i)
            out.push_back(column[i] - (shift && first > 0 ? column[first] : 0.0));
        return out;
    };
    r.eps_a = take(Quantity::eps_a, true);
    r.eps_t = take(Quantity::eps_t, true);
    r.eps_v = take(Quantity::eps_v, true);
    r.q = take(Quantity::q, false);
    r.p = take(Quantity::p, false);
    return r;
}

void write_summary_csv(std::ostream& out, const std::vector<SummaryRow>& rows,
                       const std::vector<Finding>& findings, const std::string& provenance) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    out << "# tomodem limit states against confinement (extract-curves)\n"
        << "# provenance: " << provenance << '\n'
        << "# sign_convention: compression positive; strains from the start of the axial "
           "loading\n"
        << "# units: stresses MPa, moduli GPa, strains dimensionless; nan = does not apply\n";
    for (const auto& f : findings)
        out << "# finding: " << f.statement << '\n';
    out << "test,loading,confining_pressure_MPa,status,young_modulus_GPa,poisson_ratio,"
           "bulk_modulus_GPa,limit_kind,q_limit_MPa,p_limit_MPa,eps_a_limit,eps_a_limit_from,"
           "eps_a_limit_to,eps_t_limit,"
           "eps_v_limit,q_transition_MPa,p_transition_MPa,eps_a_transition,eps_v_transition,"
           "q_residual_MPa,residual_stabilised,warnings\n";
    for (const auto& row : rows) {
        const LimitStates& s = *row.states;
        const bool hydro = s.loading == Loading::hydrostatic;
        const auto el = [&](double ElasticFit::*field, double scale, bool applies) {
            return s.elastic && applies ? (*s.elastic).*field / scale : nan;
        };
        const auto tr = [&](double StatePoint::*field, double scale) {
            return s.transition ? (*s.transition).*field / scale : nan;
        };
        out << fmt::format(
            "{},{},{:.6g},{},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
            "{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n",
            row.test, loading_name(s.loading), s.confining_pressure_pa / 1e6, row.history->status,
            el(&ElasticFit::young_modulus_pa, 1e9, !hydro),
            el(&ElasticFit::poisson_ratio, 1, !hydro), el(&ElasticFit::bulk_modulus_pa, 1e9, hydro),
            limit_kind_name(s.limit_kind), s.limit.q / 1e6, s.limit.p / 1e6, s.limit.eps_a,
            s.limit_band_eps_a ? s.limit_band_eps_a->first : nan,
            s.limit_band_eps_a ? s.limit_band_eps_a->second : nan, s.limit.eps_t, s.limit.eps_v,
            tr(&StatePoint::q, 1e6), tr(&StatePoint::p, 1e6), tr(&StatePoint::eps_a, 1),
            tr(&StatePoint::eps_v, 1), s.residual ? s.residual->q / 1e6 : nan,
            s.residual ? (s.residual_stabilised ? "yes" : "no") : "nan",
            s.warnings.size() + row.history->warnings.size());
    }
}

void write_stages_csv(std::ostream& out, const std::vector<StageRows>& tests,
                      const std::string& provenance) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    out << "# tomodem stages of loading paths (extract-curves)\n"
        << "# provenance: " << provenance << '\n'
        << "# sign_convention: compression positive; strains from the first row of the test\n"
        << "# units: stresses MPa, moduli GPa, strains dimensionless; nan = does not apply\n"
        << "test,stage,kind,unload,ramp,end_reason,first_row,last_row,p_start_MPa,q_start_MPa,"
           "p_end_MPa,q_end_MPa,eps_a_end,eps_v_end,modulus,modulus_GPa,poisson_ratio,"
           "residual_eps_v,limit_kind,q_limit_MPa,p_limit_MPa,eps_a_limit\n";
    for (const auto& test : tests)
        for (const auto& s : test.path->stages) {
            const auto* ls = s.limit_states ? &*s.limit_states : nullptr;
            const bool hydrostatic_unload =
                s.stage.kind == StageKind::hydrostatic && s.ramp == Ramp::unloading;
            out << fmt::format(
                "{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},"
                "{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g}\n",
                test.test, s.index, stage_kind_name(s.stage.kind), s.stage.unload ? "yes" : "no",
                ramp_name(s.ramp), one_line(s.stage.end), s.first_row, s.last_row, s.start.p / 1e6,
                s.start.q / 1e6, s.end.p / 1e6, s.end.q / 1e6, s.end.eps_a, s.end.eps_v,
                modulus_name(s.stage.kind), s.modulus ? s.modulus->modulus_pa / 1e9 : nan,
                s.modulus && s.modulus->poisson_ratio ? *s.modulus->poisson_ratio : nan,
                hydrostatic_unload ? s.end.eps_v : nan,
                ls ? limit_kind_name(ls->limit_kind) : "nan", ls ? ls->limit.q / 1e6 : nan,
                ls ? ls->limit.p / 1e6 : nan, ls ? ls->limit.eps_a : nan);
        }
}

} // namespace tomodem::curves
