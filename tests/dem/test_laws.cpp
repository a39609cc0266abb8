// SPDX-License-Identifier: GPL-3.0-or-later
// The pure laws of lib/dem/laws: every branch loaded and unloaded, continuity at each switch,
// the unloading slopes, and the energy identity work = stored + dissipated along arbitrary paths.
#include "dem/laws/link_normal.hpp"
#include "dem/laws/normal_compression.hpp"
#include "dem/laws/rolling_resistance.hpp"
#include "dem/laws/shear_mohr_coulomb.hpp"
#include "dem/laws/tension_softening.hpp"
#include "dem/laws/wall_contact.hpp"

#include <Eigen/Core>
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace tomodem::dem::laws;

namespace {

// A link of K_N = 1e7 N/m with D_init = 1e-3 m: ε_el = 1 %, ε_cons = 4 %.
CompressionParameters compression() {
    return {1e7, 3e6, 5e7, 1e-5, 4e-5};
}

double slope(const CompressionParameters& p, double delta, double h = 1e-9) {
    return (compression_envelope(p, delta + h) - compression_envelope(p, delta - h)) / (2 * h);
}

} // namespace

TEST(CompressionLaw, EnvelopeHasTheThreeSlopesAndIsContinuous) {
    const auto p = compression();
    EXPECT_NEAR(slope(p, 0.5e-5), p.kn, 1e-3 * p.kn);
    EXPECT_NEAR(slope(p, 2e-5), p.kn2, 1e-3 * p.kn2);
    EXPECT_NEAR(slope(p, 6e-5), p.kn3, 1e-3 * p.kn3);
    for (double sw : {p.delta_el, p.delta_cons}) {
        const double below = compression_envelope(p, sw * (1 - 1e-12));
        const double above = compression_envelope(p, sw * (1 + 1e-12));
        EXPECT_NEAR(below, above, 1e-9 * std::abs(below));
    }
    EXPECT_DOUBLE_EQ(compression_envelope(p, p.delta_el), p.kn * p.delta_el);
}

TEST(CompressionLaw, ElasticBranchIsReversible) {
    const auto p = compression();
    CompressionState s;
    compression_force(p, s, 0.8 * p.delta_el);
    EXPECT_DOUBLE_EQ(compression_force(p, s, 0.4 * p.delta_el).force, 0.4 * p.kn * p.delta_el);
    EXPECT_EQ(compression_plastic_closing(p, s), 0.0);
    EXPECT_EQ(compression_dissipated_energy(p, s), 0.0);
}

TEST(CompressionLaw, CompactionUnloadsWithKnAndKeepsAPermanentClosing) {
    const auto p = compression();
    CompressionState s;
    const double dmax = 2.5e-5; // on the K_N2 branch
    const double fmax = compression_force(p, s, dmax).force;
    const double h = 1e-8;
    const double f1 = compression_force(p, s, dmax - h).force;
    EXPECT_NEAR((fmax - f1) / h, p.kn, 1e-6 * p.kn);
    const double dp = dmax - fmax / p.kn;
    EXPECT_NEAR(compression_plastic_closing(p, s), dp, 1e-15);
    EXPECT_EQ(compression_force(p, s, 0.9 * dp).force, 0.0);
    EXPECT_EQ(s.delta_max, dmax); // unloading leaves the history alone
    // Reloading rejoins the envelope at δ_max without a jump, then follows it.
    EXPECT_NEAR(compression_force(p, s, dmax - 1e-15).force, fmax, 1e-6 * fmax);
    EXPECT_NEAR(compression_force(p, s, dmax + 1e-6).force, compression_envelope(p, dmax + 1e-6),
                1e-9 * fmax);
}

TEST(CompressionLaw, ConsolidatedStateUnloadsWithKn3) {
    const auto p = compression();
    CompressionState s;
    const double dmax = 6e-5;
    const double fmax = compression_force(p, s, dmax).force;
    const double h = 1e-9;
    const auto r = compression_force(p, s, dmax - h);
    EXPECT_NEAR((fmax - r.force) / h, p.kn3, 1e-6 * p.kn3);
    EXPECT_EQ(r.stiffness, p.kn3);
    EXPECT_NEAR(compression_plastic_closing(p, s), dmax - fmax / p.kn3, 1e-15);
}

