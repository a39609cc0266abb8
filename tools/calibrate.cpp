// SPDX-License-Identifier: GPL-3.0-or-later
// calibrate: the paper's identification of the micro-parameters (§3.3) on a packing, automated.
// Runs the steps whose targets are given: E_micro and K_S/K_N from E and ν, the compaction
// branch from a hydrostatic curve, T and C0 from the uniaxial compressive and tensile
// strengths, then φ_i and φ_c from triaxial limit deviators; or, on a concrete, the ITZ factor
// from its compressive strength (lib/calibrate).
#include "calibrate/compaction.hpp"
#include "calibrate/elastic.hpp"
#include "calibrate/friction.hpp"
#include "calibrate/interface.hpp"
#include "calibrate/measure.hpp"
#include "calibrate/report.hpp"
#include "calibrate/strength.hpp"
#include "calibrate/targets_file.hpp"
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "curves/curve_csv.hpp"
#include "curves/units.hpp"
#include "dem/io/material_file.hpp"
#include "dem/io/scene_file.hpp"
#include "packing/packing.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <omp.h>
#include <optional>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool(
        "calibrate",
        "Find the micro-parameters of one material (paper §3.3) so that a homogeneous specimen "
        "of the scene's packing has the target macroscopic properties, and write them as a "
        "material file: the body of a scene's [materials.mortar] or [materials.aggregate] table "
        "(docs/calibration.md). The scene gives the packing, the model (cohesive_radius_factor: "
        "the result holds for that λ_coh), the numerics, the platens and the gauges, and its "
        "[materials.mortar] the values that are not calibrated and the start of the searches; its "
        "loading is replaced by the calibration's. Steps run, each when its targets are given, "
        "in this order: (1) E_micro and K_S/K_N from E and ν (a root search on the link "
        "network's exact static response, corrected by quasi-static uniaxial compression runs "
        "of elastic, unbreakable links); (3) the compaction branch ε_el, K_N2/K_N, ε_cons, "
        "K_N3/K_N from a hydrostatic curve (its three-branch fit matched by hydrostatic ramps, "
        "one run per secant correction); (2) T and C0 from the uniaxial compressive and tensile "
        "strengths (a search on C0/T with T scaled to the tensile strength, each evaluation a "
        "compression and a tension run to their peaks); (4) φ_i, and φ_c with two targets or "
        "more, from limit deviators of triaxial tests (φ_i at the lowest confinement, φ_c at the "
        "highest, bracketed root searches, each evaluation a triaxial test to its limit state; "
        "φ_c first when φ_i alone cannot reach the lowest confinement's target). "
        "Step 3 runs before step 2 because the "
        "compaction onset caps the compressive strength, while T and C0 hardly touch the "
        "hydrostatic curve. Targets the packing cannot give are refused with the range it "
        "gives (exit 2).");
    std::string scene_path, output, packing_override;
    double young = 0, poisson = 0, young_tolerance = 0.01, poisson_tolerance = 0.01;
    double compressive = 0, tensile = 0, strength_tolerance = 0.02, steps_per_strain = 1e7;
    std::string strength_priority = "both";
    std::int64_t run_steps = 5000, hydrostatic_steps = 20000;
    double compaction_tolerance = 0.03;
    int compaction_runs = 8;
    std::string hydrostatic_curve;
    std::vector<std::string> triaxial_limits;
    std::string targets_path;
    double friction_tolerance = 0.03, triaxial_steps_per_strain = 4e6, triaxial_strain_cap = 0.05;
    int friction_runs = 24;
    int max_runs = 5, threads = -1;
    auto& app = tool.app();
    app.add_option("scene", scene_path, "Scene file (TOML) of the specimen")->required();
    app.add_option("-o,--output", output, "Material file to write (.toml)")->required();
    auto* young_opt = app.add_option("--young-modulus", young, "Target Young's modulus E, Pa")
                          ->check(cli::positive());
    auto* poisson_opt = app.add_option("--poisson-ratio", poisson, "Target Poisson's ratio ν")
                            ->check(cli::in_range(0, 0.5));
    young_opt->needs(poisson_opt);
    poisson_opt->needs(young_opt);
    auto* compressive_opt = app.add_option("--compressive-strength", compressive,
                                           "Target uniaxial compressive strength σ_c, Pa")
                                ->check(cli::positive());
    auto* tensile_opt =
        app.add_option("--tensile-strength", tensile, "Target uniaxial tensile strength σ_t, Pa")
            ->check(cli::positive());
    compressive_opt->needs(tensile_opt);
    tensile_opt->needs(compressive_opt);
    double concrete_strength = 0;
    auto* concrete_opt =
        app.add_option("--concrete-compressive-strength", concrete_strength,
                       "Target uniaxial compressive strength of the concrete, Pa: find the ITZ "
                       "degradation factor on the scene's tagged specimen, its materials as they "
                       "are, and write the body of an [interface] table; with --triaxial-limit "
                       "also the interface's phi_i and phi_c on the concrete's limit deviators "
                       "(no other target)")
            ->check(cli::positive());
    app.add_option("--targets", targets_path,
                   "Targets file (TOML, docs/calibration.md): each target with its source; "
                   "targets given as options replace the file's");
    auto* hydrostatic_opt =
        app.add_option("--hydrostatic-curve", hydrostatic_curve,
                       "Target hydrostatic curve: a CSV with eps_v and p columns (p with its "
                       "unit suffix, e.g. p_MPa; the format extract-curves reads, "
                       "docs/formats.md), compression positive; its loading branch, up to the "
                       "largest p, is matched");
    app.add_option("--compaction-tolerance", compaction_tolerance,
                   "Relative tolerance on each feature of the hydrostatic curve's three-branch "
                   "fit (onset pressure, compaction slope, consolidation strain, consolidated "
                   "slope)")
        ->capture_default_str()
        ->check(cli::in_range(1e-3, 0.5));
    app.add_option("--hydrostatic-steps", hydrostatic_steps,
                   "Time steps of each hydrostatic run's ramp to the largest target pressure")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--compaction-runs", compaction_runs, "Hydrostatic runs before giving up")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--triaxial-limit", triaxial_limits,
                   "Target limit deviator of a triaxial test, CONFINEMENT:DEVIATOR (Pa, or "
                   "with a unit: 50MPa:170MPa); once: phi_i, twice or more: phi_i at the "
                   "lowest confinement and phi_c at the highest");
    app.add_option("--friction-tolerance", friction_tolerance,
                   "Relative tolerance on each matched limit deviator")
        ->capture_default_str()
        ->check(cli::in_range(1e-3, 0.5));
    app.add_option("--triaxial-steps-per-strain", triaxial_steps_per_strain,
                   "Time steps per unit axial strain of the triaxial runs")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--triaxial-strain-cap", triaxial_strain_cap,
                   "Axial strain at which a triaxial run without a limit state ends")
        ->capture_default_str()
        ->check(cli::in_range(1e-4, 0.5));
    app.add_option("--friction-runs", friction_runs, "Triaxial runs before giving up")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--strength-tolerance", strength_tolerance,
                   "Relative tolerance on each strength")
        ->capture_default_str()
        ->check(cli::in_range(1e-3, 0.5));
    auto* priority_opt =
        app.add_option("--strength-priority", strength_priority,
                       "both: match sigma_c and sigma_t, or refuse a ratio sigma_c/sigma_t that no "
                       "C0/T gives; compressive: then match sigma_c alone, at the scene's C0/T, "
                       "and report sigma_t as left over (the paper's rock, §4.2)")
            ->capture_default_str()
            ->check(CLI::IsMember({"both", "compressive"}));
    app.add_option("--strength-steps-per-strain", steps_per_strain,
                   "Time steps per unit axial strain of the strength runs")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--young-tolerance", young_tolerance,
                   "Relative tolerance on E of the quasi-static run")
        ->capture_default_str()
        ->check(cli::in_range(1e-4, 0.5));
    app.add_option("--poisson-tolerance", poisson_tolerance,
                   "Absolute tolerance on ν of the quasi-static run")
        ->capture_default_str()
        ->check(cli::in_range(1e-4, 0.1));
    app.add_option("--run-steps", run_steps,
                   "Time steps of each run's ramp to 2e-4 axial strain (more: closer to static)")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--max-runs", max_runs, "Quasi-static runs before giving up")
        ->capture_default_str()
        ->check(cli::positive());
    app.add_option("--packing", packing_override,
                   "Sphere packing (.h5), instead of the scene's packing.file");
    app.add_option("--threads", threads, "OpenMP threads (default: numerics.threads, else all)")
        ->check(cli::non_negative());

    return tool.run(argc, argv, [&](cli::Run& run) {
        const auto warn_of_guards = [&](const std::optional<std::string>& warning) {
            if (warning)
                run.warn(*warning);
        };
        run.add_input(scene_path);
        const auto sf = dem::io::read_scene(scene_path);
        const std::filesystem::path packing_path =
            packing_override.empty() ? sf.packing_path : std::filesystem::path(packing_override);
        if (packing_path.empty())
            throw InputError(scene_path + ": missing key 'packing.file' (or give --packing)");
        const auto packing = packing::read_packing(packing_path);
        run.add_input(packing_path.string());
        cli::AtomicOutput out(output);
        const int n_threads = threads >= 0 ? threads : static_cast<int>(sf.scene.numerics.threads);
        if (n_threads > 0)
            omp_set_num_threads(n_threads);
        auto& r = run.report();
        std::vector<calibrate::TriaxialTarget> triaxial_targets;
        for (const auto& text : triaxial_limits) {
            const auto colon = text.find(':');
            const auto conf = curves::parse_stress_text(std::string_view(text).substr(0, colon));
            const auto q =
                colon == std::string::npos
                    ? std::nullopt
                    : curves::parse_stress_text(std::string_view(text).substr(colon + 1));
            if (!conf || !q)
                throw InputError("--triaxial-limit '" + text +
                                 "' is not CONFINEMENT:DEVIATOR (Pa, or 50MPa:170MPa)");
            triaxial_targets.push_back({conf->value, q->value});
        }
        auto friction_targets = [&](dem::model::PairType pair) {
            calibrate::FrictionTargets t;
            t.tests = triaxial_targets;
            t.tolerance = friction_tolerance;
            t.steps_per_strain = triaxial_steps_per_strain;
            t.strain_cap = triaxial_strain_cap;
            t.max_runs = friction_runs;
            t.pair = pair;
            return t;
        };
        if (concrete_opt->count() > 0) {
            if (young_opt->count() > 0 || compressive_opt->count() > 0 ||
                hydrostatic_opt->count() > 0 || !targets_path.empty())
                throw InputError("--concrete-compressive-strength takes --triaxial-limit only: "
                                 "the interface is found on the concrete, its materials "
                                 "calibrated before");
            if (!sf.has_aggregate_material)
                throw InputError(scene_path + ": the ITZ factor needs the scene's "
                                              "[materials.aggregate] (a concrete scene)");
            calibrate::InterfaceTargets targets;
            targets.compressive_strength = concrete_strength;
            targets.tolerance = strength_tolerance;
            targets.steps_per_strain = steps_per_strain;
            const double specimen_young =
                calibrate::static_elastic_constants(sf.scene, packing).young_modulus;
            // The ITZ factor on the uniaxial strength, then (paper §5.1: "the other parameters
            // ... chosen to obtain the best reproduction of the triaxial behavior") the
            // interface's friction angles on the concrete's triaxial limits, until the factor
            // still holds after them.
            dem::Scene scene = sf.scene;
            auto& itz = scene.parameters.pair[dem::model::interface];
            const auto& mortar = scene.parameters.pair[dem::model::mortar_mortar];
            const auto say = [&](const auto& l) { run.info(l); };
            calibrate::InterfaceCalibration c;
            std::optional<calibrate::FrictionCalibration> fc;
            const auto ft = friction_targets(dem::model::interface);
            constexpr int rounds = 3;
            for (int round = 1;; ++round) {
                c = calibrate::calibrate_interface(scene, packing, specimen_young, targets, say);
                dem::model::apply_degradation_factor(itz, mortar, c.degradation_factor);
                if (triaxial_targets.empty() || (fc && c.evaluations.size() == 1))
                    break;
                if (round == rounds) {
                    run.warn(fmt::format("the ITZ factor moved after the interface's friction "
                                         "angles in each of {} rounds: the triaxial limits were "
                                         "matched with the factor before the last",
                                         rounds));
                    break;
                }
                fc = calibrate::calibrate_friction(scene, packing, ft, say);
                warn_of_guards(calibrate::guards_warning("the interface's friction angles",
                                                         fc->evaluations,
                                                         "--triaxial-steps-per-strain"));
                itz.link_friction_angle = fc->link_friction_angle;
                itz.contact_friction_angle = fc->contact_friction_angle;
            }
            warn_of_guards(calibrate::guards_warning("the ITZ factor's last round", c.evaluations,
                                                     "--strength-steps-per-strain"));
            r["interface"] = calibrate::report(targets, c);
            run.info(fmt::format("ITZ factor {:.5g} in {} runs ({:.1f} s): sigma_c {:.4g} MPa",
                                 c.degradation_factor, c.evaluations.size(), c.wall_time_s,
                                 c.compressive_strength / 1e6));
            std::ofstream f(out.temp_path());
            f << fmt::format(
                "# The interface found by calibrate (docs/calibration.md) on {} spheres: the\n"
                "# body of the scene's [interface] table, with its materials as they are.\n"
                "# Measured: sigma_c {} Pa ({:+.2f} %) against the concrete's {} Pa\n",
                packing.size(), c.compressive_strength,
                100 * (c.compressive_strength / concrete_strength - 1), concrete_strength);
            if (fc) {
                r["friction"] = calibrate::report(ft, *fc);
                for (std::size_t i = 0; i < ft.tests.size(); ++i)
                    f << fmt::format("# Measured: q_lim {} Pa at {} Pa confinement ({:+.2f} %)\n",
                                     fc->limit_deviators[i], ft.tests[i].confining_pressure,
                                     100 *
                                         (fc->limit_deviators[i] / ft.tests[i].limit_deviator - 1));
            }
            f << fmt::format("# provenance: {}\n"
                             "degradation_factor = {:<24} # the interface's T and C0: the "
                             "mortar's over it\n",
                             run.provenance().to_json_string(), c.degradation_factor);
            r["calibrated"] = {"degradation_factor"};
            if (fc) {
                f << fmt::format("link_friction_angle = {:<23.12g} # φ_i, degrees\n"
                                 "contact_friction_angle = {:<20.12g} # φ_c, degrees\n",
                                 radians_to_degrees(itz.link_friction_angle),
                                 radians_to_degrees(itz.contact_friction_angle));
                r["calibrated"].push_back("link_friction_angle");
                r["calibrated"].push_back("contact_friction_angle");
            }
            finish_output(f, out.temp_path());
            out.commit();
            return;
        }

        bool have_elastic = young_opt->count() > 0, have_strength = compressive_opt->count() > 0,
             have_hydrostatic = hydrostatic_opt->count() > 0;
        std::string targets_header;
        if (!targets_path.empty()) {
            run.add_input(targets_path);
            const auto f = calibrate::read_targets_file(targets_path);
            auto& used = r["targets"]["used"] = nlohmann::json::array();
            std::size_t assumed = 0;
            auto use = [&](const std::string& name, const nlohmann::json& value,
                           const std::string& source) {
                used.push_back({{"target", name}, {"value", value}, {"source", source}});
                assumed += calibrate::is_assumption(source);
            };
            auto pair = [&](const std::optional<calibrate::SourcedValue>& a,
                            const std::optional<calibrate::SourcedValue>& b, const char* names,
                            bool& have, double& x, double& y, const char* what) {
                if (have || (!a && !b))
                    return;
                if (!a || !b)
                    throw InputError(targets_path + ": " + what + " need both " + names);
                x = a->value;
                y = b->value;
                have = true;
            };
            pair(f.young_modulus, f.poisson_ratio, "young_modulus and poisson_ratio", have_elastic,
                 young, poisson, "the elastic targets");
            pair(f.compressive_strength, f.tensile_strength,
                 "compressive_strength and tensile_strength", have_strength, compressive, tensile,
                 "the strength targets");
            if (have_elastic && young_opt->count() == 0) {
                use("young_modulus_pa", young, f.young_modulus->source);
                use("poisson_ratio", poisson, f.poisson_ratio->source);
            }
            if (have_strength && compressive_opt->count() == 0) {
                use("compressive_strength_pa", compressive, f.compressive_strength->source);
                use("tensile_strength_pa", tensile, f.tensile_strength->source);
            }
            if (f.strength_priority && priority_opt->count() == 0) {
                strength_priority = *f.strength_priority;
                use("strength_priority", strength_priority, f.strength_priority_source);
            }
            if (!have_hydrostatic && f.hydrostatic_curve) {
                hydrostatic_curve = f.hydrostatic_curve->string();
                have_hydrostatic = true;
                use("hydrostatic_curve", hydrostatic_curve, f.hydrostatic_curve_source);
            }
            if (triaxial_targets.empty())
                for (const auto& t : f.triaxial_limits) {
                    triaxial_targets.push_back(t.target);
                    use("triaxial_limit",
                        {{"confining_pressure_pa", t.target.confining_pressure},
                         {"limit_deviator_pa", t.target.limit_deviator}},
                        t.source);
                }
            r["targets"]["file"] = targets_path;
            r["targets"]["material"] = f.material;
            r["targets"]["assumptions"] = assumed;
            targets_header = fmt::format("# Targets: {} ({}), {} of them from the file, {} of "
                                         "those assumptions (see its sources)\n",
                                         targets_path, f.material, used.size(), assumed);
        }
        if (!have_elastic && !have_strength && !have_hydrostatic && triaxial_targets.empty())
            throw InputError("no targets: give --young-modulus and --poisson-ratio, "
                             "--hydrostatic-curve, --compressive-strength and "
                             "--tensile-strength, --triaxial-limit, or --targets");
        std::optional<curves::ReferenceCurve> hydrostatic_target;
        if (have_hydrostatic) {
            run.add_input(hydrostatic_curve);
            hydrostatic_target = curves::read_reference_csv(hydrostatic_curve);
            if (hydrostatic_target->eps_v.empty() || hydrostatic_target->p.empty())
                throw InputError(hydrostatic_curve + ": a hydrostatic curve needs eps_v and p "
                                                     "columns");
        }
        dem::Scene scene = sf.scene;
        auto& material = scene.parameters.pair[dem::model::mortar_mortar];
        auto say = [&](const std::string& l) { run.info(l); };
        std::vector<std::string> calibrated, achieved;
        r["spheres"] = packing.size();

        std::optional<calibrate::ElasticCalibration> elastic;
        if (have_elastic) {
            calibrate::ElasticTargets targets;
            targets.young_modulus = young;
            targets.poisson_ratio = poisson;
            targets.young_tolerance = young_tolerance;
            targets.poisson_tolerance = poisson_tolerance;
            targets.run_steps = run_steps;
            targets.max_runs = max_runs;
            elastic = calibrate::calibrate_elastic(scene, packing, targets, say);
            const auto& c = *elastic;
            material.micro_young_modulus = c.result.micro_young_modulus;
            material.shear_normal_stiffness_ratio = c.result.shear_normal_stiffness_ratio;
            calibrated.insert(calibrated.end(),
                              {"micro_young_modulus", "shear_normal_stiffness_ratio"});
            achieved.push_back(fmt::format("E {} Pa ({:+.2f} %), nu {:.4f} ({:+.4f})",
                                           c.young_modulus, 100 * (c.young_modulus / young - 1),
                                           c.poisson_ratio, c.poisson_ratio - poisson));
            r["elastic"] = calibrate::report(targets, c);
            run.info(fmt::format("E_micro {:.6g} GPa, K_S/K_N {:.5f} in {} runs and {} static "
                                 "solves ({:.1f} s): E {:.5g} GPa, nu {:.4f}",
                                 c.result.micro_young_modulus / 1e9,
                                 c.result.shear_normal_stiffness_ratio, c.runs, c.static_solves,
                                 c.wall_time_s, c.young_modulus / 1e9, c.poisson_ratio));
        }
        if (hydrostatic_target) {
            calibrate::CompactionTargets targets;
            const auto& h = *hydrostatic_target;
            const auto top =
                static_cast<std::size_t>(std::max_element(h.p.begin(), h.p.end()) - h.p.begin());
            targets.volumetric_strain.assign(h.eps_v.begin(), h.eps_v.begin() + top + 1);
            targets.mean_stress.assign(h.p.begin(), h.p.begin() + top + 1);
            targets.tolerance = compaction_tolerance;
            targets.max_runs = compaction_runs;
            targets.ramp_steps = hydrostatic_steps;
            const auto c = calibrate::calibrate_compaction(scene, packing, targets, say);
            warn_of_guards(calibrate::guards_warning("the compaction branch", c.evaluations,
                                                     "--hydrostatic-steps"));
            material.compaction_onset_strain = c.result.compaction_onset_strain;
            material.compaction_stiffness_ratio = c.result.compaction_stiffness_ratio;
            material.consolidation_strain = c.result.consolidation_strain;
            material.consolidation_stiffness_ratio = c.result.consolidation_stiffness_ratio;
            calibrated.insert(calibrated.end(),
                              {"compaction_onset_strain", "compaction_stiffness_ratio",
                               "consolidation_strain", "consolidation_stiffness_ratio"});
            const auto err = calibrate::compaction_feature_errors(c.target, c.achieved);
            achieved.push_back(fmt::format(
                "hydrostatic onset {} Pa ({:+.2f} %), compaction slope {} Pa ({:+.2f} %), "
                "consolidation strain {} ({:+.2f} %), consolidated slope {} Pa ({:+.2f} %), "
                "curve strain error {:.3g} % of the largest",
                c.achieved.onset_pressure, 100 * err[0], c.achieved.compaction_modulus,
                100 * err[1], c.achieved.consolidation_strain, 100 * err[2],
                c.achieved.consolidated_modulus, 100 * err[3], 100 * c.curve_strain_error));
            r["compaction"] = calibrate::report(targets, c);
            r["compaction"]["target_curve"] = hydrostatic_curve;
            run.info(fmt::format(
                "eps_el {:.5g}, K_N2/K_N {:.4g}, eps_cons {:.5g}, K_N3/K_N {:.4g} in {} runs "
                "({:.1f} s): curve within {:.2f} % of the largest strain; bulk modulus {:.4g} GPa "
                "against the target's {:.4g} (set by E and nu)",
                c.result.compaction_onset_strain, c.result.compaction_stiffness_ratio,
                c.result.consolidation_strain, c.result.consolidation_stiffness_ratio,
                c.evaluations.size(), c.wall_time_s, 100 * c.curve_strain_error,
                c.achieved.bulk_modulus / 1e9, c.target.bulk_modulus / 1e9));
            if (const auto note = calibrate::consolidation_below_elastic(c); !note.empty())
                run.warn(note);
        }
        // Step 2 runs with the start's friction angles, and φ_i moves σ_c (links fail in
        // shear under uniaxial compression: the R30A7 mortar's σ_c fell 3.4 % when step 4
        // took φ_i from 30° to 7.5°): after step 4 a pair of runs checks the strengths, and
        // the two steps alternate until they still hold.
        std::optional<calibrate::StrengthCalibration> strength;
        std::optional<calibrate::FrictionCalibration> friction;
        calibrate::StrengthTargets strength_targets;
        strength_targets.compressive_strength = compressive;
        strength_targets.tensile_strength = tensile;
        strength_targets.tolerance = strength_tolerance;
        strength_targets.steps_per_strain = steps_per_strain;
        strength_targets.priority = calibrate::strength_priority_from_name(strength_priority);
        const auto friction_step_targets = friction_targets(dem::model::mortar_mortar);
        const bool both_angles = std::any_of(
            friction_step_targets.tests.begin(), friction_step_targets.tests.end(), [&](auto& t) {
                return t.confining_pressure != friction_step_targets.tests[0].confining_pressure;
            });
        const double specimen_young =
            !have_strength ? 0
            : elastic      ? elastic->young_modulus
                           : calibrate::static_elastic_constants(scene, packing).young_modulus;
        const auto find_strengths = [&] {
            strength = calibrate::calibrate_strength(scene, packing, specimen_young,
                                                     strength_targets, say);
            warn_of_guards(calibrate::guards_warning("the strengths", strength->evaluations,
                                                     "--strength-steps-per-strain"));
            material.tensile_strength = strength->tensile_link_strength;
            material.cohesion = strength->cohesion;
            run.info(fmt::format("T {:.5g} MPa, C0 {:.5g} MPa in {} pairs of runs ({:.1f} s): "
                                 "sigma_c {:.4g} MPa, sigma_t {:.4g} MPa",
                                 strength->tensile_link_strength / 1e6, strength->cohesion / 1e6,
                                 strength->evaluations.size(), strength->wall_time_s,
                                 strength->compressive_strength / 1e6,
                                 strength->tensile_strength / 1e6));
        };
        const auto find_angles = [&] {
            friction = calibrate::calibrate_friction(scene, packing, friction_step_targets, say);
            warn_of_guards(calibrate::guards_warning("the friction angles", friction->evaluations,
                                                     "--triaxial-steps-per-strain"));
            material.link_friction_angle = friction->link_friction_angle;
            if (both_angles)
                material.contact_friction_angle = friction->contact_friction_angle;
            run.info(fmt::format("phi_i {:.3f} deg, phi_c {:.3f} deg in {} triaxial runs "
                                 "({:.1f} s)",
                                 radians_to_degrees(friction->link_friction_angle),
                                 radians_to_degrees(friction->contact_friction_angle),
                                 friction->evaluations.size(), friction->wall_time_s));
        };
        int strength_pairs = 0, triaxial_runs = 0;
        if (have_strength) {
            find_strengths();
            strength_pairs += static_cast<int>(strength->evaluations.size());
        }
        constexpr int rounds = 3;
        for (int round = 1; !triaxial_targets.empty(); ++round) {
            find_angles();
            triaxial_runs += static_cast<int>(friction->evaluations.size());
            if (!have_strength)
                break;
            const auto check = calibrate::measure_strengths(
                scene, packing, specimen_young, strength_targets,
                strength->tensile_left_over ? strength->tensile_strength : tensile);
            ++strength_pairs;
            run.info(fmt::format("the strengths at these angles: sigma_c {:.4g} MPa ({:+.2f} %), "
                                 "sigma_t {:.4g} MPa ({:+.2f} %), {:.1f} s",
                                 check.compressive_strength / 1e6,
                                 100 * (check.compressive_strength / compressive - 1),
                                 check.tensile_strength / 1e6,
                                 100 * (check.tensile_strength / tensile - 1), check.wall_time_s));
            if (calibrate::strengths_hold(check, strength_targets, strength->tensile_left_over)) {
                strength->compressive_strength = check.compressive_strength;
                strength->tensile_strength = check.tensile_strength;
                strength->evaluations.push_back(check);
                break;
            }
            find_strengths();
            strength_pairs += static_cast<int>(strength->evaluations.size());
            if (round == rounds) {
                run.warn(fmt::format("the strengths moved after the friction angles in each of "
                                     "{} rounds: the triaxial limits were matched with the "
                                     "strengths before the last",
                                     rounds));
                break;
            }
        }
        if (strength) {
            const auto& c = *strength;
            calibrated.insert(calibrated.end(), {"tensile_strength", "cohesion"});
            achieved.push_back(fmt::format(
                "sigma_c {} Pa ({:+.2f} %), sigma_t {} Pa ({:+.2f} %)", c.compressive_strength,
                100 * (c.compressive_strength / compressive - 1), c.tensile_strength,
                100 * (c.tensile_strength / tensile - 1)));
            r["strength"] = calibrate::report(strength_targets, c);
            r["strength"]["run_pairs_in_all_rounds"] = strength_pairs;
            if (c.tensile_left_over)
                run.warn(fmt::format(
                    "sigma_c/sigma_t = {:.3g} is beyond the {:.3g} to {:.3g} this packing gives: "
                    "sigma_c is matched and sigma_t is left over at {:.4g} MPa ({:+.1f} %), C0/T "
                    "kept at the scene's (strength priority compressive, as the paper's rock)",
                    compressive / tensile, c.reachable_ratio_low, c.reachable_ratio_high,
                    c.tensile_strength / 1e6, 100 * (c.tensile_strength / tensile - 1)));
        }
        if (friction) {
            const auto& c = *friction;
            calibrated.push_back("link_friction_angle");
            if (both_angles)
                calibrated.push_back("contact_friction_angle");
            r["friction"] = calibrate::report(friction_step_targets, c);
            r["friction"]["runs_in_all_rounds"] = triaxial_runs;
            for (std::size_t i = 0; i < friction_step_targets.tests.size(); ++i) {
                const auto& t = friction_step_targets.tests[i];
                const double q = c.limit_deviators[i];
                achieved.push_back(fmt::format("q_lim {} Pa at {} Pa confinement ({:+.2f} %)", q,
                                               t.confining_pressure,
                                               100 * (q / t.limit_deviator - 1)));
            }
        }

        // The links the calibration ran on: λ_coh as the scene gives it, or as "auto" found it.
        const auto links = dem::prepare(scene, packing).links;
        std::string header = fmt::format(
            "# Micro-parameters found by calibrate (docs/calibration.md) on {} spheres, for\n"
            "# cohesive_radius_factor = {} ({:.2f} links per sphere): use them with that factor.\n"
            "# Calibrated: {}; the others are the scene's.\n",
            packing.size(), links.cohesive_radius_factor, links.links_per_sphere,
            fmt::join(calibrated, ", "));
        header += targets_header;
        for (const auto& a : achieved)
            header += "# Measured: " + a + "\n";
        header += "# provenance: " + run.provenance().to_json_string() + "\n";
        {
            std::ofstream f(out.temp_path());
            f << dem::io::material_file_text(
                material, scene.parameters.density[static_cast<std::size_t>(Phase::mortar)],
                header);
            finish_output(f, out.temp_path());
        }
        out.commit();
        r["cohesive_radius_factor"] = links.cohesive_radius_factor;
        r["links_per_sphere"] = links.links_per_sphere;
        r["calibrated"] = calibrated;
    });
}
