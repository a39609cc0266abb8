// SPDX-License-Identifier: GPL-3.0-or-later
// The interaction model and the engine against closed forms: pair types and eq. 5, cohesive
// links (eq. 1 and the "auto" factor), the cell-grid search against brute force, objectivity of
// the shear law and of the rolling couple under rigid rotation, two spheres through every regime
// (rolling resistance included), a polydisperse chain, and the simple-cubic lattice modulus
// E = K_N / (2R).
#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/engine/engine.hpp"
#include "dem/engine/neighbour_grid.hpp"
#include "dem/model/cohesive_links.hpp"
#include "dem/model/concrete_model.hpp"
#include "dem/model/material_keys.hpp"
#include "dem/model/specimen.hpp"
#include "dem/simulation.hpp"
#include "test_packings.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;
using engine::Vec3;

namespace {

model::InteractionMaterial elastic_material(double e, double ks_ratio) {
    model::InteractionMaterial m;
    m.micro_young_modulus = e;
    m.shear_normal_stiffness_ratio = ks_ratio;
    return m;
}

model::ModelParameters uniform(const model::InteractionMaterial& m) {
    model::ModelParameters p;
    p.pair = {m, m, m};
    p.density = {2500, 2500, 2500};
    return p;
}

engine::Particles two_spheres(double ra, double rb, double d) {
    packing::Packing pk;
    pk.add({0, 0, 0}, ra);
    pk.add({d, 0, 0}, rb);
    pk.box.min = {-ra, -ra, -ra};
    pk.box.max = {d + rb, rb, rb};
    model::ModelParameters params = uniform(elastic_material(1e9, 0.3));
    auto s = model::build_specimen(pk, params, {});
    return s.particles;
}

/// Places sphere `i` at x with the chord velocity that brought it there over dt.
void move_to(engine::Particles& p, std::size_t i, const Vec3& x, double dt) {
    p.velocity[i] = (x - p.position[i]) / dt;
    p.position[i] = x;
}

/// Rotates the pair rigidly by 120° about a tilted axis through its centre, 1e-4 rad per step
/// (far more than a quasi-static run turns; the error per step is third order in the angle),
/// with a force pass each step; returns the rotation.
Eigen::AngleAxisd rotate_pair_rigidly(engine::Particles& p, model::ConcreteModel& model,
                                      double dt) {
    const Vec3 axis = Vec3(1, 2, 2).normalized();
    const Vec3 centre = 0.5 * (p.position[0] + p.position[1]);
    const Vec3 a0 = p.position[0] - centre, b0 = p.position[1] - centre;
    const double total = 2 * pi / 3;
    const int steps = static_cast<int>(total / 1e-4);
    for (int i = 1; i <= steps; ++i) {
        const Eigen::AngleAxisd r(total * i / steps, axis);
        move_to(p, 0, centre + r * a0, dt);
        move_to(p, 1, centre + r * b0, dt);
        p.angular_velocity[0] = p.angular_velocity[1] = axis * (total / steps / dt);
        model.compute_forces(p, dt);
    }
    return Eigen::AngleAxisd(total, axis);
}

} // namespace

TEST(PairTypes, ClassifyByPhaseAndAggregate) {
    using namespace model;
    EXPECT_EQ(classify_pair(1, -1, 1, -1), mortar_mortar);
    EXPECT_EQ(classify_pair(0, -1, 1, -1), mortar_mortar); // untagged counts as mortar
    EXPECT_EQ(classify_pair(2, 3, 2, 3), aggregate_aggregate);
    EXPECT_EQ(classify_pair(2, 3, 2, 4), interface); // two different aggregates
    EXPECT_EQ(classify_pair(1, -1, 2, 4), interface);
}

