#include "dem/loading/loading_test.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::dem::loading {

using engine::Vec3;

const char* loading_name(LoadingType t) {
    switch (t) {
    case LoadingType::uniaxial_compression:
        return "uniaxial_compression";
    case LoadingType::uniaxial_tension:
        return "uniaxial_tension";
    case LoadingType::hydrostatic:
        return "hydrostatic";
    case LoadingType::triaxial:
        return "triaxial";
    }
    return "?";
}

LoadingTest::LoadingTest(engine::Engine& engine, const LoadingSpec& spec, double mean_radius)
    : engine_(engine), spec_(spec) {
    auto& p = engine_.particles();
    const std::size_t n = p.size();
    Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
        lo = lo.cwiseMin(p.position[i] - Vec3::Constant(p.radius[i]));
        hi = hi.cwiseMax(p.position[i] + Vec3::Constant(p.radius[i]));
    }
    const int ax = spec_.axis;
    const bool all_walls =
        spec_.type == LoadingType::hydrostatic || spec_.type == LoadingType::triaxial;
    const bool clamped =
        spec_.type == LoadingType::uniaxial_tension ||
        (spec_.type == LoadingType::uniaxial_compression && spec_.platens == Platens::clamped);
    for (int a = 0; a < 3; ++a) {
        length0_[static_cast<std::size_t>(a)] = hi[a] - lo[a];
        Face f = Face::free;
        if (all_walls)
            f = Face::wall;
        else if (a == ax)
            f = clamped ? Face::platen : Face::wall;
        face_[static_cast<std::size_t>(a)] = f;
        for (int side : {-1, 1}) {
            auto& w = engine_.walls()[static_cast<std::size_t>(engine::wall_index(a, side))];
            w.active = f == Face::wall;
            w.position = side < 0 ? lo[a] : hi[a];
            w.velocity = 0;
        }
    }
    if (clamped) {
        const double h =
            spec_.clamped_layer_thickness > 0 ? spec_.clamped_layer_thickness : 2 * mean_radius;
        double sum_low = 0, sum_high = 0, n_low = 0, n_high = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double x = p.position[i][ax];
            if (x < lo[ax] + h) {
                p.clamp[i] = engine::clamped_low;
                sum_low += x;
                n_low += 1;
            } else if (x > hi[ax] - h) {
                p.clamp[i] = engine::clamped_high;
                sum_high += x;
                n_high += 1;
            }
        }
        if (n_low == 0 || n_high == 0)
            throw InputError(fmt::format(
                "loading.clamped_layer_thickness = {:.4g} m clamps no sphere near one of the "
                "loaded faces (mean sphere radius {:.4g} m)",
                h, mean_radius));
        platen_gauge0_ = sum_high / n_high - sum_low / n_low;
    }
    phase_ = all_walls ? 0 : 1;
}

