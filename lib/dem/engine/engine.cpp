// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/engine/engine.hpp"

#include "core/error.hpp"
#include "dem/engine/chunked_sums.hpp"
#include "dem/engine/integrator.hpp"
#include "dem/engine/state_io.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace tomodem::dem::engine {

// A sphere outside the escape box that moves this many radii per step or more is a blow-up, not a
// fragment: a tenth of its radius per step is about a tenth of its links' wave speed, where a
// fragment of a brittle failure leaves at the failure strain times it (well under 1 %).
constexpr double max_ejection_travel = 0.1;

Engine::Engine(Particles particles, std::unique_ptr<InteractionModel> model, EngineOptions options)
    : p_(std::move(particles)), model_(std::move(model)), o_(options) {
    const std::size_t n = p_.size();
    if (model_->transmits_shear()) {
        if (p_.angular_velocity.size() != n)
            p_.angular_velocity.assign(n, Vec3::Zero());
    } else {
        p_.angular_velocity.clear();
    }
    if (p_.damping_work.size() != n)
        p_.damping_work.assign(n, 0.0);
    if (p_.clamp.size() != n)
        p_.clamp.assign(n, free_motion);
    if (p_.initial_position.size() != n)
        p_.initial_position = p_.position;
    for (int w = 0; w < 6; ++w) {
        walls_[static_cast<std::size_t>(w)].axis = w / 2;
        walls_[static_cast<std::size_t>(w)].side = w % 2 ? 1 : -1;
    }
    if (o_.wall_law_by_phase.empty())
        o_.wall_law_by_phase.emplace_back();
    for (std::size_t i = 0; i < n; ++i)
        if (o_.wall_law_by_phase.size() > 1 && p_.phase[i] >= o_.wall_law_by_phase.size())
            throw std::invalid_argument(fmt::format("sphere {} has phase {}, which has no wall law",
                                                    p_.id[i], p_.phase[i]));
}

const laws::WallContactLaw& Engine::wall_law(std::size_t i) const {
    const auto& by_phase = o_.wall_law_by_phase;
    return by_phase.size() == 1 ? by_phase[0] : by_phase[p_.phase[i]];
}

double Engine::wall_overlap(int w, std::size_t i) const {
    const auto& wall = walls_[static_cast<std::size_t>(w)];
    return p_.radius[i] - wall.side * (wall.position - p_.position[i][wall.axis]);
}

double Engine::wall_contact_force(int w, std::size_t i) const {
    return laws::wall_contact_force(wall_law(i), p_.wall_stiffness[i], p_.radius[i],
                                    wall_overlap(w, i))
        .force;
}

std::size_t Engine::wall_contact_index(int w, std::size_t i) const {
    const auto& spheres = wall_contacts_[static_cast<std::size_t>(w)].sphere;
    return static_cast<std::size_t>(
        std::lower_bound(spheres.begin(), spheres.end(), static_cast<std::int32_t>(i)) -
        spheres.begin());
}

void Engine::measure_state(StepMeasures& out) const {
    out.step = steps_;
    out.time = time_;
    out.time_step = dt_;
    const auto interactions = model_->measure(p_);
    out.interactions = interactions.energies;
    out.counts = interactions.counts;
    for (const auto& w : walls_)
        out.wall_elastic += w.active ? w.energy : 0.0;
    out.stress_moment = stress_moment();
    out.fitted_strain = free_spheres_.strain(p_.initial_position, p_.position);
    out.gauge_strain = gauges_.strain(p_.initial_position, p_.position);
    for (std::size_t w = 0; w < 6; ++w) {
        out.wall_position[w] = walls_[w].position;
        out.wall_force[w] = walls_[w].force;
    }
}

void Engine::rebuild_gather() {
    const auto& l = model_->list();
    const std::size_t n = p_.size(), m = l.size();
    first_start_.assign(n + 1, 0);
    second_start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < m; ++k) {
        ++first_start_[static_cast<std::size_t>(l.first[k]) + 1];
        ++second_start_[static_cast<std::size_t>(l.second[k]) + 1];
    }
    for (std::size_t i = 0; i < n; ++i) {
        first_start_[i + 1] += first_start_[i];
        second_start_[i + 1] += second_start_[i];
    }
    second_items_.resize(m);
    std::vector<std::int32_t> fill(second_start_.begin(), second_start_.end() - 1);
    for (std::size_t k = 0; k < m; ++k)
        second_items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(l.second[k])]++)] =
            static_cast<std::int32_t>(k);
    gathered_version_ = model_->structure_version();
}

