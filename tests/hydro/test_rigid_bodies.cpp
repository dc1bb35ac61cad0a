// RigidBodyHydro (body-frame far field + Schur-complement coupling) against the
// independent dense path StokesianSystem::solve_rigid with the far field rebuilt at
// every configuration (refresh_fraction = 0): the two are algebraically identical
// (block inversion is exact), so they agree to round-off; and the rigid-body
// resistance is symmetric positive definite (Stokes flow dissipates energy).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "hydro/rigid_bodies.hpp"
#include "hydro/stokesian_system.hpp"

using namespace shearagg::hydro;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

namespace {

// A random tree of n touching spheres (centre distance 2 + gap) grown from `start`.
std::vector<Vec3> tree(int n, unsigned seed, const Vec3& start, double gap) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> x{start};
  while (static_cast<int>(x.size()) < n) {
    const Vec3& base = x[static_cast<size_t>(u(rng) * x.size())];
    const double cz = 2 * u(rng) - 1, ph = 2 * M_PI * u(rng), sz = std::sqrt(1 - cz * cz);
    const Vec3 c = base + (2.0 + gap) * Vec3(sz * std::cos(ph), sz * std::sin(ph), cz);
    bool ok = true;
    for (const auto& y : x) ok = ok && (y - c).norm() >= 2.0 + gap - 1e-12;
    if (ok) x.push_back(c);
  }
  return x;
}

HydroParams params() {
  HydroParams p;
  p.stresslets = false;
  return p;
}

struct BodySetup {
  std::vector<std::vector<int>> groups;
  std::vector<Vec3> x;  // at set_bodies
};

// Body 0: a 12-tree; body 1: a 3-tree or a monomer, within lubrication range of body 0.
BodySetup two_bodies(int n1, double offset_x) {
  BodySetup s;
  s.x = tree(12, 5, Vec3::Zero(), 1e-4);
  auto b = tree(n1, 9, Vec3::Zero(), 1e-4);
  // Slide body 1 along +x from far away until its smallest gap to body 0 is offset_x - 1.
  for (double sx = 40; sx > -40; sx -= 1e-3) {
    double g = 1e300;
    for (const auto& p : b)
      for (const auto& q : s.x) g = std::min(g, (p + Vec3(sx, 0.5, 0.3) - q).norm() - 2.0);
    if (g < offset_x - 1.0) {
      for (auto& p : b) p += Vec3(sx, 0.5, 0.3);
      break;
    }
  }
  s.groups = {{}, {}};
  for (int k = 0; k < 12; ++k) s.groups[0].push_back(k);
  for (size_t k = 0; k < b.size(); ++k) {
    s.groups[1].push_back(static_cast<int>(s.x.size()));
    s.x.push_back(b[k]);
  }
  return s;
}

// The same rigid motion from StokesianSystem::solve_rigid at the lab positions.
Eigen::VectorXd dense_body_velocities(const BodySetup& s, const std::vector<Vec3>& x, const Eigen::VectorXd& F) {
  StokesianSystem sys(params());
  sys.set_positions(x);
  const RigidMotion m = sys.solve_rigid(s.groups, F, 1.0);
  Eigen::VectorXd v(6 * s.groups.size());
  for (size_t g = 0; g < s.groups.size(); ++g) {
    v.segment<3>(6 * g) = m.velocity[g];
    v.segment<3>(6 * g + 3) = m.angular_velocity[g];
  }
  return v;
}

// Poses of two_bodies' pair: turned and moved as a whole, body 1 also turned about its
// own centroid and brought closer (gaps stay positive: checked where used).
void moved_poses(const RigidBodyHydro& rb, std::vector<Vec3>* X, std::vector<Mat3>* Q) {
  const Mat3 Qg = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Mat3 Q1 = Eigen::AngleAxisd(-0.1, Vec3(0, 1, -1).normalized()).toRotationMatrix();
  const Vec3 c = rb.initial_centroid(0), t(0.3, -0.2, 0.5);
  *Q = {Qg, Qg * Q1};
  *X = {c + t, Qg * (rb.initial_centroid(1) + Vec3(-0.1, 0, 0) - c) + c + t};
}

}  // namespace