double LoadingTest::current_length(int a, const engine::StepMeasures* m) const {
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

std::array<double, 3> LoadingTest::lengths(const engine::StepMeasures* m) const {
    return {current_length(0, m), current_length(1, m), current_length(2, m)};
}

double LoadingTest::reference_length(int a) const {
    return face_[static_cast<std::size_t>(a)] == Face::platen
               ? platen_gauge0_
               : length0_[static_cast<std::size_t>(a)];
}

double LoadingTest::normal_stress(int a, const std::array<double, 3>& length,
                                  const engine::StepMeasures* m) const {
    // Platens only load the loading axis, whose lateral faces are free, so every area is the
    // product of the two other current lengths.
    double area = 1;
    for (int b = 0; b < 3; ++b)
        if (b != a)
            area *= length[static_cast<std::size_t>(b)];
    switch (face_[static_cast<std::size_t>(a)]) {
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

double LoadingTest::face_area(int axis) const {
    const auto l = lengths(nullptr);
    double area = 1;
    for (int b = 0; b < 3; ++b)
        if (b != axis)
            area *= l[static_cast<std::size_t>(b)];
    return area;
}

double LoadingTest::axial_strain_now() const {
    return current_length(spec_.axis, nullptr) / reference_length(spec_.axis) - 1;
}

double LoadingTest::axial_stress_now() const {
    return normal_stress(spec_.axis, lengths(nullptr), nullptr);
}

double LoadingTest::lateral_stress_now() const {
    const auto l = lengths(nullptr);
    double sum = 0, count = 0;
    for (int a = 0; a < 3; ++a)
        if (a != spec_.axis && face_[static_cast<std::size_t>(a)] == Face::wall) {
            sum += normal_stress(a, l, nullptr);
            count += 1;
        }
    return count > 0 ? sum / count : 0.0;
}

void LoadingTest::update_impedance() {
    double volume = 1;
    for (int a = 0; a < 3; ++a)
        volume *= current_length(a, nullptr);
    double mass = 0;
    for (double m : engine_.particles().mass)
        mass += m;
    const double modulus = engine_.voigt_stiffness_moment() / volume;
    const double density = mass / volume;
    wave_speed_ = std::sqrt(modulus / density);
    impedance_ = density * wave_speed_;
}

void LoadingTest::set_wall_velocities() {
    const int ax = spec_.axis;
    const bool tension = spec_.type == LoadingType::uniaxial_tension;
    const double gauge_speed = 0.5 * spec_.axial_strain_rate;
    for (int a = 0; a < 3; ++a) {
        for (int side : {-1, 1}) {
            auto& w = engine_.walls()[static_cast<std::size_t>(engine::wall_index(a, side))];
            if (!w.active)
                continue;
            if (phase_ == 1 && a == ax) {
                w.velocity = -side * gauge_speed * length0_[static_cast<std::size_t>(a)];
            } else {
                // Compressive stress on the wall above the goal: move out.
                const double error = w.force / face_area(a) - goal_stress_;
                const double speed = error / (2 * spec_.servo_transits * impedance_);
                w.velocity = side * std::clamp(speed, -0.01 * wave_speed_, 0.01 * wave_speed_);
            }
        }
    }
    if (face_[static_cast<std::size_t>(ax)] == Face::platen) {
        const double v = gauge_speed * platen_gauge0_ * (tension ? -1.0 : 1.0);
        engine_.platen_velocity() = {v, -v};
    }
}

HistoryRecord LoadingTest::record(const engine::StepMeasures& m) const {
    HistoryRecord r;
    r.step = m.step;
    r.time = m.time;
    r.time_step = m.time_step;
    r.phase = phase_;
    const auto length = lengths(&m);
    for (int a = 0; a < 3; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        r.strain[sa] =
            face_[sa] == Face::free ? m.fitted_strain(a, a) : length[sa] / reference_length(a) - 1;
        r.stress_walls[sa] = normal_stress(a, length, &m);
    }
    r.strain[3] = m.fitted_strain(1, 2);
    r.strain[4] = m.fitted_strain(0, 2);
    r.strain[5] = m.fitted_strain(0, 1);
    // With clamped platens the external forces act at the layers' centres, so the internal
    // average is over the volume between them (the gauge length).
    const Eigen::Matrix3d s = m.stress_moment / (length[0] * length[1] * length[2]);
    r.stress_internal = {s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(0, 2), s(0, 1)};
    r.wall_position = m.wall_position;
    r.unbalanced_force_ratio = m.unbalanced_force_ratio;
    r.boundary_work = m.boundary_work;
    r.elastic = m.interactions.elastic + m.wall_elastic;
    r.damping = m.damping;
    r.friction = m.interactions.friction;
    r.fracture = m.interactions.fracture;
    r.compaction = m.interactions.compaction;
    r.kinetic = m.kinetic;
    r.links_intact = m.counts.links_intact;
    r.links_broken_tension = m.counts.links_broken_tension;
    r.links_broken_shear = m.counts.links_broken_shear;
    r.contacts = m.counts.contacts;
    return r;
}

RunSummary LoadingTest::run(const OutputSpec& output, const RunCallbacks& cb) {
    engine_.prepare();
    update_impedance();
    RunSummary sum;
    const bool triaxial = spec_.type == LoadingType::triaxial;
    const double ramp_time =
        phase_ == 0 && spec_.pressure_rate > 0 ? spec_.confining_pressure / spec_.pressure_rate : 0;
    std::vector<double> snapshots = output.snapshot_strains;
    std::sort(snapshots.begin(), snapshots.end());
    std::size_t next_snapshot = 0;
    double peak = 0;
    std::int64_t peak_step = -1;
    bool stopping = false, take_snapshot = false;
    HistoryRecord last;
    bool have_last = false;
    auto phase_name = [&] { return phase_ == 0 ? "hydrostatic ramp" : "axial loading"; };

    for (;;) {
        const double t = engine_.time() - phase_start_time_;
        if (phase_ == 0)
            goal_stress_ = ramp_time > 0 ? std::min(spec_.confining_pressure,
                                                    spec_.confining_pressure * t / ramp_time)
                                         : spec_.confining_pressure;
        else
            goal_stress_ = triaxial ? spec_.confining_pressure : 0.0;
        set_wall_velocities();

        const bool measure =
            stopping || take_snapshot || engine_.steps() % output.history_interval == 0;
        const auto m = engine_.step(measure);
        if (measure) {
            for (int a = 0; a < 3; ++a)
                fitted_strain_[static_cast<std::size_t>(a)] = m.fitted_strain(a, a);
            update_impedance();
            last = record(m);
            have_last = true;
            if (cb.history)
                cb.history(last);
            if (take_snapshot && cb.snapshot)
                cb.snapshot(engine_, last);
            take_snapshot = false;
        }
        if (stopping)
            break;

        const double axial_strain = axial_strain_now();
        double stress = axial_stress_now();
        if (triaxial)
            stress -= lateral_stress_now();
        if (phase_ == 1 && std::abs(stress) > peak) {
            peak = std::abs(stress);
            peak_step = engine_.steps();
            sum.peak_stress = peak;
            sum.strain_at_peak = axial_strain;
        }
        if (next_snapshot < snapshots.size() &&
            std::abs(axial_strain) >= snapshots[next_snapshot]) {
            take_snapshot = true;
            ++next_snapshot;
        }

        if (phase_ == 0) {
            const bool ramp_done = t >= ramp_time;
            if (ramp_done && ramp_end_time_ < 0)
                ramp_end_time_ = engine_.time();
            bool settled = false;
            if (ramp_done && measure) {
                settled = m.unbalanced_force_ratio < spec_.hold_tolerance;
                for (int a = 0; a < 3; ++a)
                    for (int side : {-1, 1}) {
                        const auto& w =
                            engine_.walls()[static_cast<std::size_t>(engine::wall_index(a, side))];
                        const double s = w.force / face_area(a);
                        settled = settled && std::abs(s - spec_.confining_pressure) <=
                                                 spec_.hold_tolerance * spec_.confining_pressure;
                    }
            }
            const bool held_long =
                ramp_done && engine_.time() - ramp_end_time_ >= spec_.max_hold_fraction * ramp_time;
            if (settled || held_long) {
                if (!triaxial) {
                    sum.stop_reason = settled ? "pressure_reached"
                                              : "pressure_reached (hold time ended before the "
                                                "unbalanced force settled)";
                    stopping = true;
                } else {
                    phase_ = 1;
                    phase_start_time_ = engine_.time();
                    axial_strain_at_phase_start_ = axial_strain;
                }
            }
        } else {
            if (std::abs(axial_strain - axial_strain_at_phase_start_) >= spec_.stop_axial_strain) {
                sum.stop_reason = "axial_strain";
                stopping = true;
            } else if (spec_.stop_post_peak_fraction && peak_step >= 0 &&
                       std::abs(axial_strain - axial_strain_at_phase_start_) >=
                           spec_.post_peak_min_strain &&
                       engine_.steps() > peak_step &&
                       std::abs(stress) < *spec_.stop_post_peak_fraction * peak) {
                sum.stop_reason = "post_peak_stress_fraction";
                stopping = true;
            }
        }
        if (!stopping && spec_.max_steps > 0 && engine_.steps() >= spec_.max_steps) {
            sum.stop_reason = "max_steps";
            stopping = true;
        }
        if (!stopping && cb.interrupted && cb.interrupted()) {
            sum.status = "interrupted";
            sum.stop_reason = "interrupted by a signal";
            stopping = true;
        }
        if (cb.progress) {
            double fraction;
            if (phase_ == 0)
                fraction = ramp_time > 0 ? std::min(1.0, t / ramp_time) : 1.0;
            else
                fraction = std::min(1.0, std::abs(axial_strain - axial_strain_at_phase_start_) /
                                             spec_.stop_axial_strain);
            const std::int64_t broken =
                have_last ? last.links_broken_tension + last.links_broken_shear : 0;
            cb.progress(phase_name(), fraction,
                        fmt::format("step {}, axial strain {:+.4f} %, {} {:+.3f} MPa (tension +), "
                                    "{} broken links",
                                    engine_.steps(), 100 * axial_strain,
                                    triaxial ? "deviator" : "axial stress", 1e-6 * stress, broken));
        }
        if (stopping && output.snapshot_at_end)
            take_snapshot = true;
    }
    sum.steps = engine_.steps();
    sum.time = engine_.time();
    sum.last = last;
    return sum;
}

} // namespace tomodem::dem::loading
