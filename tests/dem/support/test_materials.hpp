// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The materials and scenes the dem tests and benchmarks start from: the illustrative mortar of
// examples/scenes (not fitted to any concrete), and a scene with one material for every pair type.
#include "dem/simulation.hpp"

namespace tomodem::dem::test {

/// E_micro 18 GPa, K_S/K_N 0.2, compaction from 0.2 % to 3 % (K_N2 = 0.2 K_N, K_N3 = 4 K_N),
/// T 3.5 MPa, ζ 2, C0 10 MPa, φ_i 30°, φ_c 20°.
model::InteractionMaterial illustrative_mortar();

/// The same without breakage (T and C0 infinite).
model::InteractionMaterial unbreakable_mortar();

/// A scene with `m` for all interactions and density 2250 kg/m³.
Scene uniform_scene(const model::InteractionMaterial& m);

/// The time step `s` starts with on `pk` (s): what loading rates are scaled by.
double first_time_step(const Scene& s, const packing::Packing& pk);

} // namespace tomodem::dem::test