TEST(RigidBodies, AgreeWithTheDenseRigidSolveAfterArbitraryRigidMotions) {
  for (int n1 : {1, 3}) {
    const BodySetup s = two_bodies(n1, 1.7);
    RigidBodyHydro rb(params());
    rb.set_bodies(s.groups, s.x);
    std::vector<Mat3> Q;
    std::vector<Vec3> X;
    moved_poses(rb, &X, &Q);
    {
      const auto xx = rb.positions(X, Q);
      for (size_t i = 0; i < xx.size(); ++i)
        for (size_t j = i + 1; j < xx.size(); ++j) ASSERT_GT((xx[j] - xx[i]).norm(), 2.0 - 1e-9);
    }
    const auto x = rb.positions(X, Q);
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    rb.evaluate(X, Q, 1.0, A, b);
    // Colloidal loads on the particles (arbitrary), and their body sums about the centroids.
    Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * static_cast<int>(x.size()));
    Eigen::VectorXd Fb = Eigen::VectorXd::Zero(12);
    for (size_t k = 0; k < x.size(); ++k) {
      const Vec3 f(std::sin(1.0 + k), std::cos(2.0 * k), 0.3), t(0.1 * k, -0.2, 0.05);
      F.segment<3>(6 * k) = f;
      F.segment<3>(6 * k + 3) = t;
      const int g = k < 12 ? 0 : 1;
      Fb.segment<3>(6 * g) += f;
      Fb.segment<3>(6 * g + 3) += t + (x[k] - X[g]).cross(f);
    }
    const Eigen::VectorXd dV = A.ldlt().solve(Fb + b);
    Eigen::VectorXd v = dV;
    for (int g = 0; g < 2; ++g) {
      v(6 * g + 2) += X[g].y();  // u_inf = y e_z at the centroid
      v(6 * g + 3) += 0.5;       // omega_inf = 1/2 e_x
    }
    const Eigen::VectorXd ref = dense_body_velocities(s, x, F);
    // Same algebra in another order: agreement to round-off of the 11N solves.
    EXPECT_LT((v - ref).norm(), 1e-9 * ref.norm()) << "n1 = " << n1 << "\n" << v.transpose() << "\n" << ref.transpose();
    EXPECT_LT((A - A.transpose()).norm(), 1e-10 * A.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().minCoeff(), 0.0);
    // Particle loads: the hydrodynamic force on each body balances its colloidal load.
    const Eigen::VectorXd fh = rb.particle_loads(dV);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(12);
    for (size_t k = 0; k < x.size(); ++k) {
      const int g = k < 12 ? 0 : 1;
      sum.segment<3>(6 * g) += fh.segment<3>(6 * k);
      sum.segment<3>(6 * g + 3) += fh.segment<3>(6 * k + 3) + (x[k] - X[g]).cross(fh.segment<3>(6 * k));
    }
    EXPECT_LT((sum + Fb).norm(), 1e-9 * Fb.norm());
  }
}