TEST(CompressionLaw, WorkEqualsStoredPlusDissipatedAlongACyclicPath) {
    const auto p = compression();
    CompressionState s;
    // Load into K_N2, unload past zero force, reload into K_N3, unload, reload further.
    const std::vector<double> turns = {0, 3e-5, 0, 5e-5, 1e-5, 8e-5, 2e-5, 9e-5};
    double work = 0, delta = 0, force = 0;
    const int sub = 20000;
    for (std::size_t t = 1; t < turns.size(); ++t) {
        for (int i = 1; i <= sub; ++i) {
            const double d = turns[t - 1] + (turns[t] - turns[t - 1]) * i / sub;
            const double f = compression_force(p, s, d).force;
            work += 0.5 * (f + force) * (d - delta);
            delta = d;
            force = f;
            if (i % 1000 == 0) {
                const double balance =
                    compression_stored_energy(p, s, f) + compression_dissipated_energy(p, s);
                ASSERT_NEAR(work, balance, 1e-6 * compression_envelope_work(p, 9e-5))
                    << "segment " << t << " step " << i;
            }
        }
    }
    EXPECT_GT(compression_dissipated_energy(p, s), 0.0);
}

TEST(CompressionLaw, NoCompactionMeansLinearElastic) {
    CompressionParameters p{1e7, 1e7, 1e7, INFINITY, INFINITY};
    CompressionState s;
    EXPECT_DOUBLE_EQ(compression_force(p, s, 1e-3).force, 1e4);
    EXPECT_DOUBLE_EQ(compression_force(p, s, 5e-4).force, 5e3);
    EXPECT_EQ(compression_dissipated_energy(p, s), 0.0);
}

namespace {

TensionParameters tension(double zeta) {
    return {1e7, 30.0, zeta}; // u_e = 3 µm
}

} // namespace

// A sphere of R = 1 mm against a wall of k_w = 1e7 N/m, K_N3/K_N = 20, ε_cons = 4 %.
TEST(WallContactLaw, StiffensPastConsolidationContinuouslyAndElastically) {
    const WallContactLaw law{20, 0.04};
    const double k = 1e7, r = 1e-3, h_cons = 4e-5;
    EXPECT_EQ(wall_contact_force(law, k, r, -1e-6).force, 0.0);
    EXPECT_EQ(wall_contact_force(law, k, r, -1e-6).stiffness, 0.0);
    EXPECT_DOUBLE_EQ(wall_contact_force(law, k, r, 0.5 * h_cons).force, k * 0.5 * h_cons);
    // Continuous at h_cons, with the two slopes on either side.
    const double d = 1e-12;
    EXPECT_NEAR(wall_contact_force(law, k, r, h_cons + d).force,
                wall_contact_force(law, k, r, h_cons - d).force, 1e-6 * k * h_cons);
    for (double h : {0.3 * h_cons, 2.5 * h_cons}) {
        const double numeric = (wall_contact_force(law, k, r, h + 1e-10).force -
                                wall_contact_force(law, k, r, h - 1e-10).force) /
                               2e-10;
        EXPECT_NEAR(wall_contact_force(law, k, r, h).stiffness, numeric, 1e-5 * numeric) << h;
    }
    EXPECT_DOUBLE_EQ(wall_contact_force(law, k, r, 3 * h_cons).stiffness, 20 * k);
    // Elastic: the energy is the work along the path, whichever way it went (trapezoid rule on
    // a fine path in, out and back in).
    std::vector<double> path;
    for (int i = 0; i <= 3000; ++i)
        path.push_back(3 * h_cons * i / 3000.0);
    for (int i = 3000; i >= 1000; --i)
        path.push_back(3 * h_cons * i / 3000.0);
    double work = 0;
    for (std::size_t i = 1; i < path.size(); ++i)
        work += 0.5 *
                (wall_contact_force(law, k, r, path[i]).force +
                 wall_contact_force(law, k, r, path[i - 1]).force) *
                (path[i] - path[i - 1]);
    const double energy = wall_contact_force(law, k, r, path.back()).energy;
    EXPECT_NEAR(work, energy, 1e-5 * energy);
    // The time step counts the stiffened slope from the links' margin on, not only past h_cons.
    EXPECT_EQ(wall_contact_time_step_stiffness(law, k, r, 0.85 * h_cons), k);
    EXPECT_EQ(wall_contact_time_step_stiffness(law, k, r, 0.95 * h_cons), 20 * k);
}

