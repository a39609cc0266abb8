// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/findings.hpp"

#include <gtest/gtest.h>

namespace tomodem::curves {
namespace {

struct Campaign {
    std::vector<LimitStates> states;
    std::vector<const LimitStates*> rows() const {
        std::vector<const LimitStates*> r;
        for (const auto& s : states)
            r.push_back(&s);
        return r;
    }
    void add(double confinement_mpa, LimitKind kind, double q_mpa, double eps_a, bool transition) {
        LimitStates s;
        s.loading = confinement_mpa == 0 ? Loading::uniaxial_compression : Loading::triaxial;
        s.confining_pressure_pa = confinement_mpa * 1e6;
        s.limit_kind = kind;
        s.limit.q = q_mpa * 1e6;
        s.limit.sigma_a = (q_mpa + confinement_mpa) * 1e6;
        s.limit.eps_a = eps_a;
        if (transition)
            s.transition = StatePoint{};
        states.push_back(s);
    }
};

Verdict verdict(const std::vector<Finding>& f, const std::string& id) {
    for (const auto& x : f)
        if (x.id == id)
            return x.verdict;
    ADD_FAILURE() << "no finding " << id;
    return Verdict::undecided;
}

// The R30A7-like campaign: a peak at 0 and 50 MPa, plateaus beyond, q and the limit strain rising.
Campaign paper_like() {
    Campaign c;
    c.add(0, LimitKind::peak, 30, 0.002, true);
    c.add(50, LimitKind::peak, 175, 0.01, true);
    c.add(200, LimitKind::plateau, 450, 0.03, true);
    c.add(650, LimitKind::plateau, 1000, 0.08, true);
    return c;
}

TEST(Findings, ThePaperLikeCampaignHoldsThemAll) {
    const auto c = paper_like();
    const auto f = confinement_findings(c.rows());
    ASSERT_EQ(f.size(), 4u);
    for (const auto& x : f)
        EXPECT_EQ(x.verdict, Verdict::holds) << x.statement;
    EXPECT_NE(f[0].statement.find("1000 MPa at 650 MPa"), std::string::npos) << f[0].statement;
}

TEST(Findings, AFallingStrengthFailsUnlessTheHigherIsALowerBound) {
    auto c = paper_like();
    c.states[2].limit.q = 150e6; // below the 50 MPa test's 175
    EXPECT_EQ(verdict(confinement_findings(c.rows()), "strength_rises"), Verdict::fails);
    c.states[2].limit_kind = LimitKind::end_of_history; // it may still have risen beyond 175
    const auto f = confinement_findings(c.rows());
    EXPECT_EQ(verdict(f, "strength_rises"), Verdict::undecided);
    EXPECT_EQ(verdict(f, "peak_then_plateau"), Verdict::undecided);
    EXPECT_NE(f[0].statement.find("(lower bound)"), std::string::npos) << f[0].statement;
}

TEST(Findings, ARiseFromALowerBoundIsNotConfirmed) {
    auto c = paper_like();
    c.states[1].limit_kind = LimitKind::end_of_history;
    EXPECT_EQ(verdict(confinement_findings(c.rows()), "strength_rises"), Verdict::undecided);
}

TEST(Findings, APeakAfterAPlateauAndAMissingTransitionFail) {
    auto c = paper_like();
    c.states[3].limit_kind = LimitKind::peak;
    c.states[3].transition.reset();
    const auto f = confinement_findings(c.rows());
    EXPECT_EQ(verdict(f, "peak_then_plateau"), Verdict::fails);
    EXPECT_EQ(verdict(f, "transition_persists"), Verdict::fails);
    EXPECT_EQ(verdict(f, "strength_rises"), Verdict::holds);
}

TEST(Findings, TheDuctilityMustRiseAtEveryStep) {
    auto c = paper_like();
    c.states[3].limit.eps_a = 0.02; // below the 200 MPa test's
    EXPECT_EQ(verdict(confinement_findings(c.rows()), "ductility_rises"), Verdict::fails);
}

TEST(Findings, OneConfinementOrNoCompressionTestGivesNone) {
    Campaign c;
    c.add(50, LimitKind::peak, 175, 0.01, true);
    c.add(50, LimitKind::peak, 176, 0.01, true);
    EXPECT_TRUE(confinement_findings(c.rows()).empty());
    c.states[1].loading = Loading::hydrostatic;
    c.states[1].confining_pressure_pa = 650e6;
    EXPECT_TRUE(confinement_findings(c.rows()).empty());
}

// The weakened campaign halves the uniaxial strength; the 650 MPa limit moves by 2 % (holds), by
// 20 % (more than a quarter of 50 %: does not hold), or is a lower bound (undecided). The
// comparison is at the highest confinement both campaigns have.
TEST(Findings, TheMortarStrengthFindingComparesUniaxialAndHighestSharedConfinement) {
    const auto c = paper_like();
    const auto weakened = [](double q650, LimitKind kind) {
        Campaign w;
        w.add(0, LimitKind::peak, 15, 0.002, true);
        w.add(200, LimitKind::plateau, 400, 0.03, true);
        w.add(650, kind, q650, 0.08, true);
        return w;
    };
    const auto holds = weakened(980, LimitKind::plateau);
    const auto f = mortar_strength_finding(c.rows(), holds.rows());
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].id, "mortar_strength");
    EXPECT_EQ(f[0].verdict, Verdict::holds) << f[0].statement;
    EXPECT_NE(f[0].statement.find("-50.0 %"), std::string::npos) << f[0].statement;
    EXPECT_NE(f[0].statement.find("q at 650 MPa 1000 -> 980 MPa, -2.00 %"), std::string::npos)
        << f[0].statement;
    EXPECT_EQ(
        mortar_strength_finding(c.rows(), weakened(800, LimitKind::plateau).rows())[0].verdict,
        Verdict::fails);
    EXPECT_EQ(mortar_strength_finding(c.rows(), weakened(980, LimitKind::end_of_history).rows())[0]
                  .verdict,
              Verdict::undecided);
    Campaign no_shared;
    no_shared.add(0, LimitKind::peak, 15, 0.002, true);
    no_shared.add(400, LimitKind::plateau, 700, 0.05, true);
    EXPECT_TRUE(mortar_strength_finding(c.rows(), no_shared.rows()).empty());
}

} // namespace
} // namespace tomodem::curves