TEST(PairTypes, InterfaceMixesStiffnessByEq5AndDegradesStrength) {
    model::InteractionMaterial m = elastic_material(20e9, 0.2), a = elastic_material(60e9, 0.4);
    m.tensile_strength = 4e6;
    m.cohesion = 10e6;
    m.softening = 3;
    model::InterfaceOverrides o;
    o.degradation_factor = 2;
    const auto i = model::interface_material(m, a, o);
    // Per pair, K_N = E S / D: the harmonic mean of K_N is the harmonic mean of E_micro.
    EXPECT_NEAR(i.micro_young_modulus, 2 * 20e9 * 60e9 / 80e9, 1);
    const double ks = 2 * (0.2 * 20e9) * (0.4 * 60e9) / (0.2 * 20e9 + 0.4 * 60e9);
    EXPECT_NEAR(i.shear_normal_stiffness_ratio * i.micro_young_modulus, ks, 1);
    EXPECT_DOUBLE_EQ(i.tensile_strength, 2e6);
    EXPECT_DOUBLE_EQ(i.cohesion, 5e6);
    EXPECT_DOUBLE_EQ(i.softening, 3); // the mortar's
    o.value[model::material_key_index("tensile_strength")] = 1e6;
    EXPECT_DOUBLE_EQ(model::interface_material(m, a, o).tensile_strength, 1e6);
}

TEST(CohesiveLinks, FixedFactorLinksExactlyThePairsOfEq1) {
    const auto pk = test::jittered_fcc(3, 1e-3, 0.2, 0.2, 7);
    std::vector<Vec3> x;
    for (const auto& c : pk.position)
        x.emplace_back(c[0], c[1], c[2]);
    const double lambda = 1.2;
    const auto links = model::create_cohesive_links(x, pk.radius, lambda);
    std::vector<engine::Pair> brute;
    for (std::size_t a = 0; a < x.size(); ++a)
        for (std::size_t b = a + 1; b < x.size(); ++b)
            if (lambda * (pk.radius[a] + pk.radius[b]) >= (x[b] - x[a]).norm())
                brute.push_back({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b)});
    EXPECT_EQ(links.pairs, brute);
}

namespace {

model::CohesiveLinks auto_links(const packing::Packing& pk) {
    std::vector<Vec3> x;
    for (const auto& c : pk.position)
        x.emplace_back(c[0], c[1], c[2]);
    return model::create_cohesive_links(x, pk.radius, std::nullopt);
}

} // namespace

TEST(CohesiveLinks, AutoFactorGivesTwelveLinksPerSphereWithinItsBound) {
    const auto pk = test::jittered_fcc(5, 1e-3, 0.25, 0.3, 11);
    const auto links = auto_links(pk);
    EXPECT_NEAR(links.links_per_sphere, 12.0, 0.02);
    EXPECT_GT(links.cohesive_radius_factor, 1.0);
    EXPECT_LE(links.cohesive_radius_factor, model::largest_auto_factor);
    // The factor found is the one that, given explicitly, reproduces the same links.
    std::vector<Vec3> x;
    for (const auto& c : pk.position)
        x.emplace_back(c[0], c[1], c[2]);
    const auto again = model::create_cohesive_links(x, pk.radius, links.cohesive_radius_factor);
    EXPECT_EQ(again.pairs, links.pairs);
    EXPECT_THROW(model::create_cohesive_links(x, pk.radius, 0.9), InputError);
    // Spread apart, the spheres cannot have 12 links each within the bound: refused, not a
    // factor beyond it.
    for (auto& c : x)
        c *= 2.5;
    EXPECT_THROW(model::create_cohesive_links(x, pk.radius, std::nullopt), InputError);
}

TEST(CohesiveLinks, TheInteriorSpheresOfASmallSpecimenHaveMoreLinksThanItsMean) {
    // The boundary spheres lack the neighbours beyond the faces, so the mean of 12 over all
    // spheres gives the interior ones more, the more so the smaller the specimen: what the
    // report's interior_links_per_sphere shows (docs/model.md).
    const auto small = auto_links(test::jittered_fcc(5, 1e-3, 0.25, 0.3, 11));
    const auto large = auto_links(test::jittered_fcc(10, 1e-3, 0.25, 0.3, 12));
    EXPECT_GT(small.interior_spheres, 50u);
    EXPECT_LT(small.interior_spheres, 250u);
    EXPECT_GT(small.interior_links_per_sphere, 13.0);
    EXPECT_GT(large.interior_links_per_sphere, 12.3);
    EXPECT_LT(large.interior_links_per_sphere, small.interior_links_per_sphere);
    EXPECT_GT(small.cohesive_radius_factor, large.cohesive_radius_factor);
}

