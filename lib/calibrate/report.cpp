// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/report.hpp"

#include "core/constants.hpp"

namespace tomodem::calibrate {

namespace {

nlohmann::json fit_json(const ThreeBranchFit& f) {
    return {{"bulk_modulus_pa", f.bulk_modulus},
            {"onset_strain", f.onset_strain},
            {"onset_pressure_pa", f.onset_pressure},
            {"compaction_modulus_pa", f.compaction_modulus},
            {"consolidation_strain", f.consolidation_strain},
            {"consolidation_pressure_pa", f.consolidation_pressure},
            {"consolidated_modulus_pa", f.consolidated_modulus},
            {"rms_misfit_pa", f.rms_misfit_pa}};
}

nlohmann::json micro_json(const CompactionParameters& m) {
    return {{"compaction_onset_strain", m.compaction_onset_strain},
            {"compaction_stiffness_ratio", m.compaction_stiffness_ratio},
            {"consolidation_strain", m.consolidation_strain},
            {"consolidation_stiffness_ratio", m.consolidation_stiffness_ratio}};
}

} // namespace

nlohmann::json report(const ElasticTargets& targets, const ElasticCalibration& c) {
    nlohmann::json e;
    e["target_young_modulus_pa"] = targets.young_modulus;
    e["target_poisson_ratio"] = targets.poisson_ratio;
    e["start_micro_young_modulus_pa"] = c.start.micro_young_modulus;
    e["start_shear_normal_stiffness_ratio"] = c.start.shear_normal_stiffness_ratio;
    e["micro_young_modulus_pa"] = c.result.micro_young_modulus;
    e["shear_normal_stiffness_ratio"] = c.result.shear_normal_stiffness_ratio;
    e["young_modulus_pa"] = c.young_modulus;
    e["poisson_ratio"] = c.poisson_ratio;
    e["young_modulus_relative_error"] = c.young_modulus / targets.young_modulus - 1;
    e["poisson_ratio_error"] = c.poisson_ratio - targets.poisson_ratio;
    e["largest_poisson_ratio"] = c.largest_poisson_ratio;
    e["smallest_poisson_ratio"] = c.smallest_poisson_ratio;
    e["static_solves"] = c.static_solves;
    e["runs"] = c.runs;
    e["wall_time_s"] = c.wall_time_s;
    auto& evaluations = e["evaluations"] = nlohmann::json::array();
    for (const auto& v : c.evaluations) {
        const bool is_run = v.kind == ElasticEvaluation::Kind::run;
        evaluations.push_back(
            {{"kind", is_run ? "run" : "static"},
             {"micro_young_modulus_pa", v.micro.micro_young_modulus},
             {"shear_normal_stiffness_ratio", v.micro.shear_normal_stiffness_ratio},
             {is_run ? "young_modulus_pa" : "young_modulus_per_micro", v.young_modulus},
             {"poisson_ratio", v.poisson_ratio},
             {"wall_time_s", v.wall_time_s}});
    }
    return e;
}

nlohmann::json report(const CompactionTargets& targets, const CompactionCalibration& c) {
    const auto err = compaction_feature_errors(c.target, c.achieved);
    nlohmann::json e;
    e["target_points"] = targets.mean_stress.size();
    e["target_fit"] = fit_json(c.target);
    e["fit"] = fit_json(c.achieved);
    e["start"] = micro_json(c.start);
    e["result"] = micro_json(c.result);
    e["feature_relative_errors"] = {{"onset_pressure", err[0]},
                                    {"compaction_modulus", err[1]},
                                    {"consolidation_strain", err[2]},
                                    {"consolidated_modulus", err[3]}};
    e["bulk_modulus_relative_error"] = c.achieved.bulk_modulus / c.target.bulk_modulus - 1;
    e["curve_strain_error"] = c.curve_strain_error;
    e["runs"] = c.evaluations.size();
    e["wall_time_s"] = c.wall_time_s;
    auto& evaluations = e["evaluations"] = nlohmann::json::array();
    for (const auto& v : c.evaluations)
        evaluations.push_back({{"micro", micro_json(v.micro)},
                               {"fit", fit_json(v.fit)},
                               {"curve_strain_error", v.curve_strain_error},
                               {"links_broken", v.links_broken},
                               {"guards", dem::loading::guard_figures(v.guards)},
                               {"wall_time_s", v.wall_time_s}});
    return e;
}

nlohmann::json report(const StrengthTargets& targets, const StrengthCalibration& c) {
    nlohmann::json e;
    e["target_compressive_strength_pa"] = targets.compressive_strength;
    e["target_tensile_strength_pa"] = targets.tensile_strength;
    e["tensile_link_strength_pa"] = c.tensile_link_strength;
    e["cohesion_pa"] = c.cohesion;
    e["compressive_strength_pa"] = c.compressive_strength;
    e["tensile_strength_pa"] = c.tensile_strength;
    e["compressive_strength_relative_error"] =
        c.compressive_strength / targets.compressive_strength - 1;
    e["tensile_strength_relative_error"] = c.tensile_strength / targets.tensile_strength - 1;
    e["priority"] = strength_priority_name(targets.priority);
    e["tensile_left_over"] = c.tensile_left_over;
    if (c.tensile_left_over)
        e["reachable_ratio"] = {c.reachable_ratio_low, c.reachable_ratio_high};
    e["run_pairs"] = c.evaluations.size();
    e["wall_time_s"] = c.wall_time_s;
    auto& evaluations = e["evaluations"] = nlohmann::json::array();
    for (const auto& v : c.evaluations)
        evaluations.push_back({{"tensile_link_strength_pa", v.tensile_link_strength},
                               {"cohesion_pa", v.cohesion},
                               {"compressive_strength_pa", v.compressive_strength},
                               {"compressive_peak_found", v.compressive_peak_found},
                               {"tensile_strength_pa", v.tensile_strength},
                               {"guards", dem::loading::guard_figures(v.guards)},
                               {"wall_time_s", v.wall_time_s}});
    return e;
}

nlohmann::json report(const FrictionTargets& targets, const FrictionCalibration& c) {
    nlohmann::json e;
    e["link_friction_angle_deg"] = radians_to_degrees(c.link_friction_angle);
    e["contact_friction_angle_deg"] = radians_to_degrees(c.contact_friction_angle);
    auto& tests = e["targets"] = nlohmann::json::array();
    for (std::size_t i = 0; i < targets.tests.size(); ++i) {
        const auto& t = targets.tests[i];
        const double q = c.limit_deviators[i];
        tests.push_back({{"confining_pressure_pa", t.confining_pressure},
                         {"target_limit_deviator_pa", t.limit_deviator},
                         {"limit_deviator_pa", q},
                         {"relative_error", q / t.limit_deviator - 1}});
    }
    e["runs"] = c.evaluations.size();
    e["wall_time_s"] = c.wall_time_s;
    auto& evaluations = e["evaluations"] = nlohmann::json::array();
    for (const auto& v : c.evaluations)
        evaluations.push_back(
            {{"link_friction_angle_deg", radians_to_degrees(v.link_friction_angle)},
             {"contact_friction_angle_deg", radians_to_degrees(v.contact_friction_angle)},
             {"confining_pressure_pa", v.confining_pressure},
             {"limit_deviator_pa", v.limit_deviator},
             {"limit_kind", v.limit_kind},
             {"limit_axial_strain", v.limit_axial_strain},
             {"guards", dem::loading::guard_figures(v.guards)},
             {"wall_time_s", v.wall_time_s}});
    return e;
}

nlohmann::json report(const InterfaceTargets& targets, const InterfaceCalibration& c) {
    nlohmann::json e;
    e["target_compressive_strength_pa"] = targets.compressive_strength;
    e["degradation_factor"] = c.degradation_factor;
    e["compressive_strength_pa"] = c.compressive_strength;
    e["compressive_strength_relative_error"] =
        c.compressive_strength / targets.compressive_strength - 1;
    e["runs"] = c.evaluations.size();
    e["wall_time_s"] = c.wall_time_s;
    auto& evaluations = e["evaluations"] = nlohmann::json::array();
    for (const auto& v : c.evaluations)
        evaluations.push_back({{"degradation_factor", v.degradation_factor},
                               {"compressive_strength_pa", v.compressive_strength},
                               {"peak_found", v.peak_found},
                               {"guards", dem::loading::guard_figures(v.guards)},
                               {"wall_time_s", v.wall_time_s}});
    return e;
}

} // namespace tomodem::calibrate