void Engine::rebuild_neighbours() {
    const std::size_t n = p_.size();
    const double skin = o_.verlet_skin;
    if (reference_position_.empty()) {
        // The smallest gap between spheres that are not linked, searched up to the skin: until a
        // link breaks or spheres travel that far, no new contact can appear.
        const auto& l = model_->list();
        const auto close = find_close_pairs(p_.position, p_.radius, 1.0, skin, ejected_);
        std::size_t k = 0;
        dormant_gap_ = skin;
        for (const auto& c : close) {
            while (k < l.size() && Pair{l.first[k], l.second[k]} < c.pair)
                ++k;
            if (k < l.size() && Pair{l.first[k], l.second[k]} == c.pair)
                continue;
            const double sum = p_.radius[static_cast<std::size_t>(c.pair.first)] +
                               p_.radius[static_cast<std::size_t>(c.pair.second)];
            dormant_gap_ = std::min(dormant_gap_, (c.ratio - 1.0) * sum);
        }
    } else {
        dormant_travel_ += max_displacement_;
    }
    if (!detection_active_ && 2 * dormant_travel_ >= dormant_gap_)
        detection_active_ = true;

    if (detection_active_) {
        const auto close = find_close_pairs(p_.position, p_.radius, 1.0, skin, ejected_);
        const auto& l = model_->list();
        std::vector<Pair> fresh;
        std::size_t k = 0;
        for (const auto& c : close) {
            while (k < l.size() && Pair{l.first[k], l.second[k]} < c.pair)
                ++k;
            if (k < l.size() && Pair{l.first[k], l.second[k]} == c.pair)
                continue;
            fresh.push_back(c.pair);
        }
        model_->remove_separated_contacts(p_, skin);
        model_->add_contacts(fresh, p_);
    }

    near_walls_.assign(n, 0);
    for (int w = 0; w < 6; ++w) {
        auto& wall = walls_[static_cast<std::size_t>(w)];
        reference_wall_position_[static_cast<std::size_t>(w)] = wall.position;
        WallContacts fresh;
        if (wall.active) {
            for (std::size_t i = 0; i < n; ++i) {
                const double gap =
                    wall.side * (wall.position - p_.position[i][wall.axis]) - p_.radius[i];
                if (gap < skin) {
                    fresh.sphere.push_back(static_cast<std::int32_t>(i));
                    near_walls_[i] |= static_cast<std::uint8_t>(1u << w);
                }
            }
        }
        fresh.stiffened_counted.assign(fresh.sphere.size(), 0);
        wall_contacts_[static_cast<std::size_t>(w)] = std::move(fresh);
    }
    for (auto& c : clamped_)
        c.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (p_.clamp[i] != free_motion)
            clamped_[p_.clamp[i] - 1].push_back(static_cast<std::int32_t>(i));
    if (clamp_force_.size() != n && (!clamped_[0].empty() || !clamped_[1].empty()))
        clamp_force_.assign(n, 0.0);
    reference_position_ = p_.position;
    max_displacement_ = 0;
}