TEST(NeighbourGrid, MatchesBruteForceOnARadiusRatioOfTen) {
    const auto pk = test::bidisperse(8, 1e-4, 10, 3);
    ASSERT_GT(pk.size(), 1000u);
    ASSERT_GE(*std::max_element(pk.radius.begin(), pk.radius.end()) /
                  *std::min_element(pk.radius.begin(), pk.radius.end()),
              10.0);
    std::vector<Vec3> x;
    for (const auto& c : pk.position)
        x.emplace_back(c[0], c[1], c[2]);
    const double margin = 2e-5;
    const auto found = engine::find_close_pairs(x, pk.radius, 1.0, margin);
    std::vector<engine::Pair> brute;
    for (std::size_t a = 0; a < x.size(); ++a)
        for (std::size_t b = a + 1; b < x.size(); ++b)
            if ((x[b] - x[a]).norm() <= pk.radius[a] + pk.radius[b] + margin)
                brute.push_back({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b)});
    ASSERT_EQ(found.size(), brute.size());
    for (std::size_t k = 0; k < brute.size(); ++k)
        EXPECT_EQ(found[k].pair, brute[k]);
}

TEST(ConcreteModel, TwoSpheresFollowTheTensileLawToRupture) {
    auto p = two_spheres(1e-3, 0.5e-3, 1.5e-3);
    model::InteractionMaterial m = elastic_material(10e9, 0.0);
    m.tensile_strength = 2e6;
    m.softening = 2;
    model::ConcreteModel model(uniform(m), p, {{0, 1}});
    const double area = pi * 0.25e-6, d0 = 1.5e-3;
    const double kn = 10e9 * area / d0, fmax = 2e6 * area, ue = fmax / kn;
    EXPECT_NEAR(model.normal_stiffness(0), kn, 1e-9 * kn);
    const double dt = 1e-7;
    auto pull_to = [&](double u) {
        move_to(p, 1, {d0 + u, 0, 0}, dt);
        model.compute_forces(p, dt);
        return model.list().force[0][0]; // on the second sphere: negative in tension
    };
    EXPECT_NEAR(pull_to(0.5 * ue), -0.5 * fmax, 1e-9 * fmax); // force on b points to a
    EXPECT_NEAR(pull_to(ue), -fmax, 1e-9 * fmax);
    EXPECT_NEAR(pull_to(2 * ue), -0.5 * fmax, 1e-9 * fmax);
    EXPECT_EQ(model.state(0), model::link);
    const auto counted = [&](std::int64_t intact, std::int64_t tension, std::int64_t contacts) {
        const auto c = model.measure(p).counts;
        EXPECT_EQ(c.links_intact, intact);
        EXPECT_EQ(c.links_broken_tension, tension);
        EXPECT_EQ(c.links_broken_shear, 0);
        EXPECT_EQ(c.contacts, contacts);
    };
    counted(1, 0, 0);
    EXPECT_EQ(pull_to(3.01 * ue), 0.0);
    EXPECT_EQ(model.state(0), model::broken_in_tension);
    counted(0, 1, 0); // apart, it carries nothing
    // Back past D_init, the ex-link is a contact with the compression law.
    EXPECT_NEAR(pull_to(-0.5 * ue), 0.5 * fmax, 1e-9 * fmax);
    counted(0, 1, 1);
    const auto e = model.measure(p).energies;
    EXPECT_NEAR(e.fracture, 0.5 * fmax * 3 * ue, 1e-9 * fmax * ue);
}

