// Population B bond springs (docs/model.md 4.3, E13-E15): invariance, energy consistency, twist,
// yield, momentum balance, and the mapping to the population's Bond.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "contact_test_util.hpp"

namespace shearagg::contact {
namespace {

using testing::random_unit;
using testing::reference_model;
using testing::tilted_rod;

struct Bonded {
  std::vector<Vec3> x;
  ContactSet c;
  ContactPair& pair() { return c.pairs().front(); }
};

// Two bonded particles at gap h, with rods tilted to elongations xi_a, xi_b and torsion phi.
Bonded make_bonded(const ContactModel& m, std::mt19937_64& rng, double h, double xi_a, double xi_b, double phi) {
  Bonded b;
  const Vec3 n = random_unit(rng);
  const Vec3 xa(0.3, -1.2, 4.0);
  b.x = {xa, xa + (2.0 + h) * n};
  ContactPair p;
  p.a = 0;
  p.b = 1;
  p.has_springs = true;
  p.spring.rod_a = tilted_rod(n, xi_a, m.rod_length, rng);
  p.spring.rod_b = tilted_rod(-n, xi_b, m.rod_length, rng);
  p.spring.torsion = phi;
  b.c.insert(p);
  return b;
}

PairLoads loads(const ContactModel& m, const Bonded& b) {
  return spring_loads(m, b.x[1] - b.x[0], b.c.pairs().front().spring);
}

TEST(ContactSprings, RigidTranslationChangesNoSpringForceOrTorque) {
  const ContactModel m = reference_model(PopulationModel::B);
  std::mt19937_64 rng(1);
  Bonded b = make_bonded(m, rng, -3e-4, 0.06, 0.03, 0.07);
  const PairLoads l0 = loads(m, b);
  const SpringStrain e0 = spring_strain(m, b.x[1] - b.x[0], b.pair().spring);
  const ForceField ff(m);
  const std::vector<Vec3> old = b.x;
  const Vec3 shift(0.7, -3.1, 12.5);
  for (Vec3& y : b.x) y += shift;
  const StepReport rep = ff.advance(old, b.x, {Vec3::Zero(), Vec3::Zero()}, b.c);
  EXPECT_EQ(rep.yielded_tangential + rep.yielded_torsion, 0);
  ASSERT_EQ(b.c.size(), 1u);
  const PairLoads l1 = loads(m, b);
  const SpringStrain e1 = spring_strain(m, b.x[1] - b.x[0], b.pair().spring);
  // Only round-off of x_b - x_a after the shift (|x| ~ 13, eps ~ 2e-15 absolute) enters;
  // 1e-12 relative to the force scale k_t xi_max is far above it.
  const double tol = 1e-12 * m.k_t * m.xi_max * 10;
  EXPECT_LT((e1.xi_ab - e0.xi_ab).norm(), tol);
  EXPECT_LT((e1.xi_ba - e0.xi_ba).norm(), tol);
  EXPECT_LT((l1.f_a - l0.f_a).norm(), tol);
  EXPECT_LT((l1.t_a - l0.t_a).norm(), tol * 2);
  EXPECT_LT((l1.t_b - l0.t_b).norm(), tol * 2);
  EXPECT_EQ(b.pair().spring.torsion, 0.07);
}

TEST(ContactSprings, RigidRotationChangesNoSpring) {
  const ContactModel m = reference_model(PopulationModel::B);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    Bonded b = make_bonded(m, rng, -5e-4, 0.08, 0.05, -0.04);
    const PairLoads l0 = loads(m, b);
    const SpringStrain e0 = spring_strain(m, b.x[1] - b.x[0], b.pair().spring);
    const ForceField ff(m);
    const Vec3 axis = random_unit(rng);
    const Vec3 centre(1.0, 2.0, -0.5);  // any common point
    // 50 steps of 0.03 rad: both particles rotate with the pair (theta_a = theta_b).
    const int steps = 50;
    const double dphi = 0.03;
    const Eigen::AngleAxisd step_rot(dphi, axis);
    for (int s = 0; s < steps; ++s) {
      const std::vector<Vec3> old = b.x;
      for (Vec3& y : b.x) y = centre + step_rot * (y - centre);
      const StepReport rep = ff.advance(old, b.x, {dphi * axis, dphi * axis}, b.c);
      ASSERT_EQ(rep.yielded_tangential + rep.yielded_torsion, 0);
      ASSERT_EQ(b.c.size(), 1u);
    }
    const Eigen::Matrix3d R = Eigen::AngleAxisd(steps * dphi, axis).toRotationMatrix();
    const PairLoads l1 = loads(m, b);
    const SpringStrain e1 = spring_strain(m, b.x[1] - b.x[0], b.pair().spring);
    // The springs are carried along: xi, forces, torques rotate with the pair; |xi| and the
    // torsion are unchanged. Round-off of 50 Rodrigues steps: ~1e-14 relative; 1e-11 allowed.
    const double tol = 1e-11 * m.k_t * m.xi_max * 10;
    EXPECT_NEAR(e1.xi_ab.norm(), e0.xi_ab.norm(), 1e-12);
    EXPECT_NEAR(e1.xi_ba.norm(), e0.xi_ba.norm(), 1e-12);
    EXPECT_LT((e1.xi_ab - R * e0.xi_ab).norm(), 1e-12);
    EXPECT_LT((l1.f_a - R * l0.f_a).norm(), tol);
    EXPECT_LT((l1.t_a - R * l0.t_a).norm(), tol * 2);
    EXPECT_LT((l1.t_b - R * l0.t_b).norm(), tol * 2);
    EXPECT_NEAR(b.pair().spring.torsion, -0.04, 1e-15);  // (theta_b - theta_a) . n = 0 exactly
  }
}

// -grad U by central differences of spring_energy for virtual displacements of x_a, x_b
// and virtual rotations of a and b (rods rotated by Eigen's AngleAxis, torsion changed by
// dphi = (dtheta_b - dtheta_a) . n, E15). Returns [F_a, T_a, F_b, T_b].
Eigen::Matrix<double, 12, 1> minus_energy_gradient(const ContactModel& m, const std::vector<Vec3>& x,
                                                   const SpringState& s, double eps) {
  Eigen::Matrix<double, 12, 1> g;
  const Vec3 n = (x[1] - x[0]).normalized();
  for (int p = 0; p < 2; ++p)
    for (int k = 0; k < 3; ++k) {
      double u[2];
      for (int sgn = 0; sgn < 2; ++sgn) {
        const double e = sgn == 0 ? eps : -eps;
        std::vector<Vec3> y = x;
        y[p][k] += e;
        u[sgn] = spring_energy(m, y[1] - y[0], s);
      }
      g[6 * p + k] = -(u[0] - u[1]) / (2 * eps);
      for (int sgn = 0; sgn < 2; ++sgn) {
        const double e = sgn == 0 ? eps : -eps;
        SpringState t = s;
        const Eigen::AngleAxisd rot(e, Vec3::Unit(k));
        if (p == 0) {
          t.rod_a = rot * s.rod_a;
          t.torsion -= e * n[k];
        } else {
          t.rod_b = rot * s.rod_b;
          t.torsion += e * n[k];
        }
        u[sgn] = spring_energy(m, x[1] - x[0], t);
      }
      g[6 * p + 3 + k] = -(u[0] - u[1]) / (2 * eps);
    }
  return g;
}

Eigen::Matrix<double, 12, 1> stacked(const PairLoads& l) {
  Eigen::Matrix<double, 12, 1> v;
  v << l.f_a, l.t_a, l.f_b, l.t_b;
  return v;
}

TEST(ContactSprings, ForcesAndTorquesAreMinusEnergyGradient) {
  const ContactModel m = reference_model(PopulationModel::B);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double L = m.rod_length;
  for (int trial = 0; trial < 200; ++trial) {
    const bool small = trial < 100;  // first: h = 0 and tiny strains; then realistic ones
    const double h = small ? 0.0 : -2e-3 + (m.h_po + 2e-3) * uni(rng);
    const double xi_top = small ? 1e-3 : 0.95 * m.xi_max;
    Bonded b = make_bonded(m, rng, h, xi_top * uni(rng), xi_top * uni(rng), m.phi_max * (2 * uni(rng) - 1));
    const double r = (b.x[1] - b.x[0]).norm();
    const auto grad = minus_energy_gradient(m, b.x, b.pair().spring, 1e-5);
    const auto e13 = stacked(loads(m, b));
    const SpringStrain e = spring_strain(m, b.x[1] - b.x[0], b.pair().spring);
    const double xm = std::max(e.xi_ab.norm(), e.xi_ba.norm());
    // E13-E14 omit the factors n.u = sqrt(1 - |xi|^2/L^2) (relative |xi|^2/(2 L^2)) and use the
    // lever L instead of r (relative |h|/r) that the exact gradient has (docs/model.md 4.3). Bounds,
    // per force: 2 k_t xm (|h|/r + xm^2/L^2); per torque: L k_t xm * xm^2/L^2; with 10 percent
    // margin. The central differences (step 1e-5 on scales >= 1) add ~1e-10 relative:
    // 1e-8 * k_t absolute covers it.
    const double fd = 1e-8 * m.k_t;
    const double tol_f = 1.1 * 2 * m.k_t * xm * (std::fabs(h) / r + xm * xm / (L * L)) + fd;
    const double tol_t = 1.1 * L * m.k_t * xm * xm * xm / (L * L) + fd;
    for (int p = 0; p < 2; ++p) {
      EXPECT_LT((e13.segment<3>(6 * p) - grad.segment<3>(6 * p)).norm(), tol_f) << trial;
      EXPECT_LT((e13.segment<3>(6 * p + 3) - grad.segment<3>(6 * p + 3)).norm(), tol_t) << trial;
    }
    // The loads themselves are far larger than the tolerances (the test can fail on a sign).
    if (!small) {
      EXPECT_GT(e13.norm(), 10 * (tol_f + tol_t));
    }
  }
}

TEST(ContactSprings, PureTwistGivesMinusKPhiPhi) {
  const ContactModel m = reference_model(PopulationModel::B);
  const ForceField ff(m);
  const Vec3 n = Vec3(1, 2, -2).normalized();
  std::vector<Vec3> x = {Vec3::Zero(), (2.0 - 1e-4) * n};
  for (double phi : {0.05, -0.08}) {
    for (int who = 0; who < 2; ++who) {
      ContactSet c;
      ContactPair p;
      p.a = 0;
      p.b = 1;
      p.has_springs = true;
      p.spring = spring_at_creation(n);
      c.insert(p);
      // Spin one particle by phi about n (the other is still).
      std::vector<Vec3> theta = {Vec3::Zero(), Vec3::Zero()};
      theta[who] = phi * n;
      ff.advance(x, x, theta, c);
      const double phi_ab = who == 1 ? phi : -phi;  // (theta_b - theta_a) . n
      EXPECT_NEAR(c.pairs()[0].spring.torsion, phi_ab, 1e-15);
      Eigen::VectorXd f;
      ff.evaluate(x, c, f);
      const Vec3 ta = f.segment<3>(3), tb = f.segment<3>(9);
      // E15: T_b = -k_phi phi n, T_a = +k_phi phi n; rods spun about their own axis: no xi.
      EXPECT_LT((tb + m.k_phi * phi_ab * n).norm(), 1e-12 * m.k_phi);
      EXPECT_LT((ta - m.k_phi * phi_ab * n).norm(), 1e-12 * m.k_phi);
      // It resists the twist: the torque on the spun particle opposes its spin.
      EXPECT_LT((who == 1 ? tb : ta).dot(theta[who]), 0.0);
      // No tangential force from a pure twist (the central JKR force is along n only).
      const Vec3 fa = f.segment<3>(0);
      EXPECT_LT((fa - fa.dot(n) * n).norm(), 1e-9);
    }
  }
}

TEST(ContactSprings, YieldThresholdsAndRules) {
  std::mt19937_64 rng(4);
  for (YieldRule rule : {YieldRule::Reanchor, YieldRule::Cap}) {
    const ContactModel m = reference_model(PopulationModel::B, rule);
    const Vec3 n = random_unit(rng);
    const Vec3 d = (2.0 - 3e-4) * n;
    SpringState s;
    s.rod_a = tilted_rod(n, m.xi_max * (1 + 1e-6), m.rod_length, rng);   // just beyond
    s.rod_b = tilted_rod(-n, m.xi_max * (1 - 1e-6), m.rod_length, rng);  // just below
    s.torsion = -m.phi_max * (1 + 1e-9);
    const SpringStrain before = spring_strain(m, d, s);
    const Vec3 rod_b_before = s.rod_b;
    const YieldEvents y = apply_yield(m, d, s);
    EXPECT_TRUE(y.rod_a);
    EXPECT_FALSE(y.rod_b);
    EXPECT_TRUE(y.torsion);
    EXPECT_EQ(s.rod_b, rod_b_before);  // below the maximum: untouched
    const SpringStrain after = spring_strain(m, d, s);
    EXPECT_NEAR(s.rod_a.norm(), 1.0, 1e-15);
    if (rule == YieldRule::Reanchor) {
      EXPECT_LT(after.xi_ab.norm(), 1e-15);  // unstrained at the current configuration
      EXPECT_LT((s.rod_a - n).norm(), 1e-15);
      EXPECT_EQ(s.torsion, 0.0);
    } else {
      EXPECT_NEAR(after.xi_ab.norm(), m.xi_max, 1e-14);  // held at the maximum, same direction
      EXPECT_NEAR(after.xi_ab.normalized().dot(before.xi_ab.normalized()), 1.0, 1e-14);
      EXPECT_EQ(s.torsion, -m.phi_max);
    }
  }
}

TEST(ContactSprings, SlidingAndTwistingTrajectoriesYieldAsDocumented) {
  for (YieldRule rule : {YieldRule::Reanchor, YieldRule::Cap}) {
    const ContactModel m = reference_model(PopulationModel::B, rule);
    const ForceField ff(m);
    const double r = 2.0 - 2e-4;
    std::vector<Vec3> x = {Vec3::Zero(), Vec3(r, 0, 0)};
    ContactSet c;
    ff.advance(x, x, {Vec3::Zero(), Vec3::Zero()}, c);  // forms the bond (h < 0)
    ASSERT_EQ(c.size(), 1u);
    // b slides around a at fixed distance, 0.002 rad per step, without rotating: both rods
    // stay fixed in space while n turns, |xi| = L sin(alpha) for each spring.
    const double dalpha = 0.002;
    const double alpha_yield = std::asin(m.xi_max / m.rod_length);
    int first_yield_step = -1;
    for (int s = 1; s <= 40; ++s) {
      const std::vector<Vec3> old = x;
      x[1] = r * Vec3(std::cos(s * dalpha), std::sin(s * dalpha), 0);
      const StepReport rep = ff.advance(old, x, {Vec3::Zero(), Vec3::Zero()}, c);
      ASSERT_EQ(c.size(), 1u) << "the JKR contact is untouched by yield";
      const SpringStrain e = spring_strain(m, x[1] - x[0], c.pairs()[0].spring);
      if (rep.yielded_tangential > 0 && first_yield_step < 0) {
        first_yield_step = s;
        EXPECT_EQ(rep.yielded_tangential, 2);
      }
      if (first_yield_step < 0) {
        EXPECT_NEAR(e.xi_ab.norm(), m.rod_length * std::sin(s * dalpha), 1e-12);
      } else if (rule == YieldRule::Cap) {
        EXPECT_NEAR(e.xi_ab.norm(), m.xi_max, 1e-12);  // perfectly plastic: stays at the maximum
        EXPECT_NEAR(e.xi_ba.norm(), m.xi_max, 1e-12);
        EXPECT_EQ(rep.yielded_tangential, 2);  // and keeps sliding
      } else if (s == first_yield_step) {
        EXPECT_LT(e.xi_ab.norm(), 1e-14);  // re-anchored unstrained
      }
    }
    EXPECT_EQ(first_yield_step, static_cast<int>(std::floor(alpha_yield / dalpha)) + 1);
    // Twisting b by 0.013 rad per step about n: yields at the first step beyond phi_max.
    ContactSet t;
    std::vector<Vec3> y = {Vec3::Zero(), Vec3(r, 0, 0)};
    ff.advance(y, y, {Vec3::Zero(), Vec3::Zero()}, t);
    int twist_yield = -1;
    for (int s = 1; s <= 10; ++s) {
      const StepReport rep = ff.advance(y, y, {Vec3::Zero(), Vec3(0.013, 0, 0)}, t);
      if (rep.yielded_torsion && twist_yield < 0) twist_yield = s;
    }
    EXPECT_EQ(twist_yield, 8);  // 7 * 0.013 = 0.091 <= 0.1 < 8 * 0.013 = 0.104
    // Reanchor: 0 at step 8, then 2 more steps of 0.013; cap: held at phi_max.
    EXPECT_NEAR(t.pairs()[0].spring.torsion, rule == YieldRule::Cap ? m.phi_max : 0.026, 1e-14);
  }
}

TEST(ContactSprings, NewtonThirdLawAndTorqueBalance) {
  const ContactModel m = reference_model(PopulationModel::B);
  std::mt19937_64 rng(5);
  const Vec3 centre(-3.0, 0.4, 1.1);
  for (int trial = 0; trial < 50; ++trial) {
    const double h = trial < 25 ? 0.0 : -1.5e-3;
    Bonded b = make_bonded(m, rng, h, 0.09, 0.04, 0.06);
    const PairLoads l = loads(m, b);
    EXPECT_EQ(l.f_a + l.f_b, Vec3::Zero());  // exactly (F_b = -F_a, E13)
    const Vec3 total = (b.x[0] - centre).cross(l.f_a) + (b.x[1] - centre).cross(l.f_b) + l.t_a + l.t_b;
    const Vec3 d = b.x[1] - b.x[0];
    const SpringStrain e = spring_strain(m, d, b.pair().spring);
    // E13-E14: net torque = (L - r) k_t n x (xi_ab - xi_ba): zero at r = 2a (h = 0), and the
    // documented O(|h|/2a) residual otherwise. Round-off: 1e-13 of the torque scale.
    const Vec3 expected = (m.rod_length - d.norm()) * m.k_t * d.normalized().cross(e.xi_ab - e.xi_ba);
    const double tol = 1e-13 * m.k_t * m.xi_max * 20;
    EXPECT_LT((total - expected).norm(), tol) << trial;
    if (h == 0.0) {
      EXPECT_LT(std::fabs(d.norm() - 2.0), 1e-15);
    }
  }
}

TEST(ContactSprings, ForceFieldMomentumBalanceOnACluster) {
  const ContactModel m = reference_model(PopulationModel::B);
  const ForceField ff(m);
  std::mt19937_64 rng(6);
  const testing::Config c = testing::random_cluster(m, 30, rng, 0.002, 0.3);
  Eigen::VectorXd f;
  ff.evaluate(c.x, c.contacts, f);
  Vec3 fsum = Vec3::Zero(), tsum = Vec3::Zero(), expected = Vec3::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    fsum += f.segment<3>(6 * i);
    tsum += c.x[i].cross(f.segment<3>(6 * i)) + f.segment<3>(6 * i + 3);
    scale = std::max(scale, f.segment<3>(6 * i).norm() * (c.x[i].norm() + 1));
  }
  for (const ContactPair& p : c.contacts.pairs()) {
    const Vec3 d = c.x[p.b] - c.x[p.a];
    const SpringStrain e = spring_strain(m, d, p.spring);
    expected += (m.rod_length - d.norm()) * m.k_t * d.normalized().cross(e.xi_ab - e.xi_ba);
  }
  // Central forces (vdW, JKR, up to ~F_adh) cancel pairwise; round-off ~1e-15 of their scale.
  EXPECT_LT(fsum.norm(), 1e-13 * scale);
  EXPECT_LT((tsum - expected).norm(), 1e-13 * scale);
}

