// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/elastic.hpp"

#include "calibrate/measure.hpp"
#include "core/error.hpp"
#include "dem/simulation.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::calibrate {

using dem::model::InteractionMaterial;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The packing's link network, solved statically for any K_S/K_N: the links and the gauges
/// are prepared once, the springs scaled per evaluation.
class StaticNetwork {
public:
    StaticNetwork(dem::Scene scene, const packing::Packing& packing, const ElasticMicro& micro)
        : micro_young_(micro.micro_young_modulus) {
        scene.loading.type = dem::loading::LoadingType::uniaxial_compression;
        scene.loading.platens = dem::loading::Platens::clamped;
        sim_ = dem::prepare(scene, packing);
        network_ = dem::model::linear_network(sim_.engine->particles(), *sim_.model);
    }

    /// E per unit E_micro (dimensionless) and ν at shear ratio `r`.
    dem::ElasticConstants at(double r) {
        for (std::size_t k = 0; k < network_.kn.size(); ++k)
            network_.ks[k] = r * network_.kn[k];
        auto c = dem::static_uniaxial_response(sim_, network_);
        c.young_modulus /= micro_young_;
        ++solves;
        return c;
    }

    const dem::model::CohesiveLinks& links() const { return sim_.links; }
    std::size_t solves = 0;

private:
    double micro_young_;
    dem::Simulation sim_;
    dem::model::LinearNetwork network_;
};

/// The shear ratio at which the static network's ν is `poisson`, within [0, largest_shear_ratio]
/// whose ends give ν_max and ν_min.
double shear_ratio_for(StaticNetwork& network, double poisson, double nu_max, double nu_min) {
    if (poisson >= nu_max)
        return 0;
    if (poisson <= nu_min)
        return largest_shear_ratio;
    auto f = [&](double r) { return network.at(r).poisson_ratio - poisson; };
    std::uintmax_t iterations = 40;
    const auto [a, b] = boost::math::tools::toms748_solve(
        f, 0.0, largest_shear_ratio, nu_max - poisson, nu_min - poisson,
        [](double lo, double hi) { return hi - lo < 1e-7; }, iterations);
    return 0.5 * (a + b);
}

} // namespace

dem::ElasticConstants static_elastic_constants(const dem::Scene& scene,
                                               const packing::Packing& packing) {
    const auto& m = scene.parameters.pair[dem::model::mortar_mortar];
    const ElasticMicro micro{m.micro_young_modulus, m.shear_normal_stiffness_ratio};
    StaticNetwork network(homogeneous(scene, elastic_material(m, micro)), packing, micro);
    auto c = network.at(micro.shear_normal_stiffness_ratio);
    c.young_modulus *= micro.micro_young_modulus;
    return c;
}

InteractionMaterial elastic_material(InteractionMaterial m, const ElasticMicro& micro) {
    m.micro_young_modulus = micro.micro_young_modulus;
    m.shear_normal_stiffness_ratio = micro.shear_normal_stiffness_ratio;
    m.tensile_strength = INFINITY;
    m.cohesion = INFINITY;
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    m.compaction_stiffness_ratio = 1;
    m.consolidation_stiffness_ratio = 1;
    return m;
}