TEST(ConcreteModel, TwoSpheresShearElasticallyThenBreakInShear) {
    auto p = two_spheres(1e-3, 1e-3, 2e-3);
    model::InteractionMaterial m = elastic_material(10e9, 0.25);
    m.tensile_strength = 1e7;
    m.cohesion = 2e6;
    m.link_friction_angle = 0.5;
    m.contact_friction_angle = 0.3;
    model::ConcreteModel model(uniform(m), p, {{0, 1}});
    const double area = pi * 1e-6, kn = 10e9 * area / 2e-3, ks = 0.25 * kn;
    const double dt = 1e-7;
    // Compress by δ, then shear along y in small increments.
    const double delta = 1e-7;
    move_to(p, 1, {2e-3 - delta, 0, 0}, dt);
    model.compute_forces(p, dt);
    const double fn = kn * delta;
    const double strength = 2e6 * area + fn * std::tan(0.5);
    const double us = 0.5 * strength / ks; // halfway to the envelope
    const int steps = 50;
    for (int i = 1; i <= steps; ++i) {
        move_to(p, 1, {2e-3 - delta, us * i / steps, 0}, dt);
        model.compute_forces(p, dt);
    }
    // In the pair's frame: the normal force follows the current distance, the shear force the
    // tangential travel.
    struct Local {
        double normal, shear, expected_normal;
    };
    auto local = [&] {
        const Vec3 d = p.position[1] - p.position[0];
        const Vec3 n = d.normalized();
        const Vec3 f = model.list().force[0];
        return Local{f.dot(n), (f - f.dot(n) * n).norm(), kn * (2e-3 - d.norm())};
    };
    Local l = local();
    EXPECT_NEAR(l.normal, l.expected_normal, 1e-9 * fn);
    EXPECT_NEAR(l.shear, ks * us, 1e-4 * ks * us);
    EXPECT_EQ(model.state(0), model::link);
    for (int i = 1; i <= steps; ++i) {
        move_to(p, 1, {2e-3 - delta, us + 1.2 * us * i / steps, 0}, dt);
        model.compute_forces(p, dt);
    }
    EXPECT_EQ(model.state(0), model::broken_in_shear);
    // The contact keeps its normal force and is cut to the contact envelope F_N tan φ_c.
    l = local();
    EXPECT_NEAR(l.normal, l.expected_normal, 1e-9 * fn);
    EXPECT_NEAR(l.shear, l.normal * std::tan(0.3), 1e-9 * fn);
}

TEST(ConcreteModel, ShearForceIsObjectiveUnderRigidRotation) {
    auto p = two_spheres(1e-3, 0.7e-3, 1.7e-3);
    ASSERT_TRUE(p.angular_velocity.empty());
    p.angular_velocity.assign(2, Vec3::Zero());
    model::InteractionMaterial m = elastic_material(10e9, 0.3);
    model::ConcreteModel model(uniform(m), p, {{0, 1}});
    const double dt = 1e-7;
    // Load the link obliquely (normal and shear), then hold.
    const Vec3 xb0 = p.position[1];
    for (int i = 1; i <= 20; ++i) {
        move_to(p, 1, xb0 + Vec3(-2e-8, 3e-8, -1e-8) * (i / 20.0), dt);
        model.compute_forces(p, dt);
    }
    const Vec3 f0 = model.list().force[0];
    ASSERT_GT(std::hypot(f0[1], f0[2]), 1e-3 * std::abs(f0[0]));
    const Eigen::AngleAxisd r = rotate_pair_rigidly(p, model, dt);
    const Vec3 expected = r * f0;
    EXPECT_LT((model.list().force[0] - expected).norm(), 1e-4 * f0.norm());
}

namespace {

model::InteractionMaterial rolling_material() {
    model::InteractionMaterial m = elastic_material(10e9, 0.3);
    m.contact_friction_angle = 0.5;
    m.rolling_stiffness_ratio = 1.0;
    m.rolling_friction = 0.2;
    return m;
}

} // namespace