TEST(WallContactLaw, WithoutConsolidationIsLinear) {
    const WallContactLaw law;
    EXPECT_FALSE(law.stiffens());
    EXPECT_TRUE((WallContactLaw{20, 0.04}.stiffens()));
    for (double h : {1e-6, 1e-4, 1e-3})
        EXPECT_DOUBLE_EQ(wall_contact_force(law, 1e7, 1e-3, h).force, 1e7 * h);
}

TEST(TensionLaw, ElasticThenSofteningThenRupture) {
    const auto p = tension(2.0);
    const double ue = 3e-6, ur = 9e-6;
    EXPECT_DOUBLE_EQ(tension_elastic_limit(p), ue);
    EXPECT_DOUBLE_EQ(tension_rupture_opening(p), ur);
    TensionState s;
    EXPECT_DOUBLE_EQ(tension_force(p, s, 0.5 * ue), 15.0);
    EXPECT_NEAR(tension_force(p, s, ue), 30.0, 1e-9);
    // Continuous at the peak and softening with slope K_N / ζ.
    EXPECT_NEAR(tension_force(p, s, ue * (1 + 1e-9)), 30.0, 1e-6);
    const double f1 = tension_force(p, s, 5e-6), f2 = tension_force(p, s, 6e-6);
    EXPECT_NEAR((f1 - f2) / 1e-6, p.kn / p.zeta, 1e-6 * p.kn);
    EXPECT_FALSE(s.broken);
    EXPECT_NEAR(tension_force(p, s, ur * (1 - 1e-9)), 0.0, 1e-6);
    EXPECT_EQ(tension_force(p, s, ur * (1 + 1e-9)), 0.0);
    EXPECT_TRUE(s.broken);
    EXPECT_EQ(tension_force(p, s, 0.5 * ue), 0.0); // broken for good
    EXPECT_NEAR(tension_dissipated_energy(p, s), 0.5 * 30.0 * ur, 1e-15);
}

TEST(TensionLaw, UnloadingFromSofteningFollowsKnToAPermanentOpening) {
    const auto p = tension(2.0);
    TensionState s;
    const double ustar = 6e-6;
    const double fstar = tension_force(p, s, ustar);
    EXPECT_NEAR(fstar, 15.0, 1e-9);
    const double f = tension_force(p, s, ustar - 1e-7);
    EXPECT_NEAR((fstar - f) / 1e-7, p.kn, 1e-6 * p.kn); // parallel to the elastic branch
    const double u0 = ustar - fstar / p.kn;
    EXPECT_NEAR(tension_permanent_opening(p, s), u0, 1e-18);
    EXPECT_EQ(tension_force(p, s, 0.5 * u0), 0.0);
    // Reloading climbs back to (u*, F*) and continues on the softening branch.
    EXPECT_NEAR(tension_force(p, s, ustar), fstar, 1e-9);
    EXPECT_NEAR(tension_force(p, s, 7e-6), tension_envelope(p, 7e-6), 1e-9);
}

TEST(TensionLaw, ZeroZetaIsBrittle) {
    const auto p = tension(0.0);
    TensionState s;
    EXPECT_NEAR(tension_force(p, s, 3e-6), 30.0, 1e-9);
    EXPECT_EQ(tension_force(p, s, 3.0001e-6), 0.0);
    EXPECT_TRUE(s.broken);
    EXPECT_NEAR(tension_dissipated_energy(p, s), 0.5 * 30.0 * 3e-6, 1e-15);
}

