// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The start of the elastic identification: the Hentz-type relations between the macroscopic E
// and ν of an isotropic packing of about 12 links per sphere and its micro-parameters (Hentz,
// Donzé & Daudeville 2004, in the form of SDEC and YADE):
//   K_S/K_N = (1 − α ν) / (1 + ν),
//   K_N = (E S_int / D_init) (1 + α) / (β (1 + ν) + γ (1 − α ν)),   α = 2.5, β = 2.0, γ = 2.65,
// so with K_N = E_micro S_int / D_init (parameters.hpp), E_micro = E (1 + α) / (β (1 + ν) +
// γ (1 − α ν)). Only a start: the packing's own response corrects it (elastic.hpp).
namespace tomodem::calibrate {

struct ElasticMicro {
    double micro_young_modulus = 0;          // E_micro, Pa
    double shear_normal_stiffness_ratio = 0; // K_S/K_N
};

/// Throws InputError unless E > 0 and 0 ≤ ν < 1/α (beyond, K_S/K_N would be negative).
ElasticMicro hentz_start(double young_modulus, double poisson_ratio);

} // namespace tomodem::calibrate