TEST(ConcreteModel, AContactResistsRollingUpToItsBoundAndALinkDoesNot) {
    const double ra = 1e-3, rb = 0.7e-3, dt = 1e-7, delta = 1e-7;
    // Frictionless contacts: the spin slides the contact point without a shear force, so the
    // friction energy below is the rolling slip's alone.
    auto m = rolling_material();
    m.contact_friction_angle = 0;
    const double kn = 10e9 * pi * rb * rb / (ra + rb);
    const auto rp = laws::rolling_parameters(1.0, 0.2, 0.3 * kn, ra, rb);
    const double fn = kn * delta, limit = rp.limit_lever * fn;
    for (const bool linked : {false, true}) {
        auto p = two_spheres(ra, rb, ra + rb);
        p.angular_velocity.assign(2, Vec3::Zero());
        model::ConcreteModel model(uniform(m), p, {});
        if (linked)
            model = model::ConcreteModel(uniform(m), p, {{0, 1}});
        else
            model.add_contacts({{0, 1}}, p);
        ASSERT_EQ(model.list().couple.size(), 1u);
        move_to(p, 1, {ra + rb - delta, 0, 0}, dt);
        model.compute_forces(p, dt);
        // Sphere b rolls about z, a held: halfway to the bound, then twice past it.
        const double band = limit / rp.kr;
        const int steps = 50;
        p.velocity.assign(2, Vec3::Zero());
        p.angular_velocity[1] = Vec3(0, 0, 0.5 * band / (steps * dt));
        for (int i = 0; i < steps; ++i)
            model.compute_forces(p, dt);
        const Vec3 half = model.list().couple[0];
        p.angular_velocity[1] *= 4;
        for (int i = 0; i < steps; ++i)
            model.compute_forces(p, dt);
        if (linked) {
            // The paper's links carry no couple: only contacts resist rolling.
            EXPECT_EQ(model.list().couple[0].norm(), 0.0);
            continue;
        }
        EXPECT_NEAR((half - Vec3(0, 0, -0.5 * limit)).norm(), 0.0, 1e-6 * limit);
        EXPECT_NEAR((model.list().couple[0] - Vec3(0, 0, -limit)).norm(), 0.0, 1e-9 * limit);
        // Rolling past the band dissipates |M| θ (1.5 bands of the 2.5 turned).
        EXPECT_NEAR(model.measure(p).energies.friction, 1.5 * band * limit, 1e-6 * band * limit);
        // A spin about the normal is a twist, which the couple does not resist: it only turns
        // with the pair, by the mean spin (half of b's).
        const Vec3 before = model.list().couple[0];
        p.angular_velocity[1] = Vec3(band / (steps * dt), 0, 0);
        for (int i = 0; i < steps; ++i)
            model.compute_forces(p, dt);
        const Vec3 turned = Eigen::AngleAxisd(0.5 * band, Vec3::UnitX()) * before;
        EXPECT_NEAR((model.list().couple[0] - turned).norm(), 0.0, 1e-6 * limit);
    }
}

TEST(ConcreteModel, RollingCoupleIsObjectiveUnderRigidRotation) {
    auto p = two_spheres(1e-3, 0.7e-3, 1.7e-3);
    p.angular_velocity.assign(2, Vec3::Zero());
    model::ConcreteModel model(uniform(rolling_material()), p, {});
    model.add_contacts({{0, 1}}, p);
    const double dt = 1e-7;
    move_to(p, 1, {1.7e-3 - 1e-7, 0, 0}, dt);
    model.compute_forces(p, dt);
    // An elastic couple about an oblique tangential axis.
    p.velocity.assign(2, Vec3::Zero());
    p.angular_velocity[1] = Vec3(0, 1, 2) * 1e-2;
    for (int i = 0; i < 20; ++i)
        model.compute_forces(p, dt);
    const Vec3 m0 = model.list().couple[0];
    ASSERT_GT(m0.norm(), 0.0);
    const Vec3 expected = rotate_pair_rigidly(p, model, dt) * m0;
    EXPECT_LT((model.list().couple[0] - expected).norm(), 1e-4 * m0.norm());
}