TEST(TensionLaw, WorkEqualsStoredPlusDissipated) {
    const auto p = tension(1.5);
    TensionState s;
    const std::vector<double> turns = {0, 4e-6, 1e-6, 5.5e-6, 2e-6, 8e-6};
    double work = 0, u = 0, force = 0;
    const int sub = 20000;
    for (std::size_t t = 1; t < turns.size(); ++t)
        for (int i = 1; i <= sub; ++i) {
            const double x = turns[t - 1] + (turns[t] - turns[t - 1]) * i / sub;
            const double f = tension_force(p, s, std::max(x, tension_permanent_opening(p, s)));
            work += 0.5 * (f + force) * (x - u);
            u = x;
            force = f;
            if (i % 1000 == 0) {
                ASSERT_NEAR(work, tension_stored_energy(p, f) + tension_dissipated_energy(p, s),
                            1e-6 * 30.0 * 8e-6)
                    << "segment " << t;
            }
        }
    EXPECT_TRUE(s.broken);
}

TEST(LinkNormalLaw, ForceIsContinuousAndEnergyBalancesThroughCompactionAndSoftening) {
    const auto c = compression();
    const TensionParameters t{1e7, 40.0, 2.0};
    LinkNormalState s;
    const double d_init = 1e-3;
    // Closing δ = D_init − D: compact past δ_el, open into tension and soften, close again into
    // compaction, open to rupture.
    const std::vector<double> turns = {0, 3e-5, -8e-6, 4.5e-5, -2e-5};
    double work = 0, closing = 0, force = 0;
    const int sub = 40000;
    for (std::size_t k = 1; k < turns.size(); ++k)
        for (int i = 1; i <= sub; ++i) {
            const double x = turns[k - 1] + (turns[k] - turns[k - 1]) * i / sub;
            const auto r = link_normal_force(c, t, s, d_init, d_init - x);
            // No jump between neighbouring evaluations (the zero-force switch included).
            ASSERT_LT(std::abs(r.force - force),
                      1.01 * c.kn3 * std::abs(turns[k] - turns[k - 1]) / sub + 1e-9)
                << "segment " << k << " step " << i;
            work += 0.5 * (r.force + force) * (x - closing);
            closing = x;
            force = r.force;
            if (i % 2000 == 0) {
                const double dissipated = compression_dissipated_energy(c, s.compression) +
                                          tension_dissipated_energy(t, s.tension);
                ASSERT_NEAR(work, link_normal_stored_energy(c, t, s, r.force) + dissipated,
                            1e-6 * compression_envelope_work(c, 4.5e-5))
                    << "segment " << k << " step " << i;
            }
        }
    EXPECT_TRUE(s.tension.broken);
    EXPECT_GT(compression_dissipated_energy(c, s.compression), 0.0);
}

TEST(LinkNormalLaw, TensionAfterCompactionStartsFromThePlasticClosing) {
    const auto c = compression();
    const TensionParameters t{1e7, 40.0, 2.0};
    LinkNormalState s;
    const double d_init = 1e-3;
    link_normal_force(c, t, s, d_init, d_init - 3e-5);
    const double dp = compression_plastic_closing(c, s.compression);
    ASSERT_GT(dp, 0.0);
    // Just past the zero-force distance D_init − δ_p the link pulls with slope K_N.
    const double h = 1e-7;
    const auto r = link_normal_force(c, t, s, d_init, d_init - dp + h);
    EXPECT_NEAR(r.force, -c.kn * h, 1e-9 * c.kn * h);
}