double Engine::sphere_critical_step(std::size_t i) {
    const auto& kn = tangent_normal_;
    const auto& ks = tangent_shear_;
    const double* k_rolling = tangent_rolling_.empty() ? nullptr : tangent_rolling_.data();
    const auto& l = model_->list();
    const bool rotations = p_.has_rotations();
    Vec3 kt = Vec3::Zero(), kr = Vec3::Zero();
    auto add = [&](std::size_t k) {
        if (kn[k] <= 0 && ks[k] <= 0)
            return;
        const auto a = static_cast<std::size_t>(l.first[k]);
        const auto b = static_cast<std::size_t>(l.second[k]);
        const Vec3 d = p_.position[b] - p_.position[a];
        const double D = d.norm();
        const Vec3 n2 = (d / D).cwiseAbs2();
        kt += (kn[k] - ks[k]) * n2 + Vec3::Constant(ks[k]);
        if (rotations) {
            const double arm = D * p_.radius[i] / (p_.radius[a] + p_.radius[b]);
            kr += arm * arm * ks[k] * (Vec3::Ones() - n2);
            if (k_rolling) // a couple about the tangential axes
                kr += k_rolling[k] * (Vec3::Ones() - n2);
        }
    };
    for (auto k = first_start_[i]; k < first_start_[i + 1]; ++k)
        add(static_cast<std::size_t>(k));
    for (auto j = second_start_[i]; j < second_start_[i + 1]; ++j)
        add(static_cast<std::size_t>(second_items_[static_cast<std::size_t>(j)]));
    for (int w = 0; w < 6; ++w) {
        if (!((near_walls_[i] >> w) & 1u))
            continue;
        auto& contacts = wall_contacts_[static_cast<std::size_t>(w)];
        const double k = laws::wall_contact_time_step_stiffness(wall_law(i), p_.wall_stiffness[i],
                                                                p_.radius[i], wall_overlap(w, i));
        contacts.stiffened_counted[wall_contact_index(w, i)] = k > p_.wall_stiffness[i];
        kt[w / 2] += k;
    }
    double local = INFINITY;
    for (int a = 0; a < 3; ++a) {
        if (kt[a] > 0)
            local = std::min(local, std::sqrt(p_.mass[i] / kt[a]));
        if (rotations && kr[a] > 0)
            local = std::min(local, std::sqrt(1.0 / (p_.inverse_inertia[i] * kr[a])));
    }
    if (!std::isfinite(local)) // a free sphere: bound it as if it touched a wall
        local = std::sqrt(p_.mass[i] / p_.wall_stiffness[i]);
    return local;
}

void Engine::scale_inertia() {
    model_->tangent_stiffness(p_, tangent_normal_, tangent_shear_, tangent_rolling_);
    const std::size_t n = p_.size();
    std::vector<double> local(n);
    for (std::size_t i = 0; i < n; ++i)
        local[i] = sphere_critical_step(i);
    std::vector<double> sorted = local;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2),
                     sorted.end());
    const double target = sorted[n / 2];
    double before = 0, after = 0;
    for (std::size_t i = 0; i < n; ++i) {
        before += p_.mass[i];
        if (local[i] < target) {
            // Both inertias scale alike, so the rotational step rises with the translational.
            const double factor = (target / local[i]) * (target / local[i]);
            p_.mass[i] *= factor;
            p_.inverse_mass[i] /= factor;
            p_.inverse_inertia[i] /= factor;
            ++inertia_scaled_;
        }
        after += p_.mass[i];
    }
    mass_increase_ = after / before - 1;
}

void Engine::update_time_step() {
    if (gathered_version_ != model_->structure_version())
        rebuild_gather();
    model_->tangent_stiffness(p_, tangent_normal_, tangent_shear_, tangent_rolling_);
    const std::size_t n = p_.size();
    double smallest = INFINITY;
#pragma omp parallel for schedule(static) reduction(min : smallest) if (n >= min_parallel_items)
    for (std::size_t i = 0; i < n; ++i)
        smallest = std::min(smallest, sphere_critical_step(i));
    dt_critical_ = std::sqrt(2.0) * smallest;
    if (o_.forced_time_step) {
        if (*o_.forced_time_step > dt_critical_)
            throw std::runtime_error(fmt::format(
                "the time step {:.4g} s (numerics.time_step) exceeds the critical time step "
                "{:.4g} s at step {}; the run would be unstable",
                *o_.forced_time_step, dt_critical_, steps_));
        dt_ = *o_.forced_time_step;
    } else {
        const double target = o_.time_step_safety * dt_critical_;
        // Decreases at once, grows by at most 5 % per update (as YADE's
        // GlobalStiffnessTimeStepper).
        dt_ = dt_ > 0 ? std::min(target, 1.05 * dt_) : target;
    }
    next_time_step_update_ = steps_ + o_.time_step_interval;
}

double Engine::voigt_stiffness_moment() const {
    auto& kn = tangent_normal_;
    model_->tangent_stiffness(p_, kn, tangent_shear_, tangent_rolling_);
    const auto& l = model_->list();
    double sum = 0;
    for (std::size_t k = 0; k < l.size(); ++k)
        sum += kn[k] * (p_.position[static_cast<std::size_t>(l.second[k])] -
                        p_.position[static_cast<std::size_t>(l.first[k])])
                           .squaredNorm();
    return sum / 3;
}

