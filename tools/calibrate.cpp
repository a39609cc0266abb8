// calibrate: the paper's identification of the micro-parameters (§3.3) on a packing, automated.
// This version runs its first step: E_micro and K_S/K_N from target E and ν (lib/calibrate).
#include "calibrate/elastic.hpp"
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "dem/io/material_file.hpp"
#include "dem/io/scene_file.hpp"
#include "packing/packing.hpp"

#include <fmt/format.h>
#include <fstream>
#include <omp.h>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool(
        "calibrate",
        "Find the micro-parameters of one material (paper §3.3) so that a homogeneous specimen "
        "of the scene's packing has the target macroscopic properties, and write them as a "
        "material file: the body of a scene's [materials.mortar] or [materials.aggregate] table "
        "(docs/calibration.md). The scene gives the packing, the model (cohesive_radius_factor: "
        "the result holds for that λ_coh), the numerics, the platens and the gauges, and its "
        "[materials.mortar] the values that are not calibrated. Step run: E_micro and K_S/K_N "
        "from E and ν (a root search on the link network's exact static response, corrected by "
        "quasi-static uniaxial compression runs of elastic, unbreakable links). Targets the "
        "packing cannot give are refused with the range it gives (exit 2).");
    std::string scene_path, output, packing_override;
    double young = 0, poisson = 0, young_tolerance = 0.01, poisson_tolerance = 0.01;
    std::int64_t run_steps = 5000;
    int max_runs = 5, threads = -1;
    auto& app = tool.app();
    app.add_option("scene", scene_path, "Scene file (TOML) of the specimen")->required();
    app.add_option("-o,--output", output, "Material file to write (.toml)")->required();
    app.add_option("--young-modulus", young, "Target Young's modulus E, Pa")
        ->required()
        ->check(cli::positive());
    app.add_option("--poisson-ratio", poisson, "Target Poisson's ratio ν")
        ->required()
        ->check(cli::in_range(0, 0.5));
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

        calibrate::ElasticTargets targets;
        targets.young_modulus = young;
        targets.poisson_ratio = poisson;
        targets.young_tolerance = young_tolerance;
        targets.poisson_tolerance = poisson_tolerance;
        targets.run_steps = run_steps;
        targets.max_runs = max_runs;
        const auto c = calibrate::calibrate_elastic(sf.scene, packing, targets,
                                                    [&](const std::string& l) { run.info(l); });

        auto material = sf.scene.parameters.pair[dem::model::mortar_mortar];
        material.micro_young_modulus = c.result.micro_young_modulus;
        material.shear_normal_stiffness_ratio = c.result.shear_normal_stiffness_ratio;
        const std::string header = fmt::format(
            "# Micro-parameters found by calibrate (docs/calibration.md) on {} spheres, for\n"
            "# cohesive_radius_factor = {} ({:.2f} links per sphere): use them with that factor.\n"
            "# Targets E {} Pa, nu {}; measured by a quasi-static uniaxial compression: E {} Pa "
            "({:+.2f} %), nu {:.4f}.\n"
            "# Calibrated: micro_young_modulus, shear_normal_stiffness_ratio; the others are the "
            "scene's.\n"
            "# provenance: {}\n",
            packing.size(), c.cohesive_radius_factor, c.links_per_sphere, young, poisson,
            c.young_modulus, 100 * (c.young_modulus / young - 1), c.poisson_ratio,
            run.provenance().to_json_string());
        {
            std::ofstream f(out.temp_path());
            f << dem::io::material_file_text(
                material, sf.scene.parameters.density[static_cast<std::size_t>(Phase::mortar)],
                header);
            finish_output(f, out.temp_path());
        }
        out.commit();

        auto& r = run.report();
        r["spheres"] = packing.size();
        r["cohesive_radius_factor"] = c.cohesive_radius_factor;
        r["links_per_sphere"] = c.links_per_sphere;
        r["target_young_modulus_pa"] = young;
        r["target_poisson_ratio"] = poisson;
        r["start_micro_young_modulus_pa"] = c.start.micro_young_modulus;
        r["start_shear_normal_stiffness_ratio"] = c.start.shear_normal_stiffness_ratio;
        r["micro_young_modulus_pa"] = c.result.micro_young_modulus;
        r["shear_normal_stiffness_ratio"] = c.result.shear_normal_stiffness_ratio;
        r["young_modulus_pa"] = c.young_modulus;
        r["poisson_ratio"] = c.poisson_ratio;
        r["young_modulus_relative_error"] = c.young_modulus / young - 1;
        r["poisson_ratio_error"] = c.poisson_ratio - poisson;
        r["largest_poisson_ratio"] = c.largest_poisson_ratio;
        r["smallest_poisson_ratio"] = c.smallest_poisson_ratio;
        r["static_solves"] = c.static_solves;
        r["runs"] = c.runs;
        r["wall_time_s"] = c.wall_time_s;
        auto& evaluations = r["evaluations"] = nlohmann::json::array();
        for (const auto& e : c.evaluations)
            evaluations.push_back(
                {{"kind", e.kind == calibrate::ElasticEvaluation::Kind::run ? "run" : "static"},
                 {"micro_young_modulus_pa", e.micro.micro_young_modulus},
                 {"shear_normal_stiffness_ratio", e.micro.shear_normal_stiffness_ratio},
                 {e.kind == calibrate::ElasticEvaluation::Kind::run ? "young_modulus_pa"
                                                                    : "young_modulus_per_micro",
                  e.young_modulus},
                 {"poisson_ratio", e.poisson_ratio},
                 {"wall_time_s", e.wall_time_s}});
        run.info(fmt::format(
            "E_micro {:.6g} GPa, K_S/K_N {:.5f} in {} runs and {} static solves "
            "({:.1f} s): E {:.5g} GPa ({:+.2f} %), nu {:.4f} ({:+.4f})",
            c.result.micro_young_modulus / 1e9, c.result.shear_normal_stiffness_ratio, c.runs,
            c.static_solves, c.wall_time_s, c.young_modulus / 1e9,
            100 * (c.young_modulus / young - 1), c.poisson_ratio, c.poisson_ratio - poisson));
    });
}
