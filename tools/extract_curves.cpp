// SPDX-License-Identifier: GPL-3.0-or-later
// extract-curves: stress-strain curves, limit states and figures from dem-run results.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "curves/curve_csv.hpp"
#include "curves/figure.hpp"
#include "curves/findings.hpp"
#include "curves/history.hpp"
#include "curves/history_csv.hpp"
#include "curves/limit_states.hpp"
#include "curves/path_stages.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <optional>

using namespace tomodem;
using namespace tomodem::curves;

namespace {

void write_text(const cli::AtomicOutput& out, const std::string& what,
                const std::function<void(std::ostream&)>& body) {
    std::ofstream f(out.temp_path());
    body(f);
    f.flush();
    if (!f)
        throw std::runtime_error("cannot write " + what + " '" + out.final_path().string() + "'");
}

} // namespace

int main(int argc, char** argv) {
    cli::Tool tool("extract-curves",
                   "Curves (CSV, compression positive, MPa), limit states (JSON: E, nu, peak or "
                   "plateau, contractancy-dilatancy transition, residual strength; a loading "
                   "path stage by stage) and figures (PNG + SVG in the paper's layout) from "
                   "dem-run result files.");
    std::vector<std::string> inputs, experimental, labels, weakened_mortar;
    std::string output, limits, summary, stages, plot, stress_paths, title, caption,
        stress = "walls", strain = "gauges", fit_range = "0.1:0.4", stage_fit_range = "0.1:0.4";
    // Concrete, mortar and rock stay linear under hydrostatic pressure up to about 50 MPa; past
    // that pores collapse, so a range relative to a 650 MPa maximum would miss the slope.
    std::string hydrostatic_fit_range = "5MPa:40MPa";
    LimitStateOptions o;
    auto& app = tool.app();
    app.add_option("results", inputs,
                   "dem-run result files (.h5), or stress-strain CSVs from another code or a "
                   "press (docs/formats.md)")
        ->required()
        ->check(CLI::ExistingFile);
    std::string input_format = "auto";
    app.add_option("--input-format", input_format,
                   "auto (HDF5 files are dem-run results, others CSV histories), result or csv")
        ->check(CLI::IsMember({"auto", "result", "csv"}))
        ->capture_default_str();
    app.add_option("-o,--output", output,
                   "Curve CSV of the (single) input: step, time, stage, eps_a, eps_t, eps_v, "
                   "sigma_a, sigma_l, p, q");
    app.add_option("--limits", limits, "Limit states of every input as JSON");
    app.add_option("--summary", summary,
                   "Limit states against confinement, one CSV row per input (not a path)");
    app.add_option("--stages", stages,
                   "Stages of the loading paths among the inputs, one CSV row per stage");
    app.add_option(
        "--plot", plot,
        "Figure PREFIX: writes PREFIX.png, PREFIX.svg and the gnuplot script PREFIX.gnu");
    app.add_option("--stress-paths", stress_paths,
                   "q-p figure PREFIX: the stress path of every input, limit states filled, lower "
                   "bounds (a test that ended before its limit state) open; writes PREFIX.png, "
                   "PREFIX.svg and PREFIX.gnu");
    app.add_option("--experimental", experimental,
                   "Measured curve CSV(s) to overlay (eps_a, eps_t, eps_v, q_MPa, p_MPa, ...; "
                   "see docs/formats.md)")
        ->check(CLI::ExistingFile);
    app.add_option("--weakened-mortar", weakened_mortar,
                   "Results of the same campaign with the mortar's T and C0 halved (a uniaxial "
                   "compression and a triaxial test at one of the inputs' confinements): adds the "
                   "finding that at high confinement the limit state depends little on the "
                   "mortar's strength")
        ->check(CLI::ExistingFile);
    app.add_option("--label", labels, "Legend label of each input, in order");
    app.add_option("--title", title, "Figure title (default: from the loading)");
    app.add_option("--caption", caption,
                   "One line under the title of --plot and --stress-paths figures, e.g. where "
                   "the parameters come from");
    app.add_option("--stress", stress,
                   "walls: force over face area (what a press measures); internal: contact "
                   "average")
        ->check(CLI::IsMember({"walls", "internal"}))
        ->capture_default_str();
    app.add_option("--strain", strain,
                   "gauges: the specimen's middle, as strain gauges measure it (independent of the "
                   "wall stiffness); platens: from the wall or layer positions")
        ->check(CLI::IsMember({"gauges", "platens"}))
        ->capture_default_str();
    app.add_option("--fit-range", fit_range,
                   "Stress range of the elastic fit: fractions of the limit stress (0.1:0.4) or "
                   "stresses (5MPa:40MPa)")
        ->capture_default_str();
    app.add_option("--hydrostatic-fit-range", hydrostatic_fit_range,
                   "The same for the bulk modulus of hydrostatic tests")
        ->capture_default_str();
    app.add_option("--stage-fit-range", stage_fit_range,
                   "Range of each path stage's modulus fit: fractions of the stage's largest "
                   "stress change (0.1:0.4) or stress changes from its start (5MPa:40MPa)")
        ->capture_default_str();
    app.add_option("--smoothing", o.smoothing_window,
                   "Savitzky-Golay window in samples, odd; 0 = from the noise level, 1 = none")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--peak-drop", o.peak_drop,
                   "A peak is a maximum followed by a drop of at least this fraction of it, or "
                   "of the confining pressure where that is larger")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));
    app.add_option("--plateau-slope", o.plateau_slope,
                   "Without a peak, a slope over the last quarter of the loading below this "
                   "fraction of E is a plateau")
        ->capture_default_str()
        ->check(cli::non_negative());
    app.add_option("--limit-band", o.limit_band,
                   "The limit's axial strain is reported with the first and last strains at "
                   "which q comes within this fraction of its maximum (eps_a_from, eps_a_to)")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));
    app.add_option("--confinement-tolerance", o.confinement_tolerance,
                   "Triaxial: the axial loading starts when the stresses reach (1 - this) "
                   "sigma_c")
        ->capture_default_str()
        ->check(cli::in_range(0, 1));

    return tool.run(argc, argv, [&](cli::Run& run) {
        if (output.empty() && limits.empty() && summary.empty() && stages.empty() && plot.empty() &&
            stress_paths.empty())
            throw InputError("nothing to write: give -o, --limits, --summary, --stages, --plot or "
                             "--stress-paths");
        if (!output.empty() && inputs.size() != 1)
            throw InputError(fmt::format("-o writes the curves of one result; {} were given "
                                         "(run once per result)",
                                         inputs.size()));
        if (!labels.empty() && labels.size() != inputs.size())
            throw InputError(
                fmt::format("{} --label for {} results", labels.size(), inputs.size()));
        if (o.smoothing_window > 1 && o.smoothing_window % 2 == 0)
            throw InputError("--smoothing must be odd");
        o.fit_range = parse_fit_range(fit_range);
        LimitStateOptions hydrostatic_options = o;
        hydrostatic_options.fit_range = parse_fit_range(hydrostatic_fit_range);
        const FitRange stage_range = parse_fit_range(stage_fit_range);
        const auto options_for = [&](const TestHistory& h) -> const LimitStateOptions& {
            return h.loading == Loading::hydrostatic ? hydrostatic_options : o;
        };
        const StressSource source =
            stress == "walls" ? StressSource::walls : StressSource::internal;

        // Every output path is checked before the work.
        std::optional<cli::AtomicOutput> csv_out, limits_out, summary_out, stages_out, png_out,
            svg_out, gnu_out, paths_png_out, paths_svg_out, paths_gnu_out;
        if (!output.empty())
            csv_out.emplace(output);
        if (!limits.empty())
            limits_out.emplace(limits);
        if (!summary.empty())
            summary_out.emplace(summary);
        if (!stages.empty())
            stages_out.emplace(stages);
        if (!plot.empty()) {
            png_out.emplace(plot + ".png");
            svg_out.emplace(plot + ".svg");
            gnu_out.emplace(plot + ".gnu");
        }
        if (!stress_paths.empty()) {
            paths_png_out.emplace(stress_paths + ".png");
            paths_svg_out.emplace(stress_paths + ".svg");
            paths_gnu_out.emplace(stress_paths + ".gnu");
        }

        const auto read = [&](const std::string& path) {
            run.add_input(path);
            AnalysedTest t;
            t.history = read_history(
                path, source, strain == "gauges" ? StrainSource::gauges : StrainSource::platens,
                parse_history_format(input_format));
            t.curve = to_compression_positive(t.history);
            return t;
        };
        std::vector<AnalysedTest> tests;
        for (std::size_t i = 0; i < inputs.size(); ++i) {
            AnalysedTest t = read(inputs[i]);
            if (t.history.loading == Loading::path) {
                if (summary_out)
                    throw InputError(fmt::format("'{}' is a loading path: --summary tabulates "
                                                 "fixed tests against confinement; give --stages "
                                                 "for its stages",
                                                 inputs[i]));
                t.path = analyse_path(t.history, t.curve, stage_range, o);
            } else {
                t.states = find_limit_states(t.history, t.curve, options_for(t.history));
            }
            for (const auto& w : t.history.warnings)
                run.warn(w);
            for (const auto& w : t.path ? t.path->warnings : t.states.warnings)
                run.warn(w);
            tests.push_back(std::move(t));
        }
        const bool any_path =
            std::any_of(tests.begin(), tests.end(), [](const AnalysedTest& t) { return t.path; });
        if (stages_out && !any_path)
            throw InputError("--stages tabulates the stages of loading paths, and no input is one");
        label_tests(tests, labels);
        const std::string prov = run.provenance().to_json_string();

        if (csv_out) {
            const AnalysedTest& t = tests.front();
            write_text(*csv_out, "curves", [&](std::ostream& f) {
                write_curve_csv(f, t.history, t.curve, t.states.loading_start_row, prov);
            });
        }
        std::vector<SummaryRow> summary_rows;
        std::vector<const LimitStates*> states;
        for (const auto& t : tests)
            if (!t.path) {
                summary_rows.push_back({test_name(t.history.source), &t.history, &t.states});
                states.push_back(&t.states);
            }
        auto findings = confinement_findings(states);
        if (!weakened_mortar.empty()) {
            std::vector<AnalysedTest> weakened;
            std::vector<const LimitStates*> weakened_states;
            for (const auto& path : weakened_mortar) {
                AnalysedTest t = read(path);
                if (t.history.loading == Loading::path)
                    throw InputError("--weakened-mortar '" + path + "' is a loading path");
                t.states = find_limit_states(t.history, t.curve, options_for(t.history));
                weakened.push_back(std::move(t));
            }
            for (const auto& t : weakened)
                weakened_states.push_back(&t.states);
            const auto m = mortar_strength_finding(states, weakened_states);
            if (m.empty())
                throw InputError("--weakened-mortar needs a uniaxial compression and a triaxial "
                                 "test at one of the inputs' confinements, among both the inputs "
                                 "and the weakened results");
            findings.insert(findings.end(), m.begin(), m.end());
        }
        nlohmann::json findings_json = nlohmann::json::array();
        for (const auto& f : findings) {
            run.info("finding: " + f.statement);
            findings_json.push_back(
                {{"id", f.id}, {"verdict", verdict_name(f.verdict)}, {"statement", f.statement}});
        }
        nlohmann::json all = nlohmann::json::array();
        for (const auto& t : tests) {
            nlohmann::json j = {
                {"source", t.history.source},       {"test", test_name(t.history.source)},
                {"status", t.history.status},       {"stop_reason", t.history.stop_reason},
                {"stress", stress_dataset(source)}, {"strain", t.history.strain_dataset},
                {"samples", t.history.size()}};
            j.update(t.path ? to_json(*t.path, stage_range)
                            : to_json(t.states, options_for(t.history).fit_range));
            j["warnings"] = t.history.warnings;
            for (const auto& w : t.path ? t.path->warnings : t.states.warnings)
                j["warnings"].push_back(w);
            all.push_back(j);
        }
        if (limits_out)
            write_text(*limits_out, "limit states", [&](std::ostream& f) {
                nlohmann::json doc = {{"tool", "extract-curves"},
                                      {"provenance", run.provenance().to_json()},
                                      {"sign_convention", "compression positive"},
                                      {"units", "stresses MPa, moduli GPa, strains dimensionless"},
                                      {"tests", all},
                                      {"findings", findings_json}};
                f << doc.dump(2) << '\n';
            });
        if (summary_out) {
            write_text(*summary_out, "summary", [&](std::ostream& f) {
                write_summary_csv(f, summary_rows, findings, prov);
            });
        }
        if (stages_out) {
            std::vector<StageRows> rows;
            for (const auto& t : tests)
                if (t.path)
                    rows.push_back({test_name(t.history.source), &*t.path});
            write_text(*stages_out, "stages",
                       [&](std::ostream& f) { write_stages_csv(f, rows, prov); });
        }

        if (gnu_out) {
            std::vector<ReferenceCurve> measured;
            for (const auto& path : experimental) {
                run.add_input(path);
                measured.push_back(read_reference_csv(path));
            }
            // The script names its outputs by their final names beside it, so it redraws them
            // in its folder.
            auto figure = build_figure(tests, measured, title);
            figure.caption = caption;
            draw_figure(gnuplot_script(figure, png_out->final_path().filename().string(),
                                       svg_out->final_path().filename().string()),
                        gnu_out->temp_path(), png_out->temp_path(), svg_out->temp_path());
        } else if (!experimental.empty()) {
            throw InputError("--experimental curves are drawn on a figure: give --plot too");
        }

        if (paths_gnu_out) {
            auto figure = build_stress_paths(tests);
            figure.caption = caption;
            draw_figure(gnuplot_script(figure, paths_png_out->final_path().filename().string(),
                                       paths_svg_out->final_path().filename().string()),
                        paths_gnu_out->temp_path(), paths_png_out->temp_path(),
                        paths_svg_out->temp_path());
        }

        for (auto* out : {&csv_out, &limits_out, &summary_out, &stages_out, &png_out, &svg_out,
                          &gnu_out, &paths_png_out, &paths_svg_out, &paths_gnu_out})
            if (*out)
                (*out)->commit();

        run.report()["tests"] = all;
        run.report()["findings"] = findings_json;
        run.info(fmt::format("{} test(s): {}", tests.size(), [&] {
            std::string s;
            for (const auto& t : tests)
                s += t.path ? fmt::format("{}{} of {} stage(s)", s.empty() ? "" : "; ", t.label,
                                          t.path->stages.size())
                            : fmt::format("{}{} {} {:.4g} MPa", s.empty() ? "" : "; ", t.label,
                                          limit_kind_name(t.states.limit_kind),
                                          t.states.limit.q / 1e6);
            return s;
        }()));
    });
}
