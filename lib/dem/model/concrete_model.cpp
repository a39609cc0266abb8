// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/model/concrete_model.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/engine/chunked_sums.hpp"
#include "dem/engine/pair_kinematics.hpp"
#include "dem/engine/state_io.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace tomodem::dem::model {

using engine::Vec3;

namespace {

PairLaw make_law(const InteractionMaterial& m, laws::CohesionReading reading) {
    PairLaw l;
    l.shear_ratio = m.shear_normal_stiffness_ratio;
    l.kn2_ratio = m.compaction_stiffness_ratio;
    l.kn3_ratio = m.consolidation_stiffness_ratio;
    l.compaction_onset_strain = m.compaction_onset_strain;
    l.consolidation_strain = m.consolidation_strain;
    l.tensile_strength = m.tensile_strength;
    l.softening = m.softening;
    l.cohesion = m.cohesion;
    l.residual_cohesion = m.residual_cohesion;
    l.tan_link_friction = std::tan(m.link_friction_angle);
    l.tan_contact_friction = std::tan(m.contact_friction_angle);
    l.rolling_stiffness_ratio = m.rolling_stiffness_ratio;
    l.rolling_friction = m.rolling_friction;
    l.reading = reading;
    return l;
}

double interaction_cross_section(double ra, double rb) {
    const double r = std::min(ra, rb);
    return pi * r * r;
}

} // namespace

ConcreteModel::ConcreteModel(const ModelParameters& parameters, const engine::Particles& p,
                             const std::vector<engine::Pair>& links)
    : parameters_(parameters) {
    for (int t = 0; t < pair_type_count; ++t) {
        const auto& m = parameters.pair[static_cast<std::size_t>(t)];
        laws_[static_cast<std::size_t>(t)] = make_law(m, parameters.cohesion_reading);
        shear_ = shear_ || m.shear_normal_stiffness_ratio > 0;
        compaction_ = compaction_ || std::isfinite(m.compaction_onset_strain);
        breakable_ = breakable_ || std::isfinite(m.tensile_strength);
        rolling_ = rolling_ || (m.rolling_friction > 0 && m.shear_normal_stiffness_ratio > 0);
    }
    // A finite cohesion breaks links in shear even without a shear spring (a link pulled past
    // −C0 S / tan φ_i).
    for (const auto& m : parameters.pair)
        breakable_ = breakable_ || std::isfinite(m.cohesion);
    for (const auto& [a, b] : links) {
        const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
        append(a, b, link, (p.position[ib] - p.position[ia]).norm(), p);
    }
    sort_by_pair();
}

void ConcreteModel::append(std::int32_t a, std::int32_t b, InteractionState s, double d_ref,
                           const engine::Particles& p) {
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    const auto t = classify_pair(p.phase[ia], p.aggregate_id[ia], p.phase[ib], p.aggregate_id[ib]);
    const double area = interaction_cross_section(p.radius[ia], p.radius[ib]);
    list_.first.push_back(std::min(a, b));
    list_.second.push_back(std::max(a, b));
    list_.force.emplace_back(Vec3::Zero());
    list_.moment.emplace_back(Vec3::Zero());
    if (rolling_)
        list_.couple.emplace_back(Vec3::Zero());
    type_.push_back(t);
    state_.push_back(s);
    d_ref_.push_back(d_ref);
    kn_.push_back(parameters_.pair[t].micro_young_modulus * area / d_ref);
    area_.push_back(area);
    delta_max_.push_back(0);
    u_max_.push_back(0);
    shear_force_.emplace_back(Vec3::Zero());
    friction_work_.push_back(0);
    rupture_release_.push_back(0);
    compaction_before_rupture_.push_back(0);
}

void ConcreteModel::sort_by_pair() {
    const std::size_t n = list_.size();
    for_each_column(*this, [&](const char*, const auto& v) {
        if (v.size() != n)
            throw std::logic_error("ConcreteModel: an interaction column was not appended");
    });
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return std::tie(list_.first[x], list_.second[x]) <
               std::tie(list_.first[y], list_.second[y]);
    });
    for_each_column(*this, [&](const char*, auto& v) {
        auto copy = v;
        for (std::size_t k = 0; k < n; ++k)
            v[k] = copy[order[k]];
    });
    ++version_;
}

