// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The explicit leap-frog of rigid spheres with Cundall non-viscous damping (docs/model.md, "Time
// integration"; YADE NewtonIntegrator): per degree of freedom,
//   F_d = F − λ_d |F| sign(v_mid),   v_mid ≈ v_{n−½} + (F/m) dt/2,
//   v_{n+½} = v_{n−½} + (F_d/m) dt,  x_{n+1} = x_n + v_{n+½} dt,
// with the damping's work on the step, (F − F_d) · (v_{n−½} + v_{n+½})/2 · dt, so the energy
// balance closes with the leap-frog's own kinetic energy.
#include <cmath>

namespace tomodem::dem::engine {

struct DampedStep {
    double velocity;   // v_{n+½}
    double dissipated; // J (or J for a rotation with torque and inverse inertia)
};

/// One degree of freedom: velocity v_{n−½}, force (or torque) f, inverse mass (or inertia).
[[gnu::always_inline]] inline DampedStep damped_leapfrog(double v, double f, double inverse_mass,
                                                         double dt, double damping) {
    const double v_mid = v + 0.5 * f * inverse_mass * dt;
    // sign(v_mid) by copysign, which the compiler cannot turn into a branch on the sign: spins
    // change sign from step to step, and that branch mispredicted (only v_mid = 0 is tested).
    const double sign = std::copysign(static_cast<double>(v_mid != 0), v_mid);
    const double damped = f - damping * std::abs(f) * sign;
    const double v_new = v + damped * inverse_mass * dt;
    return {v_new, (f - damped) * 0.5 * (v + v_new) * dt};
}

} // namespace tomodem::dem::engine