bool Engine::wall_pass() {
    bool stiffened = false;
    for (int w = 0; w < 6; ++w) {
        auto& wall = walls_[static_cast<std::size_t>(w)];
        if (!wall.active)
            continue;
        auto& contacts = wall_contacts_[static_cast<std::size_t>(w)];
        double f = 0, k = 0, e = 0;
        for (std::size_t j = 0; j < contacts.sphere.size(); ++j) {
            const auto i = static_cast<std::size_t>(contacts.sphere[j]);
            const auto r = laws::wall_contact_force(wall_law(i), p_.wall_stiffness[i], p_.radius[i],
                                                    wall_overlap(w, i));
            f += r.force;
            k += r.stiffness;
            e += r.energy;
            stiffened =
                stiffened || (r.stiffness > p_.wall_stiffness[i] && !contacts.stiffened_counted[j]);
        }
        // Work of the wall on the spheres over the last move (trapezoid rule).
        const auto ws = static_cast<std::size_t>(w);
        boundary_work_ +=
            -wall.side * 0.5 * (wall_previous_force_[ws] + f) * wall_previous_move_[ws];
        wall_previous_force_[ws] = f;
        wall.force = f;
        wall.stiffness = k;
        wall.energy = e;
    }
    return stiffened;
}

void Engine::fit_free_spheres() {
    std::vector<std::int32_t> free;
    for (std::size_t i = 0; i < p_.size(); ++i)
        if (p_.clamp[i] == free_motion && !ejected(i))
            free.push_back(static_cast<std::int32_t>(i));
    // A chain or a layer of free spheres has no homogeneous strain to fit.
    free_spheres_ = StrainFit::determines_strain(p_.initial_position, free)
                        ? StrainFit(p_.initial_position, std::move(free))
                        : StrainFit();
}

std::size_t Engine::ejected_spheres() const {
    return static_cast<std::size_t>(
        std::count_if(ejected_.begin(), ejected_.end(), [](std::uint8_t e) { return e != 0; }));
}

void Engine::eject(std::size_t i) {
    if (ejected_.empty())
        ejected_.assign(p_.size(), 0);
    ejected_[i] = 1;
    Vec3& v = p_.velocity[i];
    double energy = 0.5 * v.squaredNorm() / p_.inverse_mass[i];
    if (p_.has_rotations()) {
        energy += 0.5 * p_.angular_velocity[i].squaredNorm() / p_.inverse_inertia[i];
        p_.angular_velocity[i] = Vec3::Zero();
    }
    ejected_max_speed_ = std::max(ejected_max_speed_, v.norm());
    v = Vec3::Zero();
    ejected_energy_ += energy;
    p_.damping_work[i] += energy;
    fit_free_spheres();
}

void Engine::prepare() {
    if (prepared_)
        return;
    prepared_ = true;
    fit_free_spheres();
    rebuild_neighbours();
    rebuild_gather();
    if (o_.density_scaling)
        scale_inertia();
    update_time_step();
    dt_previous_ = dt_;
}