engine::ForcePassEvents ConcreteModel::compute_forces(const engine::Particles& p, double dt) {
    if (shear_)
        return breakable_ ? (compaction_ ? compute<true, true, true>(p, dt)
                                         : compute<true, true, false>(p, dt))
                          : (compaction_ ? compute<true, false, true>(p, dt)
                                         : compute<true, false, false>(p, dt));
    return breakable_ ? (compaction_ ? compute<false, true, true>(p, dt)
                                     : compute<false, true, false>(p, dt))
                      : (compaction_ ? compute<false, false, true>(p, dt)
                                     : compute<false, false, false>(p, dt));
}

// Inlined into the force pass: as a call (never made there) it still changed the rounding of
// scenes without rolling resistance, in the results' last bits.
[[gnu::always_inline]] inline double ConcreteModel::roll(std::size_t k, const PairLaw& law,
                                                         const Vec3& normal, double fn,
                                                         const Vec3* w, const double* radius,
                                                         double dt) {
    Vec3& couple = list_.couple[k];
    const double previous_squared = couple.squaredNorm();
    if (!(fn > 0) && previous_squared == 0)
        return 0.0;
    const auto a = static_cast<std::size_t>(list_.first[k]);
    const auto b = static_cast<std::size_t>(list_.second[k]);
    // The previous couple carried into the current tangent plane and twisted with the pair (by
    // the mean spin about the normal), its magnitude kept, so that a rigid rotation leaves it as
    // it was relative to the pair.
    Vec3 carried = couple;
    if (previous_squared > 0) {
        const double twist = 0.5 * (w[a] + w[b]).dot(normal) * dt;
        carried += twist * normal.cross(couple) - couple.dot(normal) * normal;
        if (const double carried_squared = carried.squaredNorm(); carried_squared > 0)
            carried *= std::sqrt(previous_squared / carried_squared);
    }
    Vec3 increment = (w[b] - w[a]) * dt;
    increment -= increment.dot(normal) * normal;
    const auto r =
        laws::rolling_couple(law.rolling(kn_[k], radius[a], radius[b]), carried, increment, fn);
    couple = r.couple;
    return r.dissipated;
}

