// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/loading/cell.hpp"

#include "core/error.hpp"
#include "dem/engine/state_io.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::dem::loading {

using engine::Vec3;

Cell::Cell(engine::Engine& engine, const std::array<Face, 3>& faces, int axis,
           double clamped_layer_thickness, double gauge_margin, double servo_transits)
    : engine_(engine), axis_(axis), servo_transits_(servo_transits), face_(faces) {
    auto& p = engine_.particles();
    const std::size_t n = p.size();
    Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
        lo = lo.cwiseMin(p.position[i] - Vec3::Constant(p.radius[i]));
        hi = hi.cwiseMax(p.position[i] + Vec3::Constant(p.radius[i]));
    }
    for (int a = 0; a < 3; ++a) {
        length0_[static_cast<std::size_t>(a)] = hi[a] - lo[a];
        for (int side : {-1, 1}) {
            auto& w = engine_.walls()[static_cast<std::size_t>(engine::wall_index(a, side))];
            w.active = face(a) == Face::wall;
            w.position = side < 0 ? lo[a] : hi[a];
            w.velocity = 0;
        }
    }
    if (face(axis_) == Face::platen) {
        const double h = clamped_layer_thickness;
        double sum_low = 0, sum_high = 0, n_low = 0, n_high = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double x = p.position[i][axis_];
            if (x < lo[axis_] + h) {
                p.clamp[i] = engine::clamped_low;
                sum_low += x;
                n_low += 1;
            } else if (x > hi[axis_] - h) {
                p.clamp[i] = engine::clamped_high;
                sum_high += x;
                n_high += 1;
            }
        }
        if (n_low == 0 || n_high == 0)
            throw InputError(fmt::format("loading.clamped_layer_thickness = {:.4g} m clamps no "
                                         "sphere near one of the loaded faces",
                                         h));
        platen_gauge0_ = sum_high / n_high - sum_low / n_low;
    }
    // The gauge region is the same whatever holds the ends (walls or clamped layers), so that
    // the two measure one strain; it covers at most the middle half of each axis, so small
    // specimens keep enough spheres for the fit, and never a clamped layer.
    Vec3 low = lo, high = hi;
    for (int a = 0; a < 3; ++a) {
        double margin = std::min(gauge_margin, 0.25 * (hi[a] - lo[a]));
        if (face(a) == Face::platen)
            margin = std::max(margin, clamped_layer_thickness);
        low[a] += margin;
        high[a] -= margin;
    }
    std::vector<std::int32_t> gauges, free;
    for (std::size_t i = 0; i < n; ++i) {
        if (p.clamp[i] == engine::free_motion)
            free.push_back(static_cast<std::int32_t>(i));
        if ((p.position[i].array() >= low.array()).all() &&
            (p.position[i].array() <= high.array()).all())
            gauges.push_back(static_cast<std::int32_t>(i));
    }
    // A specimen with a few large spheres may hold too few in its middle for a strain fit: the
    // gauges then cover every free sphere (and say so).
    gauges_whole_ = gauges.size() < min_gauge_spheres;
    gauge_count_ = gauges_whole_ ? free.size() : gauges.size();
    engine_.set_gauge_spheres(gauges_whole_ ? std::move(free) : std::move(gauges));
}

double Cell::length(int a, const engine::StepMeasures* m) const {
    const auto sa = static_cast<std::size_t>(a);
    switch (face_[sa]) {
    case Face::wall: {
        const auto lo = static_cast<std::size_t>(engine::wall_index(a, -1));
        const auto hi = static_cast<std::size_t>(engine::wall_index(a, 1));
        return m ? m->wall_position[hi] - m->wall_position[lo]
                 : engine_.walls()[hi].position - engine_.walls()[lo].position;
    }
    case Face::platen: {
        const auto& d = m ? m->platen_displacement : engine_.platen_displacement();
        return platen_gauge0_ + d[1] - d[0];
    }
    case Face::free:
        break;
    }
    const double e = m ? m->fitted_strain(a, a) : fitted_strain_[sa];
    return length0_[sa] * (1 + e);
}

std::array<double, 3> Cell::lengths(const engine::StepMeasures* m) const {
    return {length(0, m), length(1, m), length(2, m)};
}

double Cell::reference_length(int a) const {
    return face(a) == Face::platen ? platen_gauge0_ : length0_[static_cast<std::size_t>(a)];
}

double Cell::normal_stress(int a, const std::array<double, 3>& length,
                           const engine::StepMeasures* m) const {
    // Platens only load the loading axis, whose lateral faces are free, so every area is the
    // product of the two other current lengths.
    double area = 1;
    for (int b = 0; b < 3; ++b)
        if (b != a)
            area *= length[static_cast<std::size_t>(b)];
    switch (face(a)) {
    case Face::wall: {
        const auto lo = static_cast<std::size_t>(engine::wall_index(a, -1));
        const auto hi = static_cast<std::size_t>(engine::wall_index(a, 1));
        const double f = m ? m->wall_force[lo] + m->wall_force[hi]
                           : engine_.walls()[lo].force + engine_.walls()[hi].force;
        return -f / (2 * area);
    }
    case Face::platen: {
        const auto& r = m ? m->platen_reaction : engine_.platen_reaction();
        return (r[0] - r[1]) / (2 * area);
    }
    case Face::free:
        break;
    }
    return 0.0;
}