StepMeasures Engine::step(bool measure) {
    prepare();
    const auto events = model_->compute_forces(p_, dt_previous_);
    if (events.broke && !detection_active_) {
        detection_active_ = true;
        rebuild_neighbours();
    }
    if (gathered_version_ != model_->structure_version())
        rebuild_gather();
    const bool walls_stiffened = wall_pass();
    StepMeasures out;
    if (measure)
        measure_state(out);

    const auto& l = model_->list();
    const std::size_t n = p_.size();
    const bool rotations = p_.has_rotations();
    const double dt = dt_, lambda = o_.damping;
    const int axis = o_.loading_axis;
    const Vec3* force = l.force.data();
    const Vec3* moment = l.moment.data();
    const Vec3* couple = l.couple.empty() ? nullptr : l.couple.data();
    double max_d2 = 0;
    bool escaped = false;
    // On a measured step: per chunk of spheres, the kinetic energy before and after, Σ|F| and
    // count of the free spheres and the damping work; per chunk of interactions, Σ|F| and count
    // of those that carry a force.
    ChunkedSums sphere_sums(n, measure ? 5 : 0), force_sums(measure ? l.size() : 0, 2);
    // The same spheres on the same thread every step, as the force pass's blocks: their state
    // stays in that core's caches.
#pragma omp parallel reduction(max : max_d2) reduction(|| : escaped) if (n >= min_parallel_items)
    {
#pragma omp for schedule(static)
        for (std::size_t c = 0; c < sphere_sums.chunks(); ++c) {
            double ke_before_sum = 0, ke_after_sum = 0, free_force = 0, free_count = 0, damping = 0;
            for (std::size_t i = sphere_sums.begin(c); i < sphere_sums.end(c); ++i) {
                if (ejected(i)) {
                    if (measure)
                        damping += p_.damping_work[i];
                    continue;
                }
                Vec3 f = Vec3::Zero(), m = Vec3::Zero(), rolling = Vec3::Zero();
                for (auto k = first_start_[i]; k < first_start_[i + 1]; ++k) {
                    f -= force[k];
                    m += moment[k];
                    if (couple)
                        rolling -= couple[k];
                }
                for (auto j = second_start_[i]; j < second_start_[i + 1]; ++j) {
                    const auto k =
                        static_cast<std::size_t>(second_items_[static_cast<std::size_t>(j)]);
                    f += force[k];
                    m += moment[k];
                    if (couple)
                        rolling += couple[k];
                }
                if (near_walls_[i]) {
                    for (int w = 0; w < 6; ++w) {
                        if (!((near_walls_[i] >> w) & 1u))
                            continue;
                        const auto& wall = walls_[static_cast<std::size_t>(w)];
                        f[wall.axis] -= wall.side * wall_contact_force(w, i);
                    }
                }
                Vec3& v = p_.velocity[i];
                const double inv_m = p_.inverse_mass[i];
                const int fixed_axis = p_.clamp[i] != free_motion ? axis : -1;
                double dissipated = 0, ke_before = 0, ke_after = 0;
                // One velocity component (translation or spin) through the damped leap-frog.
                const auto advance = [&](double& velocity, double load, double inv_inertia) {
                    const auto u = damped_leapfrog(velocity, load, inv_inertia, dt, lambda);
                    dissipated += u.dissipated;
                    if (measure) {
                        ke_before += 0.5 * velocity * velocity / inv_inertia;
                        ke_after += 0.5 * u.velocity * u.velocity / inv_inertia;
                    }
                    velocity = u.velocity;
                };
                for (int a = 0; a < 3; ++a) {
                    if (a == fixed_axis) {
                        clamp_force_[i] = f[a];
                        v[a] = platen_velocity_[p_.clamp[i] - 1];
                        continue;
                    }
                    advance(v[a], f[a], inv_m);
                }
                if (rotations) {
                    Vec3& w = p_.angular_velocity[i];
                    const Vec3 t =
                        couple ? Vec3(rolling - p_.radius[i] * m) : Vec3(-p_.radius[i] * m);
                    for (int a = 0; a < 3; ++a)
                        advance(w[a], t[a], p_.inverse_inertia[i]);
                }
                p_.damping_work[i] += dissipated;
                Vec3& x = p_.position[i];
                x += v * dt;
                max_d2 = std::max(max_d2, (x - reference_position_[i]).squaredNorm());
                escaped = escaped || !(x.array() > o_.escape_low.array()).all() ||
                          !(x.array() < o_.escape_high.array()).all();
                if (measure) {
                    damping += p_.damping_work[i];
                    ke_before_sum += ke_before;
                    ke_after_sum += ke_after;
                    if (p_.clamp[i] == free_motion) {
                        free_force += f.norm();
                        free_count += 1;
                    }
                }
            }
            if (measure)
                sphere_sums.store(c,
                                  {ke_before_sum, ke_after_sum, free_force, free_count, damping});
        }
#pragma omp for schedule(static) nowait
        for (std::size_t c = 0; c < force_sums.chunks(); ++c) {
            double force_sum = 0, forces = 0;
            for (std::size_t k = force_sums.begin(c); k < force_sums.end(c); ++k) {
                const double fk = l.force[k].norm();
                if (fk > 0) {
                    force_sum += fk;
                    forces += 1;
                }
            }
            force_sums.store(c, {force_sum, forces});
        }
    }
    if (escaped) {
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3& x = p_.position[i];
            if (!x.allFinite())
                throw std::runtime_error(fmt::format(
                    "the run went unstable at step {}: sphere {} has a non-finite position (time "
                    "step {:.4g} s)",
                    steps_, p_.id[i], dt_));
            if (ejected(i) || ((x.array() > o_.escape_low.array()).all() &&
                               (x.array() < o_.escape_high.array()).all()))
                continue;
            const double speed = p_.velocity[i].norm();
            if (speed * dt_ > max_ejection_travel * p_.radius[i])
                throw std::runtime_error(fmt::format(
                    "the run went unstable at step {}: sphere {} left the box at {:.4g} m/s, "
                    "over a tenth of its radius per step (time step {:.4g} s)",
                    steps_, p_.id[i], speed, dt_));
            eject(i);
        }
    }

    // Platens: reaction of the clamped layers and the work done on them.
    for (int side = 0; side < 2; ++side) {
        if (clamped_[static_cast<std::size_t>(side)].empty())
            continue;
        double r = 0;
        for (auto i : clamped_[static_cast<std::size_t>(side)])
            r += clamp_force_[static_cast<std::size_t>(i)];
        const auto s = static_cast<std::size_t>(side);
        boundary_work_ -= 0.5 * (platen_previous_reaction_[s] + r) * platen_previous_move_[s];
        platen_previous_reaction_[s] = r;
        platen_reaction_[s] = r;
    }
    if (measure) {
        out.boundary_work = boundary_work_;
        out.platen_reaction = platen_reaction_;
        out.platen_displacement = platen_displacement_;
    }
    for (std::size_t s = 0; s < 2; ++s) {
        platen_previous_move_[s] = platen_velocity_[s] * dt;
        platen_displacement_[s] += platen_previous_move_[s];
    }
    double wall_travel = 0;
    for (int w = 0; w < 6; ++w) {
        auto& wall = walls_[static_cast<std::size_t>(w)];
        const auto ws = static_cast<std::size_t>(w);
        wall_previous_move_[ws] = wall.active ? wall.velocity * dt : 0.0;
        wall.position += wall_previous_move_[ws];
        wall_travel = std::max(wall_travel, std::abs(wall.position - reference_wall_position_[ws]));
    }

    if (measure) {
        out.kinetic = 0.5 * (sphere_sums.total(0) + sphere_sums.total(1));
        out.damping = sphere_sums.total(4);
        const double mean_force = force_sums.total(0), count = force_sums.total(1);
        const double free_count = sphere_sums.total(3);
        out.unbalanced_force_ratio =
            count > 0 && mean_force > 0 && free_count > 0
                ? (sphere_sums.total(2) / free_count) / (mean_force / count)
                : 0.0;
    }

    time_ += dt;
    ++steps_;
    dt_previous_ = dt;
    max_displacement_ = std::sqrt(max_d2);
    const double skin = o_.verlet_skin;
    bool rebuilt = false;
    // Two spheres close by at most twice the largest travel: detection starts the step the
    // closest unlinked pair could touch, not at the next rebuild.
    const bool dormant_pair_may_touch =
        !detection_active_ && 2 * (dormant_travel_ + max_displacement_) >= dormant_gap_;
    if (dormant_pair_may_touch || 2 * max_displacement_ >= skin ||
        max_displacement_ + wall_travel >= skin) {
        rebuild_neighbours();
        rebuilt = true;
    }
    if (events.stiffened || walls_stiffened || rebuilt || steps_ >= next_time_step_update_)
        update_time_step();
    return out;
}