template <bool Shear, bool Breakable, bool Compaction>
engine::ForcePassEvents ConcreteModel::compute(const engine::Particles& p, double dt) {
    const auto n = static_cast<std::ptrdiff_t>(list_.size());
    const Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    const Vec3* w = p.has_rotations() ? p.angular_velocity.data() : nullptr;
    const double* radius = p.radius.data();
    // Spheres without rotations (the model driven without the engine) have zero spins.
    if (Shear && !w) {
        zero_spins_.assign(p.size(), Vec3::Zero());
        w = zero_spins_.data();
    }
    const auto flat = [](const Vec3* q) { return q ? q->data() : nullptr; };
    [[maybe_unused]] const engine::ShearSources sources{flat(x), flat(v), flat(w), radius};
    const bool rebase_sheared =
        parameters_.sheared_link_reference == model::ShearedLinkReference::touching_distance;
    // The normal force of a link that has just broken in shear, now a contact: from D_init, or
    // rebased to the touching distance where that is shorter, its compaction so far kept in the
    // books and its history continued from there (cp, cs become the contact's).
    const auto sheared_contact_force = [&](std::size_t k, const PairLaw& law,
                                           laws::CompressionParameters& cp,
                                           laws::CompressionState& cs, double distance) {
        double ref = d_ref_[k];
        const double touch = radius[static_cast<std::size_t>(list_.first[k])] +
                             radius[static_cast<std::size_t>(list_.second[k])];
        if (rebase_sheared && touch < ref) {
            const double before = laws::compression_dissipated_energy(cp, cs);
            cs.delta_max = std::max(0.0, cs.delta_max - (ref - touch));
            if constexpr (Compaction)
                cp = law.compression(kn_[k], touch);
            compaction_before_rupture_[k] += before - laws::compression_dissipated_energy(cp, cs);
            d_ref_[k] = ref = touch;
        }
        const double fn = laws::compression_force(cp, cs, ref - distance).force;
        delta_max_[k] = cs.delta_max;
        return fn;
    };
    bool broke = false, stiffened = false;
    // Blocks of engine::shear_lanes interactions at fixed places, whatever the thread count: the
    // shear kinematics of a block run as vector instructions, then the laws per interaction.
    constexpr std::ptrdiff_t lanes = engine::shear_lanes;
    const std::ptrdiff_t blocks = (n + lanes - 1) / lanes;
    // The same blocks on the same thread every step: their interactions' state stays in that
    // core's caches (handing blocks to whichever thread was free moved it between cores every
    // step, and two threads ran no faster than one).
#pragma omp parallel for schedule(static)                                                          \
    reduction(||                                                                                   \
              : broke, stiffened) if (list_.size() >= engine::min_parallel_items)
    for (std::ptrdiff_t block = 0; block < blocks; ++block) {
        const std::ptrdiff_t k0 = block * lanes;
        [[maybe_unused]] engine::ShearLanes sl;
        if constexpr (Shear) {
            // A full block reads the interaction arrays in place; the last one a padded copy,
            // whose padded lanes repeat its last interaction and whose results are not used.
            std::int32_t pad_a[lanes], pad_b[lanes];
            double pad_fs[3 * lanes];
            if (k0 + lanes <= n) {
                sl.a = list_.first.data() + k0;
                sl.b = list_.second.data() + k0;
                sl.shear_force = shear_force_[static_cast<std::size_t>(k0)].data();
            } else {
                for (std::ptrdiff_t j = 0; j < lanes; ++j) {
                    const auto k = static_cast<std::size_t>(std::min(k0 + j, n - 1));
                    pad_a[j] = list_.first[k];
                    pad_b[j] = list_.second[k];
                    for (int c = 0; c < 3; ++c)
                        pad_fs[3 * j + c] = shear_force_[k][c];
                }
                sl.a = pad_a;
                sl.b = pad_b;
                sl.shear_force = pad_fs;
            }
            engine::shear_kinematics(sl, sources, dt);
        }
        for (std::ptrdiff_t j = 0; j < std::min(lanes, n - k0); ++j) {
            const auto k = static_cast<std::size_t>(k0 + j);
            const PairLaw& law = laws_[type_[k]];
            engine::PairGeometry g{};
            if constexpr (Shear) {
                g.branch = {sl.branch[0][j], sl.branch[1][j], sl.branch[2][j]};
                g.normal = {sl.normal[0][j], sl.normal[1][j], sl.normal[2][j]};
                g.distance = sl.distance[j];
            } else {
                g = engine::pair_geometry(x[list_.first[k]], x[list_.second[k]]);
            }
            const double kn = kn_[k], d_ref = d_ref_[k];
            std::uint8_t st = state_[k];

            // Normal force, compression positive.
            laws::CompressionParameters cp{kn, kn, kn, INFINITY, INFINITY};
            if constexpr (Compaction)
                cp = law.compression(kn, d_ref);
            laws::CompressionState cs{delta_max_[k]};
            const double old_delta_max = cs.delta_max;
            double fn;
            laws::TensionParameters tp{};
            laws::LinkNormalState ls{};
            bool tensile_rupture = false;
            if (st == link) {
                if constexpr (!Breakable && !Compaction) {
                    fn = kn * (d_ref - g.distance);
                } else {
                    tp = law.tension(kn, area_[k]);
                    ls = {cs, {u_max_[k], false}};
                    const auto r = laws::link_normal_force(cp, tp, ls, d_ref, g.distance);
                    fn = r.force;
                    cs = ls.compression;
                    u_max_[k] = ls.tension.u_max;
                    tensile_rupture = r.broke;
                }
            } else {
                fn = laws::compression_force(cp, cs, d_ref - g.distance).force;
            }
            if constexpr (Compaction) {
                // The time step already counts K_N3 from 0.9 δ_cons on (tangent_stiffness); only a
                // jump across that margin within one update interval calls for an early update.
                stiffened =
                    stiffened || (old_delta_max <= laws::consolidation_margin * cp.delta_cons &&
                                  cs.delta_max > cp.delta_cons);
                delta_max_[k] = cs.delta_max;
            }
            if constexpr (Breakable) {
                if (tensile_rupture) {
                    st = broken_in_tension;
                    broke = true;
                    fn = 0;
                }
            }

            if constexpr (Breakable && !Shear) {
                // No shear force, but the envelope still applies: a link pulled past −C0 S / tan
                // φ_i has a negative shear strength and breaks in shear, as with a shear spring.
                if (st == link && laws::link_shear_strength(law.shear(kn, area_[k]), fn) < 0) {
                    const double before = laws::link_normal_stored_energy(cp, tp, ls, fn);
                    fn = sheared_contact_force(k, law, cp, cs, g.distance);
                    rupture_release_[k] += before - laws::compression_stored_energy(cp, cs, fn);
                    st = broken_in_shear;
                    broke = true;
                }
            }

            Vec3 force = fn * g.normal;
            if constexpr (Shear) {
                Vec3 fs = shear_force_[k];
                const double fs_squared = fs.squaredNorm();
                // A separated contact with no shear force has nothing to update.
                if (st == link || fn > 0 || fs_squared > 0) {
                    const double inv_radius_sum = sl.inv_radius_sum[j];
                    if (fs_squared > 0)
                        fs = {sl.rotated[0][j], sl.rotated[1][j], sl.rotated[2][j]};
                    const laws::ShearParameters sp = law.shear(kn, area_[k]);
                    const Vec3 rotated = fs;
                    fs -= sp.ks *
                          Vec3(sl.displacement[0][j], sl.displacement[1][j], sl.displacement[2][j]);
                    const double trial_squared = fs.squaredNorm();
                    if (st == link) {
                        if constexpr (Breakable) {
                            const double strength = laws::link_shear_strength(sp, fn);
                            if (strength < 0 || trial_squared > strength * strength) {
                                // Shear rupture: the link becomes a contact at D_init.
                                const double before =
                                    laws::link_normal_stored_energy(cp, tp, ls, fn) +
                                    laws::shear_stored_energy(sp, trial_squared);
                                fn = sheared_contact_force(k, law, cp, cs, g.distance);
                                const double limit = laws::contact_shear_strength(sp, fn);
                                const double trial = std::sqrt(trial_squared);
                                if (trial > limit)
                                    fs *= std::max(limit, 0.0) / trial;
                                rupture_release_[k] +=
                                    before - laws::compression_stored_energy(cp, cs, fn) -
                                    laws::shear_stored_energy(sp, fs.squaredNorm());
                                st = broken_in_shear;
                                broke = true;
                                force = fn * g.normal;
                            }
                        }
                    } else if (tensile_rupture) {
                        rupture_release_[k] += laws::shear_stored_energy(sp, trial_squared);
                        fs.setZero();
                    } else {
                        const double limit = laws::contact_shear_strength(sp, fn);
                        if (trial_squared > limit * limit) {
                            const auto rm = laws::shear_return_mapping(
                                std::sqrt(trial_squared), rotated.dot(fs), limit, sp.ks);
                            fs *= rm.scale;
                            friction_work_[k] += rm.dissipated;
                        }
                    }
                    shear_force_[k] = fs;
                    force += fs;
                    list_.moment[k] = inv_radius_sum * g.branch.cross(fs);
                }
                if (rolling_ && st != link && law.rolling_friction > 0)
                    friction_work_[k] += roll(k, law, g.normal, fn, w, radius, dt);
            }
            state_[k] = st;
            list_.force[k] = force;
        }
    }
    return {broke, stiffened};
}