TEST(ShearLaw, LinkAndContactEnvelopes) {
    ShearParameters p{1e6,           10.0,          2.0,
                      std::tan(0.6), std::tan(0.3), CohesionReading::contact_cohesion};
    EXPECT_DOUBLE_EQ(link_shear_strength(p, 0.0), 10.0);
    EXPECT_NEAR(link_shear_strength(p, 5.0), 10.0 + 5.0 * std::tan(0.6), 1e-12);
    EXPECT_NEAR(link_shear_strength(p, -5.0), 10.0 - 5.0 * std::tan(0.6), 1e-12);
    EXPECT_EQ(contact_shear_strength(p, -1.0), 0.0);
    EXPECT_EQ(contact_shear_strength(p, 0.0), 0.0);
    EXPECT_NEAR(contact_shear_strength(p, 5.0), 2.0 + 5.0 * std::tan(0.3), 1e-12);
}

TEST(ShearLaw, BilinearReadingBendsContinuouslyAtTheKnee) {
    // C1 > C0 and φ_c < φ_i: friction drops at high pressure.
    ShearParameters p{1e6,           10.0,          30.0,
                      std::tan(0.6), std::tan(0.3), CohesionReading::bilinear_link};
    const double knee = (10.0 - 30.0) / (std::tan(0.3) - std::tan(0.6));
    ASSERT_GT(knee, 0.0);
    EXPECT_NEAR(link_shear_strength(p, knee * (1 - 1e-12)),
                link_shear_strength(p, knee * (1 + 1e-12)), 1e-9);
    EXPECT_NEAR(link_shear_strength(p, 0.5 * knee), 10.0 + 0.5 * knee * std::tan(0.6), 1e-9);
    EXPECT_NEAR(link_shear_strength(p, 2 * knee), 30.0 + 2 * knee * std::tan(0.3), 1e-9);
    EXPECT_NEAR(contact_shear_strength(p, 5.0), 5.0 * std::tan(0.3), 1e-12); // no cohesion
}

TEST(ShearLaw, ReturnMappingScalesRadiallyAndDissipatesTheSlipWork) {
    const double ks = 1e6;
    const auto elastic = shear_return_mapping(3.0, 9.0, 5.0, ks);
    EXPECT_EQ(elastic.scale, 1.0);
    EXPECT_EQ(elastic.dissipated, 0.0);
    // Sliding at a constant limit: force 5 before, trial 6 → slip 1e-6 m at 5 N.
    const auto slide = shear_return_mapping(6.0, 5.0 * 6.0, 5.0, ks);
    EXPECT_NEAR(slide.scale, 5.0 / 6.0, 1e-15);
    EXPECT_NEAR(slide.dissipated, 5.0 * 1e-6, 1e-15);
    // The limit drops to zero with no motion: the whole stored energy is dissipated.
    const auto drop = shear_return_mapping(4.0, 16.0, 0.0, ks);
    EXPECT_EQ(drop.scale, 0.0);
    EXPECT_NEAR(drop.dissipated, 0.5 * 16.0 / ks, 1e-15);
}

TEST(ShearLaw, CyclicSlipUnderConstantNormalForceBalancesEnergy) {
    ShearParameters p{1e6, 0.0, 0.0, 0.0, 0.5, CohesionReading::contact_cohesion};
    const double fn = 10.0, limit = contact_shear_strength(p, fn);
    double fs = 0, u = 0, work = 0, dissipated = 0;
    const std::vector<double> turns = {0, 2e-5, -2e-5, 1e-5};
    const int sub = 4000;
    for (std::size_t t = 1; t < turns.size(); ++t)
        for (int i = 1; i <= sub; ++i) {
            const double x = turns[t - 1] + (turns[t] - turns[t - 1]) * i / sub;
            const double old = fs;
            double trial = fs - p.ks * (x - u); // force on b opposes b's displacement
            const auto rm = shear_return_mapping(std::abs(trial), old * trial, limit, p.ks);
            fs = trial * rm.scale;
            dissipated += rm.dissipated;
            work += -0.5 * (old + fs) * (x - u); // work done on the spring
            u = x;
        }
    EXPECT_NEAR(std::abs(fs), limit, 1e-9);
    EXPECT_NEAR(work, shear_stored_energy(p, fs * fs) + dissipated, 1e-6 * dissipated);
    // Plastic slip: 3 passes across the elastic band of width 2·limit/K_S.
    EXPECT_NEAR(dissipated, limit * ((2e-5 - 5e-6) + (4e-5 - 1e-5) + (3e-5 - 1e-5)),
                1e-3 * dissipated);
}

