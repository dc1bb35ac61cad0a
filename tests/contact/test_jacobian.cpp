// The analytic Jacobian of the colloidal forces and torques against central finite
// differences on random configurations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "contact_test_util.hpp"

namespace shearagg::contact {
namespace {

using testing::random_cluster;
using testing::random_unit;
using testing::reference_model;

// Perturbs generalized coordinate q (6 per particle: x(3), theta(3)) by e: a position shift,
// or a rotation of particle q/6 by e about axis q%3 applied to its rods (Eigen's AngleAxis,
// independent of the library's Rodrigues code) with the torsions changed by
// dphi = (dtheta_b - dtheta_a) . n (E15).
void perturb(std::vector<Vec3>& x, ContactSet& c, int q, double e) {
  const int i = q / 6, k = q % 6;
  if (k < 3) {
    x[i][k] += e;
    return;
  }
  const Vec3 axis = Vec3::Unit(k - 3);
  const Eigen::AngleAxisd rot(e, axis);
  for (ContactPair& p : c.pairs()) {
    if (!p.has_springs || (p.a != i && p.b != i)) continue;
    const Vec3 n = (x[p.b] - x[p.a]).normalized();
    if (p.a == i) {
      p.spring.rod_a = rot * p.spring.rod_a;
      p.spring.torsion -= e * axis.dot(n);
    } else {
      p.spring.rod_b = rot * p.spring.rod_b;
      p.spring.torsion += e * axis.dot(n);
    }
  }
}

Eigen::MatrixXd fd_jacobian(const ForceField& ff, const std::vector<Vec3>& x, const ContactSet& c, double ex,
                            double et) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd J(6 * n, 6 * n);
  Eigen::VectorXd fp, fm;
  for (int q = 0; q < 6 * n; ++q) {
    const double e = q % 6 < 3 ? ex : et;
    std::vector<Vec3> xp = x, xm = x;
    ContactSet cp = c, cm = c;
    perturb(xp, cp, q, e);
    perturb(xm, cm, q, -e);
    ff.evaluate(xp, cp, fp);
    ff.evaluate(xm, cm, fm);
    J.col(q) = (fp - fm) / (2 * e);
  }
  return J;
}

// Compares column by column: each entry within rel * (max |entry| of that analytic column)
// + abs. Columns of positions mix JKR stiffnesses (~1e8) with spring terms (~1e2), so the
// spring blocks are also checked on their own (SpringJacobianMatchesFiniteDifferences) and
// with stiffened springs below.
void expect_close(const Eigen::MatrixXd& an, const Eigen::MatrixXd& fd, double rel, double abs, const char* what) {
  ASSERT_EQ(an.rows(), fd.rows());
  for (int q = 0; q < an.cols(); ++q) {
    const double scale = an.col(q).cwiseAbs().maxCoeff();
    for (int r = 0; r < an.rows(); ++r)
      ASSERT_NEAR(an(r, q), fd(r, q), rel * scale + abs) << what << " row " << r << " col " << q;
  }
}

TEST(ContactJacobian, SpringJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const ContactModel m = reference_model(PopulationModel::B);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 n = random_unit(rng);
    const double h = -2e-3 + (m.h_po + 2e-3) * uni(rng);
    const Vec3 d = (2.0 + h) * n;
    SpringState s;
    s.rod_a = testing::tilted_rod(n, m.xi_max * uni(rng), m.rod_length, rng);
    s.rod_b = testing::tilted_rod(-n, m.xi_max * uni(rng), m.rod_length, rng);
    s.torsion = m.phi_max * (2 * uni(rng) - 1);
    const Mat12 J = spring_jacobian(m, d, s);
    // Central differences, step 1e-6: the loads vary on scales >= 1 (rod length, r), so the
    // truncation error is ~1e-12 relative; round-off ~1e-16 * |load| / 1e-6 ~ 1e-9 absolute
    // for loads ~ 40. Tolerance 1e-7 of the largest entry (~1e3).
    const double e = 1e-6;
    Mat12 F;
    for (int q = 0; q < 12; ++q) {
      Vec3 dp = d, dm = d;
      SpringState sp = s, sm = s;
      const int part = q / 6, k = q % 6;
      if (k < 3) {
        const double sign = part == 0 ? -1.0 : 1.0;  // d = x_b - x_a
        dp[k] += sign * e;
        dm[k] -= sign * e;
      } else {
        const Vec3 axis = Vec3::Unit(k - 3);
        const double sign = part == 0 ? -1.0 : 1.0;
        (part == 0 ? sp.rod_a : sp.rod_b) = Eigen::AngleAxisd(e, axis) * (part == 0 ? s.rod_a : s.rod_b);
        (part == 0 ? sm.rod_a : sm.rod_b) = Eigen::AngleAxisd(-e, axis) * (part == 0 ? s.rod_a : s.rod_b);
        sp.torsion += sign * e * axis.dot(n);
        sm.torsion -= sign * e * axis.dot(n);
      }
      const PairLoads lp = spring_loads(m, dp, sp), lm = spring_loads(m, dm, sm);
      Eigen::Matrix<double, 12, 1> vp, vm;
      vp << lp.f_a, lp.t_a, lp.f_b, lp.t_b;
      vm << lm.f_a, lm.t_a, lm.f_b, lm.t_b;
      F.col(q) = (vp - vm) / (2 * e);
    }
    const double tol = 1e-7 * J.cwiseAbs().maxCoeff();
    EXPECT_LT((J - F).cwiseAbs().maxCoeff(), tol) << "trial " << trial;
  }
}