double ConcreteModel::normal_force(const engine::Particles& p, std::size_t k) const {
    const auto a = static_cast<std::size_t>(list_.first[k]);
    const auto b = static_cast<std::size_t>(list_.second[k]);
    const double distance = (p.position[b] - p.position[a]).norm();
    const PairLaw& law = laws_[type_[k]];
    const auto cp = law.compression(kn_[k], d_ref_[k]);
    laws::CompressionState cs{delta_max_[k]};
    if (state_[k] == link) {
        laws::LinkNormalState ls{cs, {u_max_[k], false}};
        return laws::link_normal_force(cp, law.tension(kn_[k], area_[k]), ls, d_ref_[k], distance)
            .force;
    }
    return laws::compression_force(cp, cs, d_ref_[k] - distance).force;
}

double ConcreteModel::tensile_damage(std::size_t k) const {
    if (state_[k] == broken_in_tension)
        return 1.0;
    const auto tp = laws_[type_[k]].tension(kn_[k], area_[k]);
    if (!std::isfinite(tp.f_max))
        return 0.0;
    const double ue = laws::tension_elastic_limit(tp);
    const double ur = laws::tension_rupture_opening(tp);
    if (u_max_[k] <= ue)
        return 0.0;
    return ur > ue ? std::min(1.0, (u_max_[k] - ue) / (ur - ue)) : 1.0;
}