TEST(Engine, PolydisperseChainCarriesTheSeriesForce) {
    // Six spheres on the x axis, touching, radii varying: links in series.
    packing::Packing pk;
    const std::vector<double> r = {1e-3, 0.6e-3, 1.3e-3, 0.8e-3, 1e-3, 0.5e-3};
    double x = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        x += i == 0 ? r[0] : r[i - 1] + r[i];
        pk.add({x, 0, 0}, r[i]);
    }
    pk.box.min = {0, -1.3e-3, -1.3e-3};
    pk.box.max = {x + r.back(), 1.3e-3, 1.3e-3};
    const auto params = uniform(elastic_material(20e9, 0.0));
    auto spec = model::build_specimen(pk, params, {});
    auto& p = spec.particles;
    std::vector<engine::Pair> links;
    double compliance = 0;
    for (int i = 0; i + 1 < static_cast<int>(r.size()); ++i) {
        links.push_back({i, i + 1});
        const double rmin =
            std::min(r[static_cast<std::size_t>(i)], r[static_cast<std::size_t>(i) + 1]);
        const double d = r[static_cast<std::size_t>(i)] + r[static_cast<std::size_t>(i) + 1];
        compliance += d / (20e9 * pi * rmin * rmin);
    }
    // Clamp the end spheres (by packing id) to platens along x.
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.id[i] == 0)
            p.clamp[i] = engine::clamped_low;
        if (p.id[i] == 5)
            p.clamp[i] = engine::clamped_high;
    }
    // Link pairs refer to the engine's order of spheres.
    std::vector<std::int32_t> index_of(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        index_of[static_cast<std::size_t>(p.id[i])] = static_cast<std::int32_t>(i);
    for (auto& l : links) {
        l = {index_of[static_cast<std::size_t>(l.first)],
             index_of[static_cast<std::size_t>(l.second)]};
        if (l.first > l.second)
            std::swap(l.first, l.second);
    }
    auto model = std::make_unique<model::ConcreteModel>(params, p, links);
    engine::EngineOptions o;
    o.loading_axis = 0;
    o.verlet_skin = 1e-4;
    o.damping = 0.5;
    engine::Engine eng(p, std::move(model), o);
    const double shortening = 1e-6;
    eng.step(false);
    const double v = 0.5 * shortening / (2000 * eng.time_step());
    eng.platen_velocity() = {v, -v};
    while (eng.platen_displacement()[0] < 0.5 * shortening)
        eng.step(false);
    eng.platen_velocity() = {0, 0};
    const double moved = eng.platen_displacement()[0] - eng.platen_displacement()[1];
    for (int i = 0; i < 20000; ++i)
        eng.step(false);
    const double expected = moved / compliance;
    for (std::size_t k = 0; k < eng.model().list().size(); ++k)
        EXPECT_NEAR(eng.model().list().force[k].norm(), expected, 1e-4 * expected) << k;
    EXPECT_NEAR(eng.platen_reaction()[1], expected, 1e-4 * expected);
}