double Cell::face_area(int a) const {
    const auto l = lengths(nullptr);
    double area = 1;
    for (int b = 0; b < 3; ++b)
        if (b != a)
            area *= l[static_cast<std::size_t>(b)];
    return area;
}

double Cell::wall_stress(int w) const {
    return engine_.walls()[static_cast<std::size_t>(w)].force / face_area(w / 2);
}

void Cell::observe(const engine::StepMeasures& m) {
    for (int a = 0; a < 3; ++a)
        fitted_strain_[static_cast<std::size_t>(a)] = m.fitted_strain(a, a);
}

void Cell::update_modulus() {
    double volume = 1;
    for (int a = 0; a < 3; ++a)
        volume *= length(a, nullptr);
    double mass = 0;
    for (double m : engine_.particles().mass)
        mass += m;
    modulus_ = engine_.voigt_stiffness_moment() / volume;
    wave_speed_ = std::sqrt(modulus_ * volume / mass);
}

double Cell::closure_stiffness(int a, double area) const {
    const auto& lo = engine_.walls()[static_cast<std::size_t>(engine::wall_index(a, -1))];
    const auto& hi = engine_.walls()[static_cast<std::size_t>(engine::wall_index(a, 1))];
    // A wall that touches no sphere yet adds no compliance: it then approaches as fast as a
    // rigid contact allows, without a shock.
    double compliance = length0_[static_cast<std::size_t>(a)] / modulus_;
    for (const auto* w : {&lo, &hi})
        if (w->stiffness > 0)
            compliance += area / w->stiffness;
    return 1 / compliance;
}

double Cell::servo_time(double length) const {
    return servo_transits_ * length / wave_speed_;
}

double Cell::servo_integral_time() const {
    return 4 * servo_time(*std::max_element(length0_.begin(), length0_.end()));
}

void Cell::drive(const std::array<AxisControl, 3>& control, double dt) {
    goal_error_ = 0;
    integral_share_ = 0;
    for (int a = 0; a < 3; ++a) {
        const auto& c = control[static_cast<std::size_t>(a)];
        const double length = length0_[static_cast<std::size_t>(a)];
        const double tau = servo_time(length), integral_time = 4 * tau;
        // The closing part of the two walls' integrals: their difference only carries the
        // specimen along between them, which no stress sees, so it need not unwind.
        double closing = 0;
        int servoed = 0;
        for (int side : {-1, 1}) {
            const int wi = engine::wall_index(a, side);
            auto& w = engine_.walls()[static_cast<std::size_t>(wi)];
            auto& integral = servo_integral_[static_cast<std::size_t>(wi)];
            if (!w.active)
                continue;
            if (c.mode == AxisControl::Mode::strain_rate) {
                w.velocity = -side * 0.5 * c.strain_rate * length;
                integral = 0;
                continue;
            }
            // Compressive stress above the goal moves the wall out.
            const double area = face_area(a);
            const double error = w.force / area - c.goal_stress;
            if (c.goal_stress > 0)
                goal_error_ = std::max(goal_error_, std::abs(error) / c.goal_stress);
            const double bound = 0.01 * wave_speed_;
            const double gain = closure_stiffness(a, area);
            const double speed = (error + integral / integral_time) / (2 * gain * tau);
            if (std::abs(speed) < bound)
                integral += error * dt;
            w.velocity = side * std::clamp(speed, -bound, bound);
            closing += integral;
            ++servoed;
        }
        if (servoed > 0 && c.goal_stress > 0)
            integral_share_ = std::max(integral_share_,
                                       std::abs(closing / servoed / integral_time) / c.goal_stress);
    }
    if (face(axis_) == Face::platen) {
        const double v =
            0.5 * control[static_cast<std::size_t>(axis_)].strain_rate * platen_gauge0_;
        engine_.platen_velocity() = {v, -v};
    }
}

void Cell::save(const engine::StateWriter& out) const {
    out.put("fitted_strain", fitted_strain_);
    out.put("modulus", modulus_);
    out.put("wave_speed", wave_speed_);
    out.put("servo_integral", servo_integral_);
    out.put("goal_error", goal_error_);
    out.put("integral_share", integral_share_);
}

void Cell::restore(const engine::StateReader& in) {
    in.get("fitted_strain", fitted_strain_);
    in.get("modulus", modulus_);
    in.get("wave_speed", wave_speed_);
    in.get("servo_integral", servo_integral_);
    in.get("goal_error", goal_error_);
    in.get("integral_share", integral_share_);
}

} // namespace tomodem::dem::loading