void ConcreteModel::tangent_stiffness(const engine::Particles& p, std::vector<double>& normal,
                                      std::vector<double>& shear,
                                      std::vector<double>& rolling) const {
    const std::size_t n = list_.size();
    normal.resize(n);
    shear.resize(n);
    rolling.resize(rolling_ ? n : 0);
#pragma omp parallel for schedule(static) if (n >= engine::min_parallel_items)
    for (std::size_t k = 0; k < n; ++k) {
        const PairLaw& law = laws_[type_[k]];
        const auto cp = law.compression(kn_[k], d_ref_[k]);
        // Links always carry; a contact carries while closer than its zero-force distance.
        bool carries = state_[k] == link;
        if (!carries) {
            const auto a = static_cast<std::size_t>(list_.first[k]);
            const auto b = static_cast<std::size_t>(list_.second[k]);
            const double distance = (p.position[b] - p.position[a]).norm();
            carries = distance < d_ref_[k] - laws::compression_plastic_closing(cp, {delta_max_[k]});
        }
        // The unloading slope of a consolidated interaction is K_N3; otherwise K_N bounds every
        // branch it can follow next (K_N2 < K_N, softening unloads with K_N). Counting K_N3 a
        // little before consolidation keeps the step safe until the next update.
        const double consolidated =
            delta_max_[k] > laws::consolidation_margin * cp.delta_cons ? cp.kn3 : cp.kn;
        normal[k] = carries ? std::max(consolidated, cp.kn) : 0.0;
        shear[k] = carries ? law.shear_ratio * kn_[k] : 0.0;
        if (rolling_) {
            const auto a = static_cast<std::size_t>(list_.first[k]);
            const auto b = static_cast<std::size_t>(list_.second[k]);
            rolling[k] = carries && state_[k] != link
                             ? law.rolling(kn_[k], p.radius[a], p.radius[b]).kr
                             : 0.0;
        }
    }
}

void ConcreteModel::add_contacts(const std::vector<engine::Pair>& pairs,
                                 const engine::Particles& p) {
    if (pairs.empty())
        return;
    for (const auto& [a, b] : pairs) {
        const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
        // Detection finds pairs before they touch; one that overlaps already keeps its overlap
        // (its reference is R_a + R_b), which a reference at the current distance would forgive.
        append(a, b, contact, p.radius[ia] + p.radius[ib], p);
    }
    sort_by_pair();
}

void ConcreteModel::remove_separated_contacts(const engine::Particles& p, double gap) {
    std::size_t out = 0;
    const std::size_t n = list_.size();
    auto keep = [&](std::size_t k) {
        if (state_[k] != contact || shear_force_[k].squaredNorm() > 0 ||
            (rolling_ && list_.couple[k].squaredNorm() > 0))
            return true;
        const auto a = static_cast<std::size_t>(list_.first[k]);
        const auto b = static_cast<std::size_t>(list_.second[k]);
        return (p.position[b] - p.position[a]).norm() - d_ref_[k] <= gap;
    };
    for (std::size_t k = 0; k < n; ++k) {
        if (!keep(k)) {
            retired_friction_ += friction_work_[k];
            retired_compaction_ +=
                compaction_before_rupture_[k] +
                laws::compression_dissipated_energy(laws_[type_[k]].compression(kn_[k], d_ref_[k]),
                                                    {delta_max_[k]});
            continue;
        }
        for_each_column(*this, [&](const char*, auto& v) { v[out] = v[k]; });
        ++out;
    }
    if (out == n)
        return;
    for_each_column(*this, [&](const char*, auto& v) { v.resize(out); });
    ++version_;
}