ElasticCalibration calibrate_elastic(const dem::Scene& scene, const packing::Packing& packing,
                                     const ElasticTargets& targets,
                                     const std::function<void(const std::string&)>& log) {
    const auto start = std::chrono::steady_clock::now();
    auto say = [&](const std::string& line) {
        if (log)
            log(line);
    };
    ElasticCalibration out;
    out.start = hentz_start(targets.young_modulus, targets.poisson_ratio);
    const InteractionMaterial base = scene.parameters.pair[dem::model::mortar_mortar];
    const dem::Scene elastic_scene = homogeneous(scene, elastic_material(base, out.start));

    StaticNetwork network(elastic_scene, packing, out.start);
    out.cohesive_radius_factor = network.links().cohesive_radius_factor;
    out.links_per_sphere = network.links().links_per_sphere;
    auto record_static = [&](double r, const dem::ElasticConstants& c,
                             std::chrono::steady_clock::time_point t) {
        out.evaluations.push_back({ElasticEvaluation::Kind::static_solve,
                                   {1.0, r},
                                   c.young_modulus,
                                   c.poisson_ratio,
                                   seconds_since(t)});
    };
    auto t0 = std::chrono::steady_clock::now();
    const auto ends = std::array{network.at(0), network.at(largest_shear_ratio)};
    record_static(0, ends[0], t0);
    record_static(largest_shear_ratio, ends[1], t0);
    out.largest_poisson_ratio = ends[0].poisson_ratio;
    out.smallest_poisson_ratio = ends[1].poisson_ratio;
    say(fmt::format("static network: nu {:.4f} at K_S/K_N = 0 down to {:.4f} at {}",
                    out.largest_poisson_ratio, out.smallest_poisson_ratio, largest_shear_ratio));
    // The runs' ν sits within a few 0.001 of the static one: a target beyond the static range by
    // more than the tolerance is out of the model's reach on this packing.
    if (targets.poisson_ratio > out.largest_poisson_ratio + targets.poisson_tolerance)
        throw InputError(fmt::format(
            "the target Poisson's ratio {} is above what cohesive links give on this packing: "
            "{:.4f} at most, with K_S/K_N = 0 (a denser packing or more links per sphere raise "
            "it)",
            targets.poisson_ratio, out.largest_poisson_ratio));
    if (targets.poisson_ratio < out.smallest_poisson_ratio - targets.poisson_tolerance)
        throw InputError(fmt::format("the target Poisson's ratio {} is below what this packing "
                                     "gives with K_S/K_N up to {}: {:.4f}",
                                     targets.poisson_ratio, largest_shear_ratio,
                                     out.smallest_poisson_ratio));

    double poisson_offset = 0, young_factor = 1; // run − static, run / static
    for (int run = 1; run <= targets.max_runs; ++run) {
        t0 = std::chrono::steady_clock::now();
        const double r = shear_ratio_for(network, targets.poisson_ratio - poisson_offset,
                                         out.largest_poisson_ratio, out.smallest_poisson_ratio);
        const auto stat = network.at(r);
        record_static(r, stat, t0);
        const ElasticMicro micro{targets.young_modulus / (young_factor * stat.young_modulus), r};
        say(fmt::format("static solve: K_S/K_N {:.5f}, E/E_micro {:.5f}, nu {:.4f} "
                        "({} solves so far)",
                        r, stat.young_modulus, stat.poisson_ratio, network.solves));

        dem::Scene s = homogeneous(scene, elastic_material(base, micro));
        s.loading.type = dem::loading::LoadingType::uniaxial_compression;
        s.loading.stop_axial_strain = targets.run_strain;
        s.loading.stop_post_peak_fraction.reset();
        curves::LimitStateOptions fit;
        // The first part of a ramp carries its inertial transient.
        fit.fit_range = {0.3, 1.0, false};
        const auto m = measure_uniaxial(s, packing, targets.run_steps, fit);
        if (!m.states.elastic)
            throw std::runtime_error("the elastic run gave too few samples for a fit");
        const double young = m.states.elastic->young_modulus_pa,
                     poisson = m.states.elastic->poisson_ratio;
        out.evaluations.push_back(
            {ElasticEvaluation::Kind::run, micro, young, poisson, m.wall_time_s});
        ++out.runs;
        out.result = micro;
        out.young_modulus = young;
        out.poisson_ratio = poisson;
        say(fmt::format("run {}: E_micro {:.5g} GPa, K_S/K_N {:.5f}: E {:.5g} GPa ({:+.2f} %), "
                        "nu {:.4f} ({:+.4f}), {:.1f} s",
                        run, micro.micro_young_modulus / 1e9, r, young / 1e9,
                        100 * (young / targets.young_modulus - 1), poisson,
                        poisson - targets.poisson_ratio, m.wall_time_s));
        if (std::abs(young / targets.young_modulus - 1) <= targets.young_tolerance &&
            std::abs(poisson - targets.poisson_ratio) <= targets.poisson_tolerance)
            break;
        if (run == targets.max_runs)
            throw std::runtime_error(fmt::format(
                "the elastic calibration did not match its targets in {} runs (last: E {:.4g} "
                "GPa, nu {:.4f})",
                targets.max_runs, young / 1e9, poisson));
        poisson_offset = poisson - stat.poisson_ratio;
        young_factor = young / (micro.micro_young_modulus * stat.young_modulus);
    }
    out.static_solves = network.solves;
    out.wall_time_s = seconds_since(start);
    return out;
}

} // namespace tomodem::calibrate
