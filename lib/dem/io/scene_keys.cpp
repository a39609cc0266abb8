// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/io/scene_keys.hpp"

#include "dem/model/material_keys.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace tomodem::dem::io {

namespace {

std::string shown(double x) {
    return std::isinf(x) ? (x > 0 ? "`inf`" : "`-inf`") : fmt::format("{:g}", x);
}
std::string shown(std::int64_t x) {
    return std::to_string(x);
}

const Bounds any{};
const Bounds whole_at_least_0 = Bounds::at_least(0);
const Bounds whole_at_least_1 = Bounds::at_least(1);

std::vector<SceneKey> make_keys() {
    using K = KeyKind;
    return {
        {"packing", "file", K::path, "path", "required unless `--packing`", any,
         "HDF5 packing (pack-spheres, tag-phases, import-packing), relative to the scene file"},

        {"model", "cohesive_radius_factor", K::number_or_auto, "–", "",
         Bounds::between(1, 3, false, false),
         "λ_coh of eq. 1, or `\"auto\"`: the λ_coh (at most 3) giving 12 links per sphere on "
         "average over all spheres (reported with the interior spheres' mean, and stored in the "
         "result; docs/model.md says why a calibration should give it)",
         [](const Scene&) { return std::string("`\"auto\"`"); }},
        {"model",
         "c1_reading",
         K::choice,
         "–",
         "",
         any,
         "the role of C1 (docs/model.md): `\"contact_cohesion\"` (contacts bounded by C1 S + F_N "
         "tan φ_c; C1 = 0 is the Tran et al. figure) or `\"bilinear_link\"` (links bounded by C0 "
         "S + F_N tan φ_i up to the crossing with C1 S + F_N tan φ_c, then by the latter; "
         "contacts without cohesion)",
         [](const Scene&) { return std::string("`\"contact_cohesion\"`"); },
         {"contact_cohesion", "bilinear_link"}},
        {"model",
         "sheared_link_reference",
         K::choice,
         "–",
         "",
         any,
         "the reference distance of the contact a link becomes when it breaks in shear "
         "(docs/model.md, \"Links that break\"): `\"initial_distance\"` (D_init, as YADE's "
         "JCFpm) or `\"touching_distance\"` (R_a + R_b where shorter: no spring is left across "
         "the gap of a link created between spheres that did not touch)",
         [](const Scene&) { return std::string("`\"initial_distance\"`"); },
         {"initial_distance", "touching_distance"}},

        {"materials", "density", K::number, "kg/m³", "required", Bounds::positive(),
         "material density; spheres get density / solid fraction so the specimen keeps the "
         "material's mass"},

        {"interface", "degradation_factor", K::number, "–", "", Bounds::positive(),
         "ITZ factor dividing the mortar's T and C0",
         [](const Scene&) { return std::string("1"); }},

        {"loading",
         "type",
         K::choice,
         "–",
         "required",
         any,
         "the test; the loading axis is z. `\"path\"`: the stages of `[[loading.stage]]` in a "
         "cell of six walls",
         nullptr,
         {"uniaxial_compression", "uniaxial_tension", "hydrostatic", "triaxial", "path"}},
        {"loading",
         "platens",
         K::choice,
         "–",
         "",
         any,
         "uniaxial compression only: `\"walls\"` (rigid frictionless walls on the z faces, lateral "
         "faces free) or `\"clamped\"` (the spheres within `clamped_layer_thickness` of each z "
         "face move with the platen along z, free laterally, as YADE's UniaxialStrainer)",
         [](const Scene&) { return std::string("`\"walls\"`"); },
         {"walls", "clamped"}},
        {"loading", "clamped_layer_thickness", K::number_or_auto, "m", "", Bounds::positive(),
         "clamped layers (tension, clamped compression); `\"auto\"`: two mean radii",
         [](const Scene&) { return std::string("`\"auto\"`"); }},
        {"loading", "gauge_margin", K::number, "mean sphere diameters", "", Bounds::non_negative(),
         "the strain gauges: spheres whose centres lie at least this far inside every face, or a "
         "quarter of the axis if that is less, and outside the clamped layers, give the gauge "
         "strains, the least-squares homogeneous strain of the specimen's middle",
         [](const Scene& s) { return shown(s.loading.gauge_margin); }},
        {"loading", "axial_strain_rate", K::number, "1/s", "required (not hydrostatic)",
         Bounds::positive(), "axial strain rate magnitude, applied to the initial length"},
        {"loading", "confining_pressure", K::number, "Pa", "required (hydrostatic, triaxial)",
         Bounds::between(0, 10e9, true, false),
         "triaxial confinement, or the hydrostatic target (at most 10 GPa)"},
        {"loading", "pressure_rate", K::number, "Pa/s", "required (hydrostatic, triaxial)",
         Bounds::positive(), "rate of the hydrostatic ramp on all six walls"},
        {"loading", "hold_tolerance", K::number, "–", "", Bounds::between(0, 1, true, true),
         "after the ramp, hold until the unbalanced force ratio is below this and every wall "
         "is within `stress_tolerance` of the target",
         [](const Scene& s) { return shown(s.loading.hold_tolerance); }},
        {"loading", "stress_tolerance", K::number, "–", "", Bounds::between(0, 0.1, true, true),
         "a stress-controlled wall is at its goal within this fraction (ends the hold); dem-run "
         "warns when a wall leaves 1 % of its goal",
         [](const Scene& s) { return shown(s.loading.stress_tolerance); }},

        {"loading.stage",
         "kind",
         K::choice,
         "–",
         "required",
         any,
         "`\"hydrostatic\"`: every wall ramps to `mean_stress`, then holds until at rest (a ramp "
         "down unloads; the same stress, a hold); `\"triaxial_compression\"`, "
         "`\"triaxial_extension\"`: the axis shortens or lengthens, the lateral walls keep their "
         "stress; `\"oedometric\"`: the axis shortens, the lateral walls stay put; "
         "`\"proportional\"`: the axis shortens, the lateral stress follows σ_l = σ_l0 + k (σ_a − "
         "σ_a0)",
         nullptr,
         {"hydrostatic", "triaxial_compression", "triaxial_extension", "oedometric",
          "proportional"}},
        {"loading.stage", "mean_stress", K::number, "Pa", "required (hydrostatic)",
         Bounds::between(0, 10e9, false, false),
         "the compressive stress every wall goes to (at most 10 GPa)"},
        {"loading.stage", "stress_rate", K::number, "Pa/s", "required (hydrostatic)",
         Bounds::positive(), "rate of the ramp"},
        {"loading.stage", "axial_strain_rate", K::number, "1/s", "required (axial stages)",
         Bounds::positive(), "axial strain rate magnitude, applied to the initial length"},
        {"loading.stage", "unload", K::flag, "–", "", any,
         "axial stages: run the axial strain the other way (the unloading of an unload–reload "
         "cycle; a later stage reloads)",
         [](const Scene&) { return std::string("false"); }},
        {"loading.stage", "stress_ratio", K::number, "–", "required (proportional)",
         Bounds::between(0, 10, false, false), "k of the proportional path"},
        {"loading.stage", "stop_axial_strain", K::number, "–", "",
         Bounds::between(0, 0.5, true, true),
         "end the stage at this axial strain magnitude, counted from its start",
         [](const Scene&) { return std::string("0.5 (the largest)"); }},
        {"loading.stage", "stop_axial_stress", K::number, "Pa", "",
         Bounds::between(0, 10e9, false, false),
         "end the stage when the compressive axial stress passes this value",
         [](const Scene&) { return std::string("none"); }},
        {"loading.stage", "stop_deviator", K::number, "Pa", "",
         Bounds::between(-10e9, 10e9, false, false),
         "end the stage when q = σ_a − σ_l (compression positive; negative in extension) passes "
         "this value",
         [](const Scene&) { return std::string("none"); }},
        {"loading.stage", "stop_post_peak_stress_fraction", K::number, "–", "",
         Bounds::between(0, 1, true, true),
         "end the stage (the limit state) once |q| falls below this fraction of its peak in the "
         "stage",
         [](const Scene&) { return std::string("none"); }},
        {"loading.stage", "stop_at_limit_state", K::flag, "–", "", any,
         "uniaxial and triaxial compression, uniaxial tension: end the stage at its limit state, "
         "a peak or a plateau of q and, in compression, the contractancy–dilatancy transition, as "
         "extract-curves finds them, still found after a quarter more axial strain; "
         "`stop_axial_strain` is then the cap (docs/model.md)",
         [](const Scene&) { return std::string("false"); }},
        {"loading.stage", "post_peak_min_strain", K::number_or_auto, "–", "",
         Bounds::non_negative(),
         "the post-peak stop applies only beyond this axial strain of the stage; `\"auto\"`: "
         "`stop_axial_strain`/10, else 0.001",
         [](const Scene&) { return std::string("`\"auto\"`"); }},

        {"stop", "axial_strain", K::number, "–", "required (not hydrostatic)",
         Bounds::between(0, 0.5, true, true),
         "stop at this axial strain magnitude, counted from the start of the axial loading "
         "(after the ramp in triaxial tests)"},
        {"stop", "limit_state", K::flag, "–", "", any,
         "stop the axial loading at its limit state: a peak or a plateau of q and, in "
         "compression, the contractancy–dilatancy transition, as extract-curves finds them, "
         "still found after a quarter more axial strain; `axial_strain` is then the cap, and a "
         "run that reaches it ends `axial_strain_cap` "
         "(docs/model.md)",
         [](const Scene&) { return std::string("false"); }},
        {"stop", "post_peak_stress_fraction", K::number, "–", "", Bounds::between(0, 1, true, true),
         "stop once the axial stress magnitude (the deviator in triaxial tests) falls below this "
         "fraction of its peak",
         [](const Scene&) { return std::string("none"); }},
        {"stop", "post_peak_min_strain", K::number_or_auto, "–", "", Bounds::non_negative(),
         "the post-peak criterion applies only beyond this axial strain, so early transients are "
         "not taken for a peak; `\"auto\"`: `axial_strain`/10",
         [](const Scene&) { return std::string("`\"auto\"`"); }},
        {"stop", "max_steps", K::whole_number, "steps", "", whole_at_least_0,
         "stop after this many steps (0: none; `--max-steps` overrides)",
         [](const Scene& s) { return shown(s.loading.max_steps); }},
        {"stop", "max_hold_fraction", K::number, "–", "", Bounds::positive(),
         "hydrostatic ramps (of every loading but the uniaxial ones): end the hold after this "
         "fraction of the ramp time even if not settled (a hold without a ramp: after 50 integral "
         "times of the servo)",
         [](const Scene& s) { return shown(s.loading.max_hold_fraction); }},

        {"numerics", "damping", K::number, "–", "", Bounds::between(0, 1, false, true),
         "Cundall non-viscous damping λ_d",
         [](const Scene& s) { return shown(s.numerics.damping); }},
        {"numerics", "time_step_safety", K::number, "–", "",
         Bounds::between(0, engine::IntegrationSettings::largest_time_step_safety, true, false),
         "s in dt = s √2 min √(m/K) over the spheres' current tangent stiffnesses (links, "
         "contacts, K_N3 branches, walls)",
         [](const Scene& s) { return shown(s.numerics.time_step_safety); }},
        {"numerics", "time_step", K::number_or_auto, "s", "", Bounds::positive(),
         "a fixed time step instead; the run fails (exit 1, no output) if it exceeds the "
         "critical step",
         [](const Scene&) { return std::string("`\"auto\"`"); }},
        {"numerics", "time_step_update_interval", K::whole_number, "steps", "", whole_at_least_1,
         "steps between time-step updates (also updated at once when an interaction enters its "
         "K_N3 branch); the step grows by at most 5 % per update",
         [](const Scene& s) { return shown(s.numerics.time_step_interval); }},
        {"numerics", "density_scaling", K::flag, "–", "", any,
         "quasi-static runs: spheres whose own critical step is below the median get their "
         "inertia scaled up to it at the start, so the smallest spheres no longer set the step "
         "(the statics are unchanged; the dynamics are not those of the material)",
         [](const Scene& s) { return std::string(s.numerics.density_scaling ? "true" : "false"); }},
        {"numerics", "verlet_skin", K::number, "mean radii", "", Bounds::positive(),
         "skin of the contact and wall neighbour lists",
         [](const Scene& s) { return shown(s.numerics.verlet_skin); }},
        {"numerics", "wall_stiffness_factor", K::number_or_auto, "–", "", Bounds::positive(),
         "wall contact stiffness k_w = factor · E_micro · π R (a link to the sphere's mirror "
         "image), (K_N3/K_N) k_w past ε_cons R; `\"auto\"`: 1 (the gauge strains do not depend "
         "on it)",
         [](const Scene&) { return std::string("`\"auto\"`"); }},
        {"numerics", "servo_transits", K::number, "–", "", Bounds::at_least(1),
         "n of the wall servo (larger: gentler and slower)",
         [](const Scene& s) { return shown(s.loading.servo_transits); }},
        {"numerics", "max_rate_factor", K::number, "–", "", Bounds::at_least(1),
         "axial stages and hydrostatic ramps: the largest factor by which the axial strain "
         "rate, or the ramp's stress rate, may rise above its scene value while the loading "
         "stays quasi-static (each measured row the factor grows by 10 % while the unbalanced "
         "force ratio is under half `quasi_static_ratio` and the servoed walls within half "
         "their 1 % bound of their goals, and falls in proportion when either is over; it "
         "starts each stage at 1); 1: the scene's rate throughout",
         [](const Scene& s) { return shown(s.loading.max_rate_factor); }},
        {"numerics", "quasi_static_ratio", K::number, "–", "",
         Bounds::between(0, 0.05, false, true),
         "the unbalanced force ratio the rate control keeps the loading under (at most the "
         "guard's 0.05)",
         [](const Scene& s) { return shown(s.loading.quasi_static_ratio); }},
        {"numerics", "threads", K::whole_number, "–", "", whole_at_least_0,
         "OpenMP threads (0: all; `--threads` overrides). Results do not depend on it, bit for bit",
         [](const Scene& s) { return shown(s.numerics.threads); }},

        {"output", "history_interval", K::whole_number, "steps", "", whole_at_least_1,
         "steps between history rows",
         [](const Scene& s) { return shown(s.output.history_interval); }},
        {"output", "snapshot_strains", K::number_list, "–", "", Bounds::non_negative(),
         "axial strain magnitudes, counted from the start of the run, at which to write a "
         "ParaView snapshot",
         [](const Scene&) { return std::string("none"); }},
        {"output", "snapshot_interval", K::whole_number, "steps", "", whole_at_least_0,
         "steps between ParaView snapshots (0: none), besides those at snapshot_strains",
         [](const Scene& s) { return shown(s.output.snapshot_interval); }},
        {"output", "snapshot_at_end", K::flag, "–", "", any, "also write one at the last step",
         [](const Scene& s) { return std::string(s.output.snapshot_at_end ? "true" : "false"); }},
    };
}

std::string row(std::string_view name, std::string_view unit, const std::string& def,
                const std::string& range, std::string_view doc) {
    return fmt::format("| `{}` | {} | {} | {} | {} |\n", name, unit, def, range, doc);
}

std::string material_default(const model::MaterialKey& k) {
    if (k.required)
        return "required";
    return shown(model::InteractionMaterial{}.*k.member / k.unit_in_si);
}

} // namespace