TEST(RollingLaw, StiffnessAndLeverFollowTheReducedRadius) {
    // R_a = 1 mm, R_b = 3 mm: r̄ = 0.75 mm.
    const auto p = rolling_parameters(2.0, 0.4, 1e6, 1e-3, 3e-3);
    EXPECT_NEAR(p.kr, 2.0 * 1e6 * 0.75e-3 * 0.75e-3, 1e-18);
    EXPECT_NEAR(p.limit_lever, 0.4 * 0.75e-3, 1e-18);
    EXPECT_EQ(rolling_strength(p, 10.0), p.limit_lever * 10.0);
    EXPECT_EQ(rolling_strength(p, -10.0), 0.0); // a contact in tension carries no couple
}

TEST(RollingLaw, ElasticUpToItsBoundThenRollsAtIt) {
    const auto p = rolling_parameters(1.0, 0.2, 1e6, 1e-3, 1e-3);
    const double fn = 50.0, limit = rolling_strength(p, fn);
    const Eigen::Vector3d axis(0, 0.6, 0.8); // in the tangent plane of a normal along x
    const double band = limit / p.kr;        // rotation that reaches the bound
    auto r = rolling_couple(p, Eigen::Vector3d::Zero(), 0.5 * band * axis, fn);
    EXPECT_NEAR((r.couple + 0.5 * limit * axis).norm(), 0.0, 1e-12 * limit);
    EXPECT_EQ(r.dissipated, 0.0);
    // On past the bound: the couple stays at it, opposing the rolling, and the rolling past the
    // elastic band dissipates |M| θ.
    r = rolling_couple(p, r.couple, band * axis, fn);
    EXPECT_NEAR((r.couple + limit * axis).norm(), 0.0, 1e-12 * limit);
    EXPECT_NEAR(r.dissipated, limit * 0.5 * band, 1e-9 * limit * band);
    // The contact opens: its couple is released and the stored energy dissipated.
    const double stored = rolling_stored_energy(p, r.couple.squaredNorm());
    const auto open = rolling_couple(p, r.couple, Eigen::Vector3d::Zero(), -1.0);
    EXPECT_EQ(open.couple.norm(), 0.0);
    EXPECT_NEAR(open.dissipated, stored, 1e-12 * stored);
}

TEST(RollingLaw, CyclicRollingUnderConstantNormalForceBalancesEnergy) {
    const auto p = rolling_parameters(0.5, 0.3, 2e6, 1e-3, 2e-3);
    const double fn = 20.0, limit = rolling_strength(p, fn);
    const Eigen::Vector3d axis(0, 1, 0);
    Eigen::Vector3d couple = Eigen::Vector3d::Zero();
    double theta = 0, work = 0, dissipated = 0;
    const double band = limit / p.kr;
    const std::vector<double> turns = {0, 3 * band, -2 * band, 0.5 * band};
    const int sub = 4000;
    for (std::size_t t = 1; t < turns.size(); ++t)
        for (int i = 1; i <= sub; ++i) {
            const double next = turns[t - 1] + (turns[t] - turns[t - 1]) * i / sub;
            const Eigen::Vector3d old = couple;
            const auto r = rolling_couple(p, couple, (next - theta) * axis, fn);
            couple = r.couple;
            dissipated += r.dissipated;
            work += -0.5 * (old + couple).dot(axis) * (next - theta); // work done on the spring
            theta = next;
        }
    EXPECT_NEAR(work, rolling_stored_energy(p, couple.squaredNorm()) + dissipated,
                1e-6 * dissipated);
    // Rolling slip: 3 passes across the elastic band of width 2·limit/k_r.
    EXPECT_NEAR(dissipated, limit * ((3 - 1) + (5 - 2) + (2.5 - 2)) * band, 1e-3 * dissipated);
}