TEST(ContactSprings, BondRoundTripAndMismatch) {
  const ContactModel mb = reference_model(PopulationModel::B);
  const ContactModel ma = reference_model(PopulationModel::A);
  std::mt19937_64 rng(7);
  Bond bond;
  bond.p = 2;
  bond.q = 5;
  bond.has_springs = true;
  bond.rod_p = random_unit(rng);
  bond.rod_q = random_unit(rng);
  bond.torsion = 0.031;
  const ContactPair c = contact_from_bond(bond, 10, mb);
  EXPECT_EQ(c.a, 12);
  EXPECT_EQ(c.b, 15);
  EXPECT_EQ(c.spring.torsion, 0.031);
  // Back with the local order reversed (e.g. a re-indexed aggregate): the rods follow the ends.
  const Bond back = bond_from_contact(c, 7, 1);
  EXPECT_EQ(back.p, 1);
  EXPECT_EQ(back.q, 7);
  EXPECT_LT((back.rod_q - bond.rod_p).norm(), 1e-15);
  EXPECT_LT((back.rod_p - bond.rod_q).norm(), 1e-15);
  EXPECT_EQ(back.torsion, 0.031);
  const Bond same = bond_from_contact(c, 2, 5);
  EXPECT_LT((same.rod_p - bond.rod_p).norm(), 1e-15);
  // ContactSet::insert with a > b swaps the rods the same way.
  ContactSet s;
  ContactPair rev = c;
  std::swap(rev.a, rev.b);
  std::swap(rev.spring.rod_a, rev.spring.rod_b);
  s.insert(rev);
  EXPECT_LT((s.find(15, 12)->spring.rod_a - c.spring.rod_a).norm(), 1e-15);
  // Population mismatch and bad rods are errors.
  EXPECT_THROW(contact_from_bond(bond, 0, ma), Error);
  Bond bad = bond;
  bad.rod_p *= 1.1;
  EXPECT_THROW(contact_from_bond(bad, 0, mb), Error);
  Bond a_bond;
  a_bond.p = 0;
  a_bond.q = 1;
  EXPECT_NO_THROW(contact_from_bond(a_bond, 0, ma));
}

}  // namespace
}  // namespace shearagg::contact