// FD steps for the assembled force field: positions 1e-8 a (the JKR force varies on
// b0^2/a ~ 1e-3 a and vdW on h + z0 >= 2e-3 a here: truncation (1e-8/1e-3)^2 ~ 1e-10
// relative), rotations 1e-6 rad (springs vary on O(1) angles). Round-off: forces up to
// ~1e6 internal with eps 1e-16 over 2e-8 gives ~5e-3 absolute on entries up to ~1e8, i.e.
// ~1e-10 relative to the column scale. Tolerance 1e-6 of the column scale.
constexpr double kStepX = 1e-8, kStepT = 1e-6, kRel = 1e-6;

TEST(ContactJacobian, PopulationAMatchesFiniteDifferences) {
  const ContactModel m = reference_model(PopulationModel::A);
  const ForceField ff(m);
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const testing::Config c = random_cluster(m, 8, rng, 0.002, 0.3);
    Eigen::VectorXd f;
    Jacobian J;
    ff.evaluate(c.x, c.contacts, f, &J);
    EXPECT_TRUE(J.springs.empty());
    EXPECT_EQ(J.central.size(), 8u * 7u / 2u);  // no cut-off: every pair
    expect_close(J.dense(), fd_jacobian(ff, c.x, c.contacts, kStepX, kStepT), kRel, 1e-9, "A");
  }
}

TEST(ContactJacobian, PopulationBMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  for (double stiffen : {1.0, 1e5}) {
    // stiffen = 1e5 raises k_t and k_phi so that the spring terms are as large as the JKR
    // stiffness and are resolved by the column-scaled tolerance in the assembled matrix too.
    ContactModel m = reference_model(PopulationModel::B);
    m.k_t *= stiffen;
    m.k_phi *= stiffen;
    const ForceField ff(m);
    for (int trial = 0; trial < 4; ++trial) {
      const testing::Config c = random_cluster(m, 7, rng, 0.002, 0.3);
      Eigen::VectorXd f;
      Jacobian J;
      ff.evaluate(c.x, c.contacts, f, &J);
      EXPECT_EQ(J.springs.size(), c.contacts.size());
      expect_close(J.dense(), fd_jacobian(ff, c.x, c.contacts, kStepX, kStepT), kRel, 1e-9, "B");
    }
  }
}

TEST(ContactJacobian, CutOffDropsFarPairsAndMatchesFiniteDifferences) {
  ContactParams p = ContactParams::schema_defaults();
  p.vdw_cutoff = 1e-6;  // 2 a
  const ContactModel m = make_model(p, testing::reference_units());
  const ForceField ff(m);
  std::mt19937_64 rng(14);
  const testing::Config c = random_cluster(m, 12, rng, 0.002, 0.0);
  Eigen::VectorXd f;
  Jacobian J;
  ff.evaluate(c.x, c.contacts, f, &J);
  int beyond = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i)
    for (std::size_t j = i + 1; j < c.x.size(); ++j)
      if ((c.x[j] - c.x[i]).norm() - 2.0 > 2.0 && !c.contacts.contains(int(i), int(j))) ++beyond;
  ASSERT_GT(beyond, 0);
  EXPECT_EQ(J.central.size(), 12u * 11u / 2u - beyond);
  expect_close(J.dense(), fd_jacobian(ff, c.x, c.contacts, kStepX, kStepT), kRel, 1e-9, "cut");
}

TEST(ContactJacobian, SparseDenseAndMatrixFreeFormsAgree) {
  const ContactModel m = reference_model(PopulationModel::B);
  const ForceField ff(m);
  std::mt19937_64 rng(15);
  const testing::Config c = random_cluster(m, 10, rng, 0.002, 0.3);
  Eigen::VectorXd f;
  Jacobian J;
  ff.evaluate(c.x, c.contacts, f, &J);
  const Eigen::MatrixXd D = J.dense();
  std::vector<Eigen::Triplet<double>> t;
  J.add_triplets(t, -0.5);
  Eigen::SparseMatrix<double> S(D.rows(), D.cols());
  S.setFromTriplets(t.begin(), t.end());
  EXPECT_LT((Eigen::MatrixXd(S) + 0.5 * D).cwiseAbs().maxCoeff(), 1e-9 * D.cwiseAbs().maxCoeff());
  std::normal_distribution<double> g;
  Eigen::VectorXd v(D.cols());
  for (int i = 0; i < v.size(); ++i) v[i] = g(rng);
  EXPECT_LT((J.apply(v) - D * v).cwiseAbs().maxCoeff(), 1e-12 * (D * v).cwiseAbs().maxCoeff() + 1e-9);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(D.rows(), D.cols());
  J.add_to(M, 2.0);
  EXPECT_LT((M - Eigen::MatrixXd::Identity(D.rows(), D.cols()) - 2.0 * D).cwiseAbs().maxCoeff(),
            1e-9 * D.cwiseAbs().maxCoeff());
  // apply_springs_symmetric (the lag correction of the implicit integrator's error
  // estimate, docs/dem.md "The embedded solution on spring modes") is sym(J) restricted
  // to the spring blocks. Those are not symmetric on a strained cluster (E13-E14 are a
  // gradient only up to O(|xi|/2a)), so the check tells sym(J_s) from J_s.
  ASSERT_FALSE(J.springs.empty());
  Jacobian Js = J;
  Js.central.clear();
  const Eigen::MatrixXd Ds = Js.dense();
  const Eigen::MatrixXd Ss = 0.5 * (Ds + Ds.transpose());
  ASSERT_GT((Ds - Ds.transpose()).cwiseAbs().maxCoeff(), 1e-6 * Ds.cwiseAbs().maxCoeff());
  // Rounding only: one 12 x 12 product per bond against a dense product.
  EXPECT_LT((J.apply_springs_symmetric(v) - Ss * v).cwiseAbs().maxCoeff(), 1e-12 * (Ss * v).cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace shearagg::contact