const std::vector<SceneKey>& scene_keys() {
    static const std::vector<SceneKey> keys = make_keys();
    return keys;
}

const SceneKey& scene_key(std::string_view table, std::string_view name) {
    for (const auto& k : scene_keys())
        if (k.table == table && k.name == name)
            return k;
    throw std::logic_error(fmt::format("scene key '{}.{}' is not in the vocabulary", table, name));
}

std::string scene_keys_markdown() {
    const Scene defaults;
    const std::string header =
        "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
    std::string out;
    std::string_view table;
    for (const auto& k : scene_keys()) {
        if (k.table != table) {
            table = k.table;
            if (table == "materials")
                out += "\n## [materials.mortar], [materials.aggregate]\n\n";
            else if (table == "loading.stage")
                out += "\n## [[loading.stage]] (type = \"path\"; an axial stage needs a stop)\n\n";
            else
                out += fmt::format("\n## [{}]\n\n", table);
            out += header;
        }
        const std::string def = k.required.empty()
                                    ? (k.shown_default ? k.shown_default(defaults) : "none")
                                    : std::string(k.required);
        const bool bounded = k.bounds.low > -INFINITY || k.bounds.high < INFINITY;
        std::string range = bounded ? k.bounds.text() : "";
        if (k.kind == KeyKind::choice)
            for (auto c : k.choices)
                range += fmt::format("{}`\"{}\"`", range.empty() ? "" : ", ", c);
        if (k.kind == KeyKind::whole_number)
            range = "whole, " + range;
        out += row(k.name, k.unit, def, range, k.doc);
        if (table == "materials")
            for (const auto& m : model::material_keys)
                out += row(m.name, m.unit, material_default(m), m.bounds.text(m.unit_in_si),
                           fmt::format("{}: {}", m.symbol, m.doc));
        if (table == "interface")
            out += "| any material key but `density` | as above | mixed | as above | overrides the "
                   "mixed value |\n";
    }
    return out;
}

} // namespace tomodem::dem::io
