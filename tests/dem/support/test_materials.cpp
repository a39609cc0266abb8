// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_materials.hpp"

#include "core/constants.hpp"

#include <cmath>

namespace tomodem::dem::test {

model::InteractionMaterial illustrative_mortar() {
    model::InteractionMaterial m;
    m.micro_young_modulus = 18e9;
    m.shear_normal_stiffness_ratio = 0.2;
    m.compaction_onset_strain = 0.002;
    m.consolidation_strain = 0.03;
    m.compaction_stiffness_ratio = 0.2;
    m.consolidation_stiffness_ratio = 4;
    m.tensile_strength = 3.5e6;
    m.softening = 2;
    m.cohesion = 10e6;
    m.link_friction_angle = degrees_to_radians(30);
    m.contact_friction_angle = degrees_to_radians(20);
    return m;
}

model::InteractionMaterial unbreakable_mortar() {
    auto m = illustrative_mortar();
    m.tensile_strength = INFINITY;
    m.cohesion = INFINITY;
    return m;
}

Scene uniform_scene(const model::InteractionMaterial& m) {
    Scene s;
    s.parameters.pair = {m, m, m};
    s.parameters.density = {2250, 2250, 2250};
    s.specimen.density = s.parameters.density;
    s.output.history_interval = 100;
    return s;
}

double first_time_step(const Scene& s, const packing::Packing& pk) {
    auto sim = prepare(s, pk);
    sim.engine->prepare();
    return sim.engine->time_step();
}

} // namespace tomodem::dem::test