void Engine::save(const StateWriter& out) const {
    auto spheres = out.group("spheres");
    spheres.put("id", p_.id);
    spheres.put("position", p_.position);
    spheres.put("velocity", p_.velocity);
    spheres.put("angular_velocity", p_.angular_velocity);
    // Scaled by density scaling at the start.
    spheres.put("mass", p_.mass);
    spheres.put("inverse_mass", p_.inverse_mass);
    spheres.put("inverse_inertia", p_.inverse_inertia);
    spheres.put("damping_work", p_.damping_work);
    spheres.put("clamp", p_.clamp);
    if (!ejected_.empty())
        spheres.put("ejected", ejected_);

    auto walls = out.group("walls");
    std::array<std::uint8_t, 6> active{};
    std::array<double, 6> position{}, velocity{}, force{}, stiffness{}, energy{};
    for (std::size_t w = 0; w < 6; ++w) {
        active[w] = walls_[w].active;
        position[w] = walls_[w].position;
        velocity[w] = walls_[w].velocity;
        force[w] = walls_[w].force;
        stiffness[w] = walls_[w].stiffness;
        energy[w] = walls_[w].energy;
    }
    walls.put("active", active);
    walls.put("position", position);
    walls.put("velocity", velocity);
    walls.put("force", force);
    walls.put("stiffness", stiffness);
    walls.put("energy", energy);
    walls.put("previous_force", wall_previous_force_);
    walls.put("previous_move", wall_previous_move_);
    walls.put("platen_velocity", platen_velocity_);
    walls.put("platen_reaction", platen_reaction_);
    walls.put("platen_previous_reaction", platen_previous_reaction_);
    walls.put("platen_previous_move", platen_previous_move_);
    walls.put("platen_displacement", platen_displacement_);

    auto counters = out.group("counters");
    counters.put("time", time_);
    counters.put("time_step", dt_);
    counters.put("time_step_previous", dt_previous_);
    counters.put("critical_time_step", dt_critical_);
    counters.put("steps", steps_);
    counters.put("next_time_step_update", next_time_step_update_);
    counters.put("boundary_work", boundary_work_);
    counters.put("mass_increase", mass_increase_);
    counters.put("inertia_scaled_spheres", inertia_scaled_);
    if (!ejected_.empty()) {
        counters.put("ejected_energy", ejected_energy_);
        counters.put("ejected_max_speed", ejected_max_speed_);
    }

    auto verlet = out.group("neighbours");
    verlet.put("reference_position", reference_position_);
    verlet.put("reference_wall_position", reference_wall_position_);
    verlet.put("near_walls", near_walls_);
    for (std::size_t w = 0; w < 6; ++w) {
        verlet.put(fmt::format("wall_{}_spheres", w), wall_contacts_[w].sphere);
        verlet.put(fmt::format("wall_{}_stiffened_counted", w),
                   wall_contacts_[w].stiffened_counted);
    }
    verlet.put("detection_active", detection_active_);
    verlet.put("dormant_gap", dormant_gap_);
    verlet.put("dormant_travel", dormant_travel_);
    verlet.put("max_displacement", max_displacement_);

    auto interactions = out.group("interactions");
    model_->save(interactions);
}