// Free spins (a rigid network of centres whose spheres spin freely, set_bodies(...,
// true)): the resistance A and the shear drive b against the same projection formed
// densely from StokesianSystem with the far field rebuilt at the lab positions,
// Sigma^T R_FU Sigma and Sigma^T (R_FE : E - R_FU w) (w = -E_inf r on the centres, the
// strain part of the undisturbed flow); algebraically identical, so round-off. Also:
// the spin unknowns of particle loads are torque-free (each sphere's hydrodynamic torque
// balances its colloidal one), and A is symmetric positive definite.
TEST(RigidBodies, FreeSpinsAgreeWithTheDenseProjection) {
  for (int n1 : {1, 3}) {
    const BodySetup s = two_bodies(n1, 1.7);
    RigidBodyHydro rb(params());
    rb.set_bodies(s.groups, s.x, true);
    const int N = static_cast<int>(s.x.size());
    const int m = rb.unknowns();
    ASSERT_EQ(m, 12 + 3 * 12 + (n1 > 1 ? 3 * n1 : 0));
    std::vector<Mat3> Q;
    std::vector<Vec3> X;
    moved_poses(rb, &X, &Q);
    const auto x = rb.positions(X, Q);
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    rb.evaluate(X, Q, 1.0, A, b);
    // The dense projection.
    StokesianSystem sys(params());
    sys.set_positions(x);
    const Eigen::MatrixXd& R = sys.R_FU();
    Eigen::MatrixXd Sig = Eigen::MatrixXd::Zero(6 * N, m);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(6 * N);
    Mat3 E = Mat3::Zero();
    E(1, 2) = E(2, 1) = 0.5;
    for (int k = 0; k < N; ++k) {
      const int g = k < 12 ? 0 : 1;
      const Vec3 r = x[k] - X[g];
      Mat3 cr;
      cr << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
      Sig.block<3, 3>(6 * k, rb.body_column(g)).setIdentity();
      Sig.block<3, 3>(6 * k, rb.body_column(g) + 3) = -cr;
      const int sc = rb.spin_column(k);
      if (sc >= 0)
        Sig.block<3, 3>(6 * k + 3, sc).setIdentity();
      else
        Sig.block<3, 3>(6 * k + 3, rb.body_column(g) + 3).setIdentity();
      w.segment<3>(6 * k) = -E * r;
    }
    const Eigen::MatrixXd Ad = Sig.transpose() * R * Sig;
    const Eigen::VectorXd bd = Sig.transpose() * (sys.R_FE_E(1.0) - R * w);
    EXPECT_LT((A - Ad).norm(), 1e-9 * Ad.norm()) << "n1 = " << n1;
    EXPECT_LT((b - bd).norm(), 1e-9 * bd.norm()) << "n1 = " << n1;
    EXPECT_LT((A - A.transpose()).norm(), 1e-10 * A.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().minCoeff(), 0.0);
    // Forces only (no colloidal torques): the spheres of the network are torque-free.
    Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * N);
    for (int k = 0; k < N; ++k) F.segment<3>(6 * k) = Vec3(std::sin(1.0 + k), std::cos(2.0 * k), 0.3);
    const Eigen::VectorXd dV = A.ldlt().solve(Sig.transpose() * F + b);
    const Eigen::VectorXd fh = rb.particle_loads(dV);
    for (int k = 0; k < N; ++k) {
      if (rb.spin_column(k) >= 0) {
        EXPECT_LT(fh.segment<3>(6 * k + 3).norm(), 1e-9 * fh.norm()) << "particle " << k;
      }
    }
  }
  // Without free spins the unknowns are the bodies' 6 each.
  const BodySetup s = two_bodies(3, 1.7);
  RigidBodyHydro locked(params());
  locked.set_bodies(s.groups, s.x);
  EXPECT_EQ(locked.unknowns(), 12);
  EXPECT_EQ(locked.spin_column(0), -1);
}

TEST(RigidBodies, ParticleLoadsMatchTheGrandResistance) {
  // Per-particle hydrodynamic loads of a rigid motion: -R_FU (U - u_inf) + R_FE : E from
  // the dense grand resistance.
  const BodySetup s = two_bodies(3, 1.2);
  RigidBodyHydro rb(params());
  rb.set_bodies(s.groups, s.x);
  const std::vector<Mat3> Q = {Eigen::AngleAxisd(0.4, Vec3(0, 0, 1)).toRotationMatrix(),
                               Eigen::AngleAxisd(0.9, Vec3(1, 0, 0)).toRotationMatrix()};
  const std::vector<Vec3> X = {rb.initial_centroid(0), rb.initial_centroid(1) + Vec3(0.1, 0, 0)};
  const auto x = rb.positions(X, Q);
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  rb.evaluate(X, Q, 1.0, A, b);
  Eigen::VectorXd dV(12);
  dV << 0.1, -0.2, 0.3, 0.05, 0.02, -0.1, -0.3, 0.1, 0.2, 0.0, 0.4, 0.1;
  const Eigen::VectorXd fh = rb.particle_loads(dV);
  StokesianSystem sys(params());
  sys.set_positions(x);
  Eigen::VectorXd U(6 * static_cast<int>(x.size()));
  for (size_t k = 0; k < x.size(); ++k) {
    const int g = k < 12 ? 0 : 1;
    const Vec3 r = x[k] - X[g];
    const Vec3 V = dV.segment<3>(6 * g) + Vec3(0, 0, X[g].y()), W = dV.segment<3>(6 * g + 3) + Vec3(0.5, 0, 0);
    U.segment<3>(6 * k) = V + W.cross(r);
    U.segment<3>(6 * k + 3) = W;
  }
  const Eigen::VectorXd ref = -sys.R_FU() * (U - sys.undisturbed(1.0)) + sys.R_FE_E(1.0);
  EXPECT_LT((fh - ref).norm(), 1e-9 * ref.norm());
}

