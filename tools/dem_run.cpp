// SPDX-License-Identifier: GPL-3.0-or-later
// dem-run: the discrete model of the paper on a sphere packing, under the loading a scene file
// describes; writes the history (HDF5) and, when asked, ParaView snapshots.
#include "cli/atomic_output.hpp"
#include "cli/option_checks.hpp"
#include "cli/tool.hpp"
#include "core/error.hpp"
#include "dem/io/checkpoint.hpp"
#include "dem/io/result_file.hpp"
#include "dem/io/scene_file.hpp"
#include "dem/io/scene_keys.hpp"
#include "dem/io/snapshots.hpp"
#include "dem/simulation.hpp"
#include "packing/packing.hpp"
#include "provenance/provenance.hpp"

#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <omp.h>

using namespace tomodem;

int main(int argc, char** argv) {
    cli::Tool tool(
        "dem-run",
        "Run the discrete model (cohesive links and contacts, paper §3) on a sphere "
        "packing under the loading of a TOML scene file (uniaxial compression or "
        "tension, hydrostatic, triaxial, or a path of stages), and write its history to "
        "HDF5, with an XDMF description beside it (RESULT.xmf) that ParaView opens. "
        "Stresses and strains in the result are tension positive, SI units. See docs/scene.md for "
        "the scene keys and docs/formats.md for the result layout. SIGINT, SIGTERM or "
        "SIGHUP stops the run at the end of the current step and writes the partial "
        "history (status = interrupted), and the checkpoint when --checkpoint is given; a "
        "second one ends it at once, leaving no output. A run resumed from a checkpoint "
        "(--resume, with the same scene, packing and thread count) ends with the same history "
        "and final state, bit for bit, as the run never stopped; its result holds the whole "
        "history, and its snapshots those of the run never stopped.");
    // From the start, so a signal during setup still ends the run after its first step.
    cli::defer_first_signal();
    std::string scene_path, output, packing_override, snapshots, checkpoint_path, resume_path,
        start_from;
    std::int64_t checkpoint_every = 0;
    double checkpoint_minutes = 0;
    int threads = -1;
    bool scene_keys = false;
    std::int64_t max_steps = -1;
    bool force = false;
    auto& app = tool.app();
    auto* scene_opt = app.add_option("scene", scene_path, "Scene file (TOML)");
    auto* output_opt = app.add_option("-o,--output", output, "Result file to write (.h5)");
    app.add_flag("--scene-keys", scene_keys,
                 "Print every scene key with its unit, default, range and meaning (the tables of "
                 "docs/scene.md) and exit");
    app.add_option("--packing", packing_override,
                   "Sphere packing (.h5), instead of the scene's packing.file");
    app.add_option("--snapshots", snapshots,
                   "ParaView collection (.pvd) for the snapshots of output.snapshot_strains and "
                   "output.snapshot_interval; the "
                   ".vtp files go in a directory beside it (default: beside the result)");
    app.add_option("--threads", threads, "OpenMP threads (default: numerics.threads, else all)")
        ->check(cli::non_negative());
    app.add_option("--max-steps", max_steps, "Stop after this many steps (overrides the scene)")
        ->check(cli::positive());
    app.add_option("--checkpoint", checkpoint_path,
                   "Checkpoint file (.h5) to write the run's complete state to, replaced at each "
                   "--checkpoint-every or --checkpoint-minutes and at SIGINT, SIGTERM or SIGHUP "
                   "(only then if neither is given); docs/formats.md \"DEM checkpoint\"");
    app.add_option("--checkpoint-every", checkpoint_every,
                   "Write the checkpoint every this many steps")
        ->check(cli::positive());
    app.add_option("--checkpoint-minutes", checkpoint_minutes,
                   "Write the checkpoint when this many minutes of wall time have passed since "
                   "the last (or the start)")
        ->check(cli::positive());
    app.add_option("--resume", resume_path,
                   "Continue the run saved in this checkpoint (written by --checkpoint for the "
                   "same scene and packing, on any number of threads; refused otherwise); it may "
                   "be the --checkpoint file itself, which the run then goes on replacing");
    app.add_option("--start-from", start_from,
                   "Start from the final state of this result (a run on the same packing with "
                   "the same walls or platens, e.g. a hydrostatic test before a triaxial one): "
                   "its spheres, interactions, walls, time and energies; the first stage starts "
                   "from the stresses the walls feel");
    tool.add_force_flag(force);

    const int status = tool.run(argc, argv, [&](cli::Run& run) {
        if (scene_keys) {
            std::fputs(dem::io::scene_keys_markdown().c_str(), stdout);
            return;
        }
        if (scene_opt->count() == 0 || output_opt->count() == 0)
            throw InputError("a scene file and -o RESULT are required (or --scene-keys)");
        run.add_input(scene_path);
        auto sf = dem::io::read_scene(scene_path);
        auto& scene = sf.scene;
        std::filesystem::path packing_path =
            packing_override.empty() ? sf.packing_path : std::filesystem::path(packing_override);
        if (packing_path.empty())
            throw InputError(scene_path + ": missing key 'packing.file' (or give --packing)");
        if (max_steps >= 0)
            scene.loading.max_steps = max_steps;
        if ((checkpoint_every > 0 || checkpoint_minutes > 0) && checkpoint_path.empty())
            throw InputError("--checkpoint-every and --checkpoint-minutes need --checkpoint FILE");
        const auto packing = packing::read_packing(packing_path);
        run.add_input(packing_path.string());
        if (packing::has_phase(packing, Phase::aggregate) && !sf.has_aggregate_material)
            throw InputError(fmt::format("{}: the packing '{}' has aggregate spheres but the scene "
                                         "has no [materials.aggregate] table",
                                         scene_path, packing_path.string()));

        const bool want_snapshots = !scene.output.snapshot_strains.empty() ||
                                    scene.output.snapshot_interval > 0 ||
                                    scene.output.snapshot_at_end;
        if (!resume_path.empty() && !start_from.empty())
            throw InputError("--resume continues a run, --start-from starts one: give one");
        // A job restarted by its launcher resumes from the checkpoint it goes on writing: the
        // file is read whole before the first checkpoint replaces it.
        if (!resume_path.empty() && !checkpoint_path.empty() &&
            cli::same_path(resume_path, checkpoint_path))
            run.add_input_it_replaces(resume_path);
        else if (!resume_path.empty())
            run.add_input(resume_path);
        if (!start_from.empty())
            run.add_input(start_from);

        // Every output path is checked before the run starts.
        cli::AtomicOutput result_out(output);
        dem::io::require_xdmf_nameable(output);
        // ParaView's description of the result, beside it (it names the result by file name).
        cli::AtomicOutput xmf_out(std::filesystem::path(output).replace_extension(".xmf"));
        std::optional<cli::AtomicOutput> pvd_out, vtp_dir, checkpoint_out;
        if (!checkpoint_path.empty())
            checkpoint_out.emplace(checkpoint_path);
        std::string vtp_name;
        if (want_snapshots) {
            std::filesystem::path pvd =
                snapshots.empty() ? std::filesystem::path(output).replace_extension(".pvd")
                                  : std::filesystem::path(snapshots);
            pvd_out.emplace(pvd);
            vtp_name = pvd.stem().string() + "_vtp";
            vtp_dir.emplace(pvd.parent_path() / vtp_name, true, force);
        } else if (!snapshots.empty()) {
            run.warn("--snapshots given but the scene asks for no snapshots "
                     "(output.snapshot_strains, output.snapshot_interval, "
                     "output.snapshot_at_end)");
        }

        const int n_threads = threads >= 0 ? threads : scene.numerics.threads;
        if (n_threads > 0)
            omp_set_num_threads(n_threads);

        auto sim = dem::prepare(scene, packing);
        const auto& links = sim.links;
        run.info(fmt::format(
            "{} spheres, {} cohesive links ({:.2f} links per sphere, {:.2f} per interior "
            "sphere, cohesive radius factor {:.4f}{})",
            packing.size(), links.pairs.size(), links.links_per_sphere,
            links.interior_links_per_sphere, links.cohesive_radius_factor,
            scene.cohesive_radius_factor ? "" : ", auto"));
        const auto& cell = sim.protocol->cell();
        if (cell.gauges_cover_whole_specimen())
            run.warn(fmt::format("the specimen's middle holds fewer than {} spheres: the strain "
                                 "gauges cover all {} free spheres",
                                 dem::loading::Cell::min_gauge_spheres, cell.gauge_count()));
        else
            run.info(fmt::format("strain gauges on the {} spheres of the specimen's middle",
                                 cell.gauge_count()));
        sim.engine->prepare();
        const double dt0 = sim.engine->time_step();
        run.info(fmt::format("time step {:.4g} s (critical {:.4g} s), {} thread(s)", dt0,
                             sim.engine->critical_time_step(), omp_get_max_threads()));
        if (scene.numerics.density_scaling)
            run.info(fmt::format(
                "density scaling: {} spheres heavier, the specimen's mass {:+.1f} %",
                sim.engine->inertia_scaled_spheres(), 100 * sim.engine->mass_increase()));

        const std::string prov = run.provenance().to_json_string();
        std::optional<dem::io::SnapshotWriter> snap;
        if (want_snapshots)
            snap.emplace(vtp_dir->temp_path(), vtp_name, prov);

        const dem::io::CheckpointIdentity identity{sf.text, provenance::sha256_file(packing_path)};
        std::vector<dem::loading::HistoryRecord> history;
        if (!start_from.empty()) {
            dem::io::read_final_state(start_from, *sim.engine);
            sim.protocol->start_from_current_state();
            run.info(fmt::format("starting from the final state of {} (step {})", start_from,
                                 sim.engine->steps()));
        }
        if (!resume_path.empty()) {
            history = dem::io::read_checkpoint(resume_path, identity, *sim.protocol,
                                               snap ? &*snap : nullptr);
            run.info(fmt::format("resumed from {} at step {}", resume_path, sim.engine->steps()));
        }
        std::unique_ptr<cli::Progress> progress;
        std::string progress_phase;
        dem::loading::RunCallbacks cb;
        cb.history = [&](const dem::loading::HistoryRecord& r) { history.push_back(r); };
        cb.snapshot = [&](const dem::engine::Engine& e, const dem::loading::HistoryRecord& r) {
            // The volume the history's internal stress is averaged over.
            const auto l = cell.lengths(nullptr);
            snap->write(e, *sim.model, r, l[0] * l[1] * l[2]);
        };
        cb.progress = [&](const std::string& phase, double fraction, const std::string& detail) {
            if (phase != progress_phase) {
                if (progress)
                    progress->finish();
                progress =
                    std::make_unique<cli::Progress>(run.tool() + ": " + phase, 10000, !run.quiet());
                progress_phase = phase;
            }
            progress->update(static_cast<std::uint64_t>(10000 * fraction), detail);
        };
        cb.interrupted = [] { return cli::stop_signal() != 0; };
        using clock = std::chrono::steady_clock;
        auto last_checkpoint = clock::now();
        std::int64_t checkpoints = 0;
        double checkpoint_seconds = 0;
        cb.checkpoint = [&](bool interrupted) {
            if (!checkpoint_out)
                return;
            const auto now = clock::now();
            const bool due =
                interrupted ||
                (checkpoint_every > 0 && sim.engine->steps() % checkpoint_every == 0) ||
                (checkpoint_minutes > 0 &&
                 std::chrono::duration<double>(now - last_checkpoint).count() >=
                     60 * checkpoint_minutes);
            if (!due)
                return;
            dem::io::write_checkpoint(checkpoint_out->temp_path(), prov, identity, *sim.protocol,
                                      history, snap ? &*snap : nullptr);
            checkpoint_out->commit();
            // The next checkpoint replaces this one through a temporary of its own.
            checkpoint_out.reset();
            checkpoint_out.emplace(checkpoint_path);
            last_checkpoint = clock::now();
            checkpoint_seconds += std::chrono::duration<double>(last_checkpoint - now).count();
            ++checkpoints;
        };

        const auto t0 = std::chrono::steady_clock::now();
        const auto summary = sim.protocol->run(scene.output, cb);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (progress)
            progress->finish();

        dem::io::ResultMetadata meta;
        meta.provenance_json = prov;
        meta.scene_text = sf.text;
        meta.loading = scene.loading.type;
        meta.confining_pressure =
            scene.loading.type == dem::loading::LoadingType::triaxial ||
                    scene.loading.type == dem::loading::LoadingType::hydrostatic
                ? scene.loading.confining_pressure
                : 0.0;
        meta.strain_rate = scene.loading.axial_strain_rate; // 0 where the stages set theirs
        for (const auto& stage : dem::loading::stages_of(scene.loading))
            meta.stage_names.push_back(std::string(dem::loading::stage_kind_name(stage.kind)) +
                                       (stage.unload ? " (unload)" : ""));
        meta.stage_ends = summary.stage_ends;
        meta.status = summary.status;
        meta.stop_reason = summary.stop_reason;
        meta.numbers = {{"sphere_count", static_cast<double>(packing.size())},
                        {"cohesive_radius_factor", links.cohesive_radius_factor},
                        {"links_per_sphere", links.links_per_sphere},
                        {"solid_fraction", sim.specimen.solid_fraction},
                        {"gauge_spheres", static_cast<double>(cell.gauge_count())},
                        {"initial_time_step", dt0},
                        {"density_scaling_mass_increase", sim.engine->mass_increase()}};
        meta.numbers.merge(dem::loading::guard_figures(summary.guards));
        const auto* spheres = snap ? &snap->spheres() : nullptr;
        dem::io::write_result(result_out.temp_path(), meta, history, spheres, sim.engine.get());
        dem::io::write_result_xdmf(xmf_out.temp_path(),
                                   std::filesystem::path(output).filename().string(),
                                   history.size(), spheres, prov);
        if (snap) {
            snap->write_collection(pvd_out->temp_path());
            vtp_dir->commit();
            pvd_out->commit();
        }
        result_out.commit();
        xmf_out.commit();

        const auto& last = summary.last;
        const double updates = static_cast<double>(summary.steps) *
                               static_cast<double>(sim.engine->model().list().size());
        auto& r = run.report();
        r["status"] = dem::loading::status_name(summary.status);
        r["stop_reason"] = summary.stop_reason;
        r["spheres"] = packing.size();
        r["cohesive_links"] = links.pairs.size();
        r["links_per_sphere"] = links.links_per_sphere;
        r["interior_links_per_sphere"] = links.interior_links_per_sphere;
        r["interior_spheres"] = links.interior_spheres;
        r["cohesive_radius_factor"] = links.cohesive_radius_factor;
        r["cohesive_radius_factor_auto"] = !scene.cohesive_radius_factor.has_value();
        r["solid_fraction"] = sim.specimen.solid_fraction;
        r["gauge_spheres"] = cell.gauge_count();
        r["steps"] = summary.steps;
        r["simulated_time_s"] = summary.time;
        r["initial_time_step_s"] = dt0;
        r["density_scaling_mass_increase"] = sim.engine->mass_increase();
        r["density_scaled_spheres"] = sim.engine->inertia_scaled_spheres();
        r["ejected_spheres"] = sim.engine->ejected_spheres();
        if (sim.engine->ejected_spheres() > 0) {
            r["ejected_kinetic_energy_J"] = sim.engine->ejected_kinetic_energy();
            r["ejected_max_speed_m_s"] = sim.engine->ejected_max_speed();
            run.warn(fmt::format(
                "{} sphere(s) were thrown out of the specimen, at up to {:.3g} m/s (fragments of "
                "a brittle failure): parked where they left, their kinetic energy ({:.3g} J, "
                "{:.2g} % of the boundary work) counted with the damping",
                sim.engine->ejected_spheres(), sim.engine->ejected_max_speed(),
                sim.engine->ejected_kinetic_energy(),
                100 * sim.engine->ejected_kinetic_energy() /
                    std::max(summary.last.boundary_work, 1e-300)));
        }
        r["wall_time_s"] = seconds;
        r["interaction_updates_per_s"] = seconds > 0 ? updates / seconds : 0.0;
        r["peak_stress_Pa"] = summary.peak_stress;
        r["axial_strain_at_peak"] = summary.strain_at_peak;
        r["links_broken_tension"] = last.links_broken_tension;
        r["links_broken_shear"] = last.links_broken_shear;
        r["contacts"] = last.contacts;
        const double dissipated = last.damping + last.friction + last.fracture + last.compaction;
        r["energy_J"] = {{"boundary_work", last.boundary_work},
                         {"elastic", last.elastic},
                         {"kinetic", last.kinetic},
                         {"damping", last.damping},
                         {"friction", last.friction},
                         {"fracture", last.fracture},
                         {"compaction", last.compaction}};
        r["energy_balance_error_relative"] =
            last.boundary_work != 0
                ? (last.boundary_work - last.elastic - last.kinetic - dissipated) /
                      last.boundary_work
                : 0.0;
        r["snapshots"] = snap ? snap->count() : 0;
        r["checkpoints"] = checkpoints;
        r["checkpoint_write_time_s"] = checkpoint_seconds;
        r["guards"] = dem::loading::guard_figures(summary.guards);
        for (const auto& w : dem::loading::guard_warnings(summary.guards))
            run.warn(w);
        if (summary.status == dem::loading::RunStatus::interrupted)
            run.warn(fmt::format("interrupted at step {}: the partial history is in {} "
                                 "(status = interrupted){}",
                                 summary.steps, output,
                                 checkpoint_path.empty()
                                     ? ""
                                     : "; dem-run --resume " + checkpoint_path + " continues it"));
        run.info(fmt::format("{} after {} steps ({}): peak {:.3f} MPa, {} links broken in tension, "
                             "{} in shear; wrote {}",
                             summary.stop_reason, summary.steps, cli::format_duration(seconds),
                             1e-6 * summary.peak_stress, last.links_broken_tension,
                             last.links_broken_shear, output));
    });
    if (cli::stop_signal() != 0 && status == cli::exit_ok) {
        // Partial results are written: now die of the signal, as the caller expects.
        std::signal(cli::stop_signal(), SIG_DFL);
        std::raise(cli::stop_signal());
    }
    return status;
}