void Engine::restore(const StateReader& in) {
    if (!prepared_)
        throw std::logic_error("Engine::restore before prepare()");
    const std::size_t n = p_.size();
    const auto spheres = in.group("spheres");
    std::vector<std::int64_t> id;
    spheres.get("id", id, n);
    if (id != p_.id)
        throw InputError(in.file().path() + ": " + spheres.path("id") +
                         " are not this specimen's spheres in its order");
    spheres.get("position", p_.position, n);
    spheres.get("velocity", p_.velocity, n);
    spheres.get("angular_velocity", p_.angular_velocity, p_.has_rotations() ? n : 0);
    spheres.get("mass", p_.mass, n);
    spheres.get("inverse_mass", p_.inverse_mass, n);
    spheres.get("inverse_inertia", p_.inverse_inertia, n);
    spheres.get("damping_work", p_.damping_work, n);
    spheres.get("clamp", p_.clamp, n);
    ejected_.clear();
    ejected_energy_ = ejected_max_speed_ = 0;
    if (spheres.has("ejected"))
        spheres.get("ejected", ejected_, n);
    fit_free_spheres();

    const auto walls = in.group("walls");
    std::array<std::uint8_t, 6> active{};
    std::array<double, 6> position{}, velocity{}, force{}, stiffness{}, energy{};
    walls.get("active", active);
    walls.get("position", position);
    walls.get("velocity", velocity);
    walls.get("force", force);
    walls.get("stiffness", stiffness);
    walls.get("energy", energy);
    for (std::size_t w = 0; w < 6; ++w) {
        walls_[w].active = active[w] != 0;
        walls_[w].position = position[w];
        walls_[w].velocity = velocity[w];
        walls_[w].force = force[w];
        walls_[w].stiffness = stiffness[w];
        walls_[w].energy = energy[w];
    }
    walls.get("previous_force", wall_previous_force_);
    walls.get("previous_move", wall_previous_move_);
    walls.get("platen_velocity", platen_velocity_);
    walls.get("platen_reaction", platen_reaction_);
    walls.get("platen_previous_reaction", platen_previous_reaction_);
    walls.get("platen_previous_move", platen_previous_move_);
    walls.get("platen_displacement", platen_displacement_);

    const auto counters = in.group("counters");
    counters.get("time", time_);
    counters.get("time_step", dt_);
    counters.get("time_step_previous", dt_previous_);
    counters.get("critical_time_step", dt_critical_);
    counters.get("steps", steps_);
    counters.get("next_time_step_update", next_time_step_update_);
    counters.get("boundary_work", boundary_work_);
    counters.get("mass_increase", mass_increase_);
    counters.get("inertia_scaled_spheres", inertia_scaled_);
    if (!ejected_.empty()) {
        counters.get("ejected_energy", ejected_energy_);
        counters.get("ejected_max_speed", ejected_max_speed_);
    }

    const auto verlet = in.group("neighbours");
    verlet.get("reference_position", reference_position_, n);
    verlet.get("reference_wall_position", reference_wall_position_);
    verlet.get("near_walls", near_walls_, n);
    for (std::size_t w = 0; w < 6; ++w) {
        auto& c = wall_contacts_[w];
        verlet.get(fmt::format("wall_{}_spheres", w), c.sphere);
        verlet.get(fmt::format("wall_{}_stiffened_counted", w), c.stiffened_counted,
                   c.sphere.size());
    }
    verlet.get("detection_active", detection_active_);
    verlet.get("dormant_gap", dormant_gap_);
    verlet.get("dormant_travel", dormant_travel_);
    verlet.get("max_displacement", max_displacement_);

    model_->restore(in.group("interactions"));
    // The gather follows the restored interactions at the next step.
    gathered_version_ = ~std::uint64_t(0);

    // Indices that a damaged file could make point outside the arrays.
    const auto bad = [&](const std::string& what) {
        throw InputError(
            fmt::format("{}: {} of a specimen of {} spheres", in.file().path(), what, n));
    };
    const auto count = static_cast<std::int32_t>(n);
    for (auto c : p_.clamp)
        if (c > clamped_high)
            bad(spheres.path("clamp") + " holds an unknown code");
    for (const auto& c : wall_contacts_)
        if (!std::is_sorted(c.sphere.begin(), c.sphere.end()) ||
            (!c.sphere.empty() && (c.sphere.front() < 0 || c.sphere.back() >= count)))
            bad(verlet.path("wall_<w>_spheres") + " are not ascending sphere indices");
    // A sphere marked near a wall must be among its contacts (the time step indexes them).
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t w = 0; w < 6; ++w)
            if (((near_walls_[i] >> w) & 1u) &&
                !std::binary_search(wall_contacts_[w].sphere.begin(),
                                    wall_contacts_[w].sphere.end(), static_cast<std::int32_t>(i)))
                bad(verlet.path("near_walls") + " marks a sphere its wall's contacts do not hold");
    const auto& l = model_->list();
    for (std::size_t k = 0; k < l.size(); ++k)
        if (l.first[k] < 0 || l.first[k] >= l.second[k] || l.second[k] >= count ||
            (k > 0 && Pair{l.first[k - 1], l.second[k - 1]} >= Pair{l.first[k], l.second[k]}))
            bad("the interactions are not ascending pairs of spheres");
}

