// The contact state machine of docs/model.md 4.2: approach through contact, compress, pull to
// rupture at h_po, re-approach; both force branches and the event-location helpers.
#include <gtest/gtest.h>

#include "contact_test_util.hpp"

namespace shearagg::contact {
namespace {

using testing::reference_model;

struct TwoParticles {
  explicit TwoParticles(const ContactModel& m) : ff(m), x{Vec3::Zero(), Vec3(2.5, 0, 0)} {}
  ForceField ff;
  std::vector<Vec3> x;
  ContactSet c;
  StepReport rep;
  double gap = 0.0;  // the gap as the force field sees it (2 + h - 2 rounds h to ~1e-16)
  // Forces are compared with EXPECT_DOUBLE_EQ (4 ulp): the unit normal d * (1/r) may differ
  // from e_x by an ulp.
  // Move particle 1 to gap h along +x (no rotation), update the states, return the force on 1 along +x.
  double move_to(double h) {
    const std::vector<Vec3> old = x;
    x[1] = Vec3(2.0 + h, 0, 0);
    gap = (x[1] - x[0]).norm() - 2.0;
    rep = ff.advance(old, x, {Vec3::Zero(), Vec3::Zero()}, c);
    Eigen::VectorXd f;
    ff.evaluate(x, c, f);
    EXPECT_EQ(f[0] + f[6], 0.0);  // Newton's third law
    return f[6];
  }
  bool in_contact() const { return c.contains(0, 1); }
};

TEST(ContactHysteresis, ApproachCompressPullRuptureReapproach) {
  const ContactModel m = reference_model(PopulationModel::A);
  TwoParticles p(m);
  // 1. Approach from 50 nm: vdW, attractive, not in contact.
  for (double h : {0.1, 0.01, 1e-3, 1e-4, 1e-6}) {
    const double f = p.move_to(h);
    EXPECT_FALSE(p.in_contact()) << h;
    EXPECT_DOUBLE_EQ(f, vdw_force(m, p.gap).force) << h;
    EXPECT_LT(f, 0.0);
  }
  // 2. The gap reaches 0: contact forms; the force jumps from vdW (~-1.34 F_adh) to
  //    F_JKR(0) = -(8/9) F_adh.
  double f = p.move_to(0.0);
  EXPECT_EQ(p.gap, 0.0);
  EXPECT_TRUE(p.in_contact());
  ASSERT_EQ(p.rep.formed.size(), 1u);
  EXPECT_NEAR(f / m.f_adh, -8.0 / 9.0, 1e-12);
  EXPECT_GT(f, vdw_force(m, 0.0).force);
  // 3. Compress: the JKR force grows and turns repulsive below h(F=0) = -0.3169 nm.
  double prev = f;
  for (double h : {-2e-4, -6e-4, -6.5e-4, -1e-3, -2e-3}) {
    f = p.move_to(h);
    EXPECT_TRUE(p.in_contact());
    EXPECT_GT(f, prev);
    prev = f;
  }
  EXPECT_GT(f, 0.0);
  // 4. Pull: through h = 0 (still in contact: no switch back), up to just below h_po the
  //    force tends to -F_adh.
  for (double h : {-1e-3, 0.0, 0.5 * m.h_po, 0.999 * m.h_po, (1 - 1e-9) * m.h_po}) {
    f = p.move_to(h);
    EXPECT_TRUE(p.in_contact()) << h;
    EXPECT_DOUBLE_EQ(f, jkr_force(m, p.gap).force);
  }
  // Just below h_po: F -> -F_adh quadratically (dh/ds is finite at s = 0, so s ~ h_po - h and
  // F + F_adh = F_adh s^2; dF/dh = 0 at h_po): at 1e-9 relative below, F + F_adh ~ 1e-19 F_adh.
  EXPECT_NEAR(f / m.f_adh, -1.0, 1e-12);
  EXPECT_NEAR(jkr_force(m, m.h_po).force / m.f_adh, -1.0, 1e-15);
  // Hysteresis: at the same gap 0.5 h_po, the force depends on the state.
  EXPECT_NE(jkr_force(m, 0.5 * m.h_po).force, vdw_force(m, 0.5 * m.h_po).force);
  // 5. Rupture when the gap exceeds h_po: back on the vdW branch.
  f = p.move_to(m.h_po * (1 + 1e-9));
  EXPECT_FALSE(p.in_contact());
  ASSERT_EQ(p.rep.broken.size(), 1u);
  EXPECT_DOUBLE_EQ(f, vdw_force(m, p.gap).force);
  // 6. Re-approach to half h_po: not in contact (the vdW branch holds until h reaches 0).
  f = p.move_to(0.5 * m.h_po);
  EXPECT_FALSE(p.in_contact());
  EXPECT_DOUBLE_EQ(f, vdw_force(m, p.gap).force);
  // 7. Overshoot to a compressed gap in one step: contact forms, JKR force there.
  f = p.move_to(-5e-4);
  EXPECT_TRUE(p.in_contact());
  EXPECT_DOUBLE_EQ(f, jkr_force(m, p.gap).force);
}

TEST(ContactHysteresis, PopulationBCreatesAndDeletesSprings) {
  const ContactModel m = reference_model(PopulationModel::B);
  TwoParticles p(m);
  p.move_to(0.01);
  EXPECT_TRUE(p.c.empty());
  p.move_to(-1e-4);
  ASSERT_TRUE(p.in_contact());
  const ContactPair& c = *p.c.find(0, 1);
  EXPECT_TRUE(c.has_springs);
  // Created unstrained: rods along +-n, no torsion.
  EXPECT_NEAR((c.spring.rod_a - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c.spring.rod_b + Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_EQ(c.spring.torsion, 0.0);
  p.move_to(2 * m.h_po);
  EXPECT_TRUE(p.c.empty());  // bond and springs deleted with the contact
}

TEST(ContactHysteresis, UpdateContactsAppliesTheSwitchRule) {
  // switch_gap is the rule's one statement (formation at h <= 0, rupture at h > h_po);
  // update_contacts must switch exactly there: just inside and just outside each gap.
  const ContactModel m = reference_model();
  const ForceField ff(m);
  EXPECT_EQ(ff.switch_gap(false), 0.0);
  EXPECT_EQ(ff.switch_gap(true), m.h_po);
  const double eps = 1e-12;  // far above the rounding of |x_b - x_a| - 2 (~4e-16)
  auto state_after = [&](double gap, bool in_contact) {
    std::vector<Vec3> x = {Vec3::Zero(), Vec3(2.0 + gap, 0, 0)};
    ContactSet c;
    if (in_contact) {
      ContactPair cp;
      cp.a = 0;
      cp.b = 1;
      c.insert(cp);
    }
    ff.update_contacts(x, c);
    return !c.empty();
  };
  EXPECT_TRUE(state_after(ff.switch_gap(false) - eps, false));
  EXPECT_FALSE(state_after(ff.switch_gap(false) + eps, false));
  EXPECT_TRUE(state_after(ff.switch_gap(true) - eps, true));
  EXPECT_FALSE(state_after(ff.switch_gap(true) + eps, true));
}

TEST(ContactHysteresis, VdwActsBetweenAllNonContactPairs) {
  // Three particles in a row, 0-1 and 1-2 in contact, 0-2 at gap ~2 a: 0 and 2 still attract.
  const ContactModel m = reference_model();
  const ForceField ff(m);
  std::vector<Vec3> x = {Vec3::Zero(), Vec3(2.0, 0, 0), Vec3(4.0, 0, 0)};
  ContactSet c;
  for (auto [a, b] : {std::pair{0, 1}, std::pair{1, 2}}) {
    ContactPair cp;
    cp.a = a;
    cp.b = b;
    c.insert(cp);
  }
  Eigen::VectorXd f;
  ff.evaluate(x, c, f);
  const double f02 = vdw_force(m, 2.0).force;  // gap 2 a
  const double fjkr = jkr_force(m, 0.0).force;
  EXPECT_NEAR(f[0], -(fjkr + f02), 1e-12 * m.f_adh);
  EXPECT_NEAR(f[12], fjkr + f02, 1e-12 * m.f_adh);
  EXPECT_NEAR(f[6], 0.0, 1e-12 * m.f_adh);
  // Not-updated overlap without contact is reported.
  std::vector<Vec3> y = {Vec3::Zero(), Vec3(1.9, 0, 0)};
  EXPECT_THROW(ff.evaluate(y, ContactSet{}, f), Error);
}

}  // namespace
}  // namespace shearagg::contact
