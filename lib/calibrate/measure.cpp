// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/measure.hpp"

#include "core/error.hpp"
#include "curves/curve.hpp"
#include "dem/loading/limit_state_watch.hpp"
#include "dem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace tomodem::calibrate {

namespace {

curves::TestHistory to_test_history(const dem::Scene& scene, const dem::loading::RunSummary& run,
                                    const std::vector<dem::loading::HistoryRecord>& rows) {
    using dem::loading::LoadingType;
    curves::TestHistory h;
    h.source = "calibration run";
    h.loading =
        scene.loading.type == LoadingType::uniaxial_tension ? curves::Loading::uniaxial_tension
        : scene.loading.type == LoadingType::hydrostatic    ? curves::Loading::hydrostatic
        : scene.loading.type == LoadingType::triaxial       ? curves::Loading::triaxial
                                                            : curves::Loading::uniaxial_compression;
    if (scene.loading.type == LoadingType::triaxial)
        h.confining_pressure_pa = scene.loading.confining_pressure;
    h.axial_axis = scene.loading.axis;
    h.strain_rate_per_s = scene.loading.axial_strain_rate;
    h.interrupted = run.status == dem::loading::RunStatus::interrupted;
    h.status = dem::loading::status_name(run.status);
    h.stop_reason = run.stop_reason;
    h.strain_dataset = "gauges";
    for (const auto& r : rows)
        dem::loading::append_row(h, r);
    return h;
}

} // namespace

dem::Scene homogeneous(dem::Scene scene, const dem::model::InteractionMaterial& m) {
    for (auto& pair : scene.parameters.pair)
        pair = m;
    return scene;
}

namespace {

/// Runs `scene` with its loading rate set by `set_rate(scene, duration)` so that the loading
/// lasts `steps` of its first time step, samples its history `samples` times over them, and
/// analyses it.
template <class SetRate>
Measurement measure(dem::Scene scene, const packing::Packing& packing, std::int64_t steps,
                    const curves::LimitStateOptions& options, SetRate set_rate,
                    std::int64_t samples = 200) {
    const auto start = std::chrono::steady_clock::now();
    Measurement m;
    {
        auto probe = dem::prepare(scene, packing);
        probe.engine->prepare();
        m.time_step_s = probe.engine->time_step();
    }
    set_rate(scene, static_cast<double>(steps) * m.time_step_s);
    scene.output.history_interval = std::max<std::int64_t>(1, steps / samples);
    auto sim = dem::prepare(scene, packing);
    std::vector<dem::loading::HistoryRecord> rows;
    dem::loading::RunCallbacks callbacks;
    callbacks.history = [&](const dem::loading::HistoryRecord& r) { rows.push_back(r); };
    m.summary = sim.protocol->run(scene.output, callbacks);
    m.history = to_test_history(scene, m.summary, rows);
    m.states =
        curves::find_limit_states(m.history, curves::to_compression_positive(m.history), options);
    m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return m;
}

} // namespace

Measurement measure_uniaxial(dem::Scene scene, const packing::Packing& packing,
                             std::int64_t steps_to_stop, const curves::LimitStateOptions& options) {
    using dem::loading::LoadingType;
    if (scene.loading.type != LoadingType::uniaxial_compression &&
        scene.loading.type != LoadingType::uniaxial_tension)
        throw InputError("a calibration measures uniaxial loadings only");
    return measure(std::move(scene), packing, steps_to_stop, options,
                   [](dem::Scene& s, double duration) {
                       s.loading.axial_strain_rate = s.loading.stop_axial_strain / duration;
                   });
}

UniaxialPeak uniaxial_peak(dem::Scene s, const packing::Packing& packing,
                           dem::loading::LoadingType type, double stop_strain,
                           double steps_per_strain) {
    s.loading.type = type;
    if (type == dem::loading::LoadingType::uniaxial_tension)
        s.loading.platens = dem::loading::Platens::clamped;
    s.loading.stop_axial_strain = stop_strain;
    // Only the peak is wanted: a drop of 10 % ends the run (extract-curves needs 3 %).
    s.loading.stop_post_peak_fraction = 0.9;
    s.loading.post_peak_min_strain.reset();
    const auto steps = static_cast<std::int64_t>(std::ceil(steps_per_strain * stop_strain));
    const auto m = measure_uniaxial(s, packing, steps, curves::LimitStateOptions{});
    const bool peak = m.states.limit_kind == curves::LimitKind::peak;
    return {peak ? std::abs(m.states.limit.sigma_a) : m.summary.peak_stress, peak,
            m.summary.guards};
}

Measurement measure_hydrostatic(dem::Scene scene, const packing::Packing& packing,
                                std::int64_t steps_to_target,
                                const curves::LimitStateOptions& options) {
    if (scene.loading.type != dem::loading::LoadingType::hydrostatic)
        throw InputError("measure_hydrostatic needs a hydrostatic loading");
    return measure(std::move(scene), packing, steps_to_target, options,
                   [](dem::Scene& s, double duration) {
                       s.loading.pressure_rate = s.loading.confining_pressure / duration;
                   });
}

Measurement measure_triaxial(dem::Scene scene, const packing::Packing& packing,
                             std::int64_t ramp_steps, double steps_per_strain, double strain_cap,
                             const curves::LimitStateOptions& options) {
    if (scene.loading.type != dem::loading::LoadingType::triaxial)
        throw InputError("measure_triaxial needs a triaxial loading");
    scene.loading.stop_at_limit_state = true;
    scene.loading.stop_axial_strain = strain_cap;
    const auto axial_steps = static_cast<std::int64_t>(std::ceil(steps_per_strain * strain_cap));
    return measure(
        std::move(scene), packing, axial_steps, options,
        [&](dem::Scene& s, double duration) {
            s.loading.axial_strain_rate = strain_cap / duration;
            s.loading.pressure_rate =
                s.loading.confining_pressure /
                (duration * static_cast<double>(ramp_steps) / static_cast<double>(axial_steps));
        },
        1000);
}

dem::loading::RunGuards worst_guards(const dem::loading::RunGuards& a,
                                     const dem::loading::RunGuards& b) {
    dem::loading::RunGuards w;
    w.confinement_error = std::max(a.confinement_error, b.confinement_error);
    w.energy_balance_error = std::max(a.energy_balance_error, b.energy_balance_error);
    w.unbalanced_force_ratio = std::max(a.unbalanced_force_ratio, b.unbalanced_force_ratio);
    w.unbalanced_force_ratio_softening =
        std::max(a.unbalanced_force_ratio_softening, b.unbalanced_force_ratio_softening);
    return w;
}

std::optional<std::string> guards_warning(const std::string& step,
                                          const std::vector<dem::loading::RunGuards>& runs,
                                          const std::string& slower_option) {
    dem::loading::RunGuards worst;
    std::size_t broken = 0;
    for (const auto& g : runs) {
        broken += !dem::loading::guard_warnings(g).empty();
        worst = worst_guards(worst, g);
    }
    if (broken == 0)
        return std::nullopt;
    return fmt::format("{} of the {} runs of {} broke a numerical guard, so what they matched may "
                       "depend on the loading rate (slow them with {}); the worst: {}",
                       broken, runs.size(), step, slower_option,
                       fmt::join(dem::loading::guard_warnings(worst), "; "));
}

} // namespace tomodem::calibrate