Eigen::Matrix3d Engine::stress_moment() const {
    const auto& l = model_->list();
    ChunkedSums sums(l.size(), 9);
#pragma omp parallel for schedule(static) if (l.size() >= min_parallel_items)
    for (std::size_t c = 0; c < sums.chunks(); ++c) {
        Eigen::Matrix3d chunk = Eigen::Matrix3d::Zero();
        for (std::size_t k = sums.begin(c); k < sums.end(c); ++k) {
            const Vec3 branch = p_.position[static_cast<std::size_t>(l.second[k])] -
                                p_.position[static_cast<std::size_t>(l.first[k])];
            chunk -= l.force[k] * branch.transpose();
        }
        std::copy(chunk.data(), chunk.data() + 9, sums.of(c));
    }
    Eigen::Matrix3d s;
    for (std::size_t c = 0; c < 9; ++c)
        s.data()[c] = sums.total(c);
    for (int w = 0; w < 6; ++w) {
        const auto& wall = walls_[static_cast<std::size_t>(w)];
        if (!wall.active)
            continue;
        const auto& contacts = wall_contacts_[static_cast<std::size_t>(w)];
        for (std::size_t j = 0; j < contacts.sphere.size(); ++j) {
            const auto i = static_cast<std::size_t>(contacts.sphere[j]);
            // Pushed back along −side at R − overlap from the centre.
            s(wall.axis, wall.axis) -=
                wall_contact_force(w, i) * (p_.radius[i] - wall_overlap(w, i));
        }
    }
    return 0.5 * (s + s.transpose());
}

void Engine::set_gauge_spheres(std::vector<std::int32_t> spheres) {
    gauges_ = StrainFit(p_.initial_position, std::move(spheres));
}

} // namespace tomodem::dem::engine