void ConcreteModel::save(const engine::StateWriter& out) const {
    for_each_column(*this, [&](const char* name, const auto& v) { out.put(name, v); });
    out.put("retired_friction", retired_friction_);
    out.put("retired_compaction", retired_compaction_);
}

void ConcreteModel::restore(const engine::StateReader& in) {
    std::vector<std::int32_t> first;
    in.get("first", first);
    for_each_column(*this, [&](const char* name, auto& v) { in.get(name, v, first.size()); });
    // The codes index the laws: a damaged file must not reach past them.
    for (std::size_t k = 0; k < first.size(); ++k)
        if (type_[k] >= pair_type_count || state_[k] > contact)
            throw InputError(in.file().path() + ": " + in.path("type") + " or " + in.path("state") +
                             " holds an unknown code");
    in.get("retired_friction", retired_friction_);
    in.get("retired_compaction", retired_compaction_);
    ++version_;
}

engine::InteractionMeasures ConcreteModel::measure(const engine::Particles& p) const {
    // In parallel over the force pass's shares of the interactions, which the threads' caches
    // hold: a serial pass would pull the other threads' shares over and back each history row.
    // The counts are sums of whole numbers in doubles, exact far beyond any list's size.
    engine::ChunkedSums sums(list_.size(), 8);
#pragma omp parallel for schedule(static) if (list_.size() >= engine::min_parallel_items)
    for (std::size_t c = 0; c < sums.chunks(); ++c) {
        double elastic = 0, friction = 0, compaction = 0, fracture = 0;
        double intact = 0, tension = 0, shear = 0, contacts = 0;
        for (std::size_t k = sums.begin(c); k < sums.end(c); ++k) {
            const PairLaw& law = laws_[type_[k]];
            const auto cp = law.compression(kn_[k], d_ref_[k]);
            const auto tp = law.tension(kn_[k], area_[k]);
            const laws::LinkNormalState ls{{delta_max_[k]},
                                           {u_max_[k], state_[k] == broken_in_tension}};
            const double fn = normal_force(p, k);
            elastic += state_[k] == link ? laws::link_normal_stored_energy(cp, tp, ls, fn)
                                         : laws::compression_stored_energy(cp, ls.compression, fn);
            if (law.shear_ratio > 0)
                elastic += 0.5 * shear_force_[k].squaredNorm() / (law.shear_ratio * kn_[k]);
            if (rolling_ && law.rolling_friction > 0) {
                const auto a = static_cast<std::size_t>(list_.first[k]);
                const auto b = static_cast<std::size_t>(list_.second[k]);
                elastic += laws::rolling_stored_energy(
                    law.rolling(kn_[k], p.radius[a], p.radius[b]), list_.couple[k].squaredNorm());
            }
            friction += friction_work_[k];
            compaction += compaction_before_rupture_[k] +
                          laws::compression_dissipated_energy(cp, ls.compression);
            if (state_[k] != contact && std::isfinite(tp.f_max))
                fracture += laws::tension_dissipated_energy(tp, ls.tension);
            fracture += rupture_release_[k];
            if (state_[k] == link) {
                intact += 1;
                continue;
            }
            tension += state_[k] == broken_in_tension;
            shear += state_[k] == broken_in_shear;
            contacts += fn > 0;
        }
        sums.store(c, {elastic, friction, compaction, fracture, intact, tension, shear, contacts});
    }
    engine::InteractionMeasures m;
    m.energies.elastic = sums.total(0);
    m.energies.friction = retired_friction_ + sums.total(1);
    m.energies.compaction = retired_compaction_ + sums.total(2);
    m.energies.fracture = sums.total(3);
    const auto whole = [&](std::size_t i) { return static_cast<std::int64_t>(sums.total(i)); };
    m.counts.links_intact = whole(4);
    m.counts.links_broken_tension = whole(5);
    m.counts.links_broken_shear = whole(6);
    m.counts.contacts = whole(7);
    return m;
}

} // namespace tomodem::dem::model