TEST(RigidBodies, SingleBodyIsRotationInvariant) {
  // One body: the resistance turns with the body (A(Q) = P A(I) P^T) and a free body in
  // shear gets the same body-frame motion whatever the translation.
  const BodySetup s = two_bodies(1, 1.7);
  std::vector<int> all;
  for (size_t k = 0; k < s.x.size(); ++k) all.push_back(static_cast<int>(k));
  RigidBodyHydro rb(params());
  rb.set_bodies({all}, s.x);
  const Mat3 Q = Eigen::AngleAxisd(1.3, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  Eigen::MatrixXd A0, A1;
  Eigen::VectorXd b0, b1;
  rb.evaluate({rb.initial_centroid(0)}, {Mat3::Identity()}, 1.0, A0, b0);
  rb.evaluate({rb.initial_centroid(0) + Vec3(3, 4, 5)}, {Q}, 1.0, A1, b1);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, 6);
  P.topLeftCorner<3, 3>() = Q;
  P.bottomRightCorner<3, 3>() = Q;
  EXPECT_LT((A1 - P * A0 * P.transpose()).norm(), 1e-10 * A0.norm());
  // And against the dense path at the turned configuration.
  const auto x = rb.positions({rb.initial_centroid(0) + Vec3(3, 4, 5)}, {Q});
  StokesianSystem sys(params());
  sys.set_positions(x);
  const RigidMotion m = sys.solve_rigid({all}, Eigen::VectorXd::Zero(6 * static_cast<int>(x.size())), 1.0);
  const Eigen::VectorXd dV = A1.ldlt().solve(b1);
  const Vec3 X = rb.initial_centroid(0) + Vec3(3, 4, 5);
  EXPECT_LT((dV.head<3>() + Vec3(0, 0, X.y()) - m.velocity[0]).norm(), 1e-9);
  EXPECT_LT((dV.tail<3>() + Vec3(0.5, 0, 0) - m.angular_velocity[0]).norm(), 1e-9);
}

TEST(GroupedFarField, ExactCouplingUnderRelativeMotion) {
  // Two aggregates (a 12-tree and a 3-tree): the grouped far field (set_groups) keeps
  // the larger aggregate's far field while it moves rigidly and couples the smaller
  // one exactly, so after a rigid motion of the big one and an arbitrary motion of the
  // small one R_FU and R_FE : E equal the far field rebuilt from scratch.
  const BodySetup s = two_bodies(3, 1.7);
  HydroParams reuse = params();
  reuse.refresh_fraction = 0.01;
  StokesianSystem grouped(reuse), exact(params());  // params(): refresh 0 (rebuild every call)
  std::vector<int> group_of(s.x.size(), 0);
  for (int k : s.groups[1]) group_of[k] = 1;
  grouped.set_groups(group_of);
  grouped.set_positions(s.x);
  // Turn and move the big aggregate rigidly, the small one otherwise.
  const Mat3 Q = Eigen::AngleAxisd(0.9, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  std::vector<Vec3> x = s.x;
  for (int k : s.groups[0]) x[k] = Q * s.x[k] + Vec3(0.2, 0.1, -0.3);
  const Mat3 Q1 = Eigen::AngleAxisd(0.3, Vec3(0, 0, 1)).toRotationMatrix();
  for (int k : s.groups[1])
    x[k] = Q * (Q1 * (s.x[k] - s.x[s.groups[1][0]]) + s.x[s.groups[1][0]]) + Vec3(0.1, 0.3, -0.2);
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = i + 1; j < x.size(); ++j) ASSERT_GT((x[j] - x[i]).norm(), 2.0 - 1e-9);
  grouped.set_positions(x);
  exact.set_positions(x);
  EXPECT_EQ(grouped.reuse_stats().far_field_builds, 1) << "the big aggregate's far field was kept";
  EXPECT_EQ(grouped.reuse_stats().far_field_rotations, 1);
  // Block inversion is exact: agreement to round-off.
  EXPECT_LT((grouped.R_FU() - exact.R_FU()).norm(), 1e-10 * exact.R_FU().norm());
  EXPECT_LT((grouped.R_FE_E(1.0) - exact.R_FE_E(1.0)).norm(), 1e-10 * exact.R_FE_E(1.0).norm());
  // Without groups, the same reuse rule must rebuild (the pair vectors between the
  // aggregates changed by far more than 1 %).
  StokesianSystem single(reuse);
  single.set_positions(s.x);
  single.set_positions(x);
  EXPECT_EQ(single.reuse_stats().far_field_builds, 2);
}