TEST(Lattice, SimpleCubicModulusIsKnOverTwoR) {
    const double r = 1e-3, e_micro = 30e9;
    const auto pk = test::simple_cubic(6, 6, 6, r);
    Scene scene;
    scene.parameters = uniform(elastic_material(e_micro, 0.0));
    scene.cohesive_radius_factor = 1.05; // nearest neighbours only
    scene.loading.type = loading::LoadingType::uniaxial_compression;
    scene.loading.stop_axial_strain = 2e-4;
    // K_N = E_micro π r² / (2r); quasi-static: the loading lasts many wave transits.
    const double kn = e_micro * pi * r / 2;
    const double mass = 2500 / (pi / 6) * sphere_volume(r);
    const double transit = 6 / std::sqrt(kn / mass);
    scene.loading.axial_strain_rate = 2e-4 / (300 * transit);
    scene.output.history_interval = 50;
    auto sim = prepare(scene, pk);
    EXPECT_NEAR(sim.links.links_per_sphere, 2.0 * 3 * 5 * 36 / 216, 1e-12);
    std::vector<loading::HistoryRecord> h;
    loading::RunCallbacks cb;
    cb.history = [&](const loading::HistoryRecord& rec) { h.push_back(rec); };
    sim.protocol->run(scene.output, cb);
    ASSERT_GT(h.size(), 10u);
    // Secant modulus between 50 % and 100 % of the run.
    const auto& a = h[h.size() / 2];
    const auto& b = h.back();
    const double modulus =
        (b.stress_walls[2] - a.stress_walls[2]) / (b.strain_gauges[2] - a.strain_gauges[2]);
    EXPECT_NEAR(modulus, kn / (2 * r), 0.01 * kn / (2 * r));
    const double internal =
        (b.stress_internal[2] - a.stress_internal[2]) / (b.strain_gauges[2] - a.strain_gauges[2]);
    EXPECT_NEAR(internal, kn / (2 * r), 0.01 * kn / (2 * r));
}

TEST(Engine, UnlinkedSpheresCollideAsALinearContact) {
    // Two equal spheres, not linked, approach head-on, touch, and bounce off: with no damping
    // the peak force is v_rel √(μ K_N) and the velocities reverse.
    const double r = 1e-3, e = 1e9, v = 0.05;
    auto p = two_spheres(r, r, 2.6 * r);
    auto params = uniform(elastic_material(e, 0.0));
    auto model = std::make_unique<model::ConcreteModel>(params, p, std::vector<engine::Pair>{});
    p.velocity[0] = {v, 0, 0};
    p.velocity[1] = {-v, 0, 0};
    engine::EngineOptions o;
    o.damping = 0;
    o.verlet_skin = 0.3 * r;
    o.time_step_safety = 0.05; // resolve the contact's half period (π √(μ/K)) in ~40 steps
    engine::Engine eng(p, std::move(model), o);
    const double kn = e * pi * r * r / (2 * r), mu = 0.5 * eng.particles().mass[0];
    double peak = 0;
    bool touched = false;
    for (int i = 0; i < 200000; ++i) {
        eng.step(false);
        const auto& l = eng.model().list();
        if (l.size() == 1)
            peak = std::max(peak, l.force[0].norm());
        touched = touched || peak > 0;
        if (touched && eng.particles().velocity[0][0] < 0 && l.force[0].norm() == 0)
            break;
    }
    ASSERT_TRUE(eng.contact_detection_active());
    EXPECT_NEAR(peak, 2 * v * std::sqrt(mu * kn), 0.01 * 2 * v * std::sqrt(mu * kn));
    EXPECT_NEAR(eng.particles().velocity[0][0], -v, 0.01 * v);
    EXPECT_NEAR(eng.particles().velocity[1][0], v, 0.01 * v);
}

TEST(Engine, AContactFoundOverlappedKeepsItsOverlap) {
    // Two unlinked spheres that start overlapping by 2 % of their radii: the contact's reference
    // is R_a + R_b, so they push each other apart with K_N times the overlap from the first step.
    const double r = 1e-3, e = 1e9, overlap = 0.04 * r;
    auto p = two_spheres(r, r, 2 * r - overlap);
    auto params = uniform(elastic_material(e, 0.0));
    auto model = std::make_unique<model::ConcreteModel>(params, p, std::vector<engine::Pair>{});
    engine::EngineOptions o;
    o.damping = 0;
    o.verlet_skin = 0.3 * r;
    engine::Engine eng(p, std::move(model), o);
    eng.step(false);
    ASSERT_TRUE(eng.contact_detection_active());
    const auto& l = eng.model().list();
    ASSERT_EQ(l.size(), 1u);
    const double kn = e * M_PI * r * r / (2 * r);
    EXPECT_NEAR(l.force[0].norm(), kn * overlap, 1e-3 * kn * overlap);
}
