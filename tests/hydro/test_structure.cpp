// Structural properties of the grand resistance that hold exactly for any
// configuration (symmetry, positive definiteness, frame covariance, continuity of the
// near-field correction, far-field limit), solver identities, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "hydro/stokesian_system.hpp"

using namespace shearagg::hydro;
using V3 = Eigen::Vector3d;

namespace {
// Random non-overlapping configuration: n spheres, each new one placed at a random
// direction from a random existing one with a gap drawn log-uniformly in
// [1e-5, 1] a (so near-contact pairs, including gaps below delta, are present).
std::vector<V3> random_cluster(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<V3> x = {V3(0, 0, 0)};
  while (static_cast<int>(x.size()) < n) {
    const V3& base = x[static_cast<size_t>(u(rng) * x.size())];
    V3 dir(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
    if (dir.norm() < 0.1) continue;
    const double gap = std::pow(10.0, -5 + 5 * u(rng));
    const V3 c = base + dir.normalized() * (2 + gap);
    bool ok = true;
    for (const auto& y : x) ok = ok && (c - y).norm() >= 2 + 1e-5;
    if (ok) x.push_back(c);
  }
  return x;
}
Eigen::MatrixXd block_rotation(const Eigen::Matrix3d& Q, int n6) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n6, n6);
  for (int k = 0; k < n6 / 3; ++k) B.block<3, 3>(3 * k, 3 * k) = Q;
  return B;
}
}  // namespace

// R_FU is symmetric positive definite (Cholesky succeeds, smallest eigenvalue > 0).
TEST(Structure, SymmetricPositiveDefinite) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    StokesianSystem sys;
    sys.set_positions(random_cluster(12, seed));
    const Eigen::MatrixXd& R = sys.R_FU();
    EXPECT_LT((R - R.transpose()).norm(), 1e-12 * R.norm()) << "seed " << seed;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "seed " << seed;
    EXPECT_GT(sys.lubrication_pairs(), 10);
  }
}

// Rotating the configuration by Q rotates R_FU (R(Qx) = Q R(x) Q^T blockwise) and
// R_FE : E for the rotated flow gradient Q G Q^T; translating changes nothing (R) and
// adds u_inf(c) to every free-particle velocity (Galilean invariance of linear flows).
TEST(Structure, FrameCovariance) {
  const auto x = random_cluster(8, 7);
  const Eigen::Matrix3d Q = (Eigen::AngleAxisd(0.7, V3(1, 2, -0.5).normalized())).toRotationMatrix();
  const V3 c(3.0, -1.5, 2.25);
  std::vector<V3> xq, xt;
  for (const auto& p : x) {
    xq.push_back(Q * p);
    xt.push_back(p + c);
  }
  StokesianSystem s0, sq, st;
  s0.set_positions(x);
  sq.set_positions(xq);
  st.set_positions(xt);
  const Eigen::MatrixXd B = block_rotation(Q, 48);
  const Eigen::MatrixXd& R0 = s0.R_FU();
  EXPECT_LT((sq.R_FU() - B * R0 * B.transpose()).norm(), 1e-10 * R0.norm());
  EXPECT_LT((st.R_FU() - R0).norm(), 1e-12 * R0.norm());
  const Eigen::Matrix3d G = StokesianSystem::shear_gradient(1.0);
  const Eigen::VectorXd f0 = s0.R_FE_E(G), fq = sq.R_FE_E(Q * G * Q.transpose());
  EXPECT_LT((fq - B * f0).norm(), 1e-10 * f0.norm());
  Eigen::VectorXd F = Eigen::VectorXd::Zero(48);
  F(0) = 0.3, F(13) = -0.2, F(29) = 0.1;
  const Motion m0 = s0.solve_free(F, 1.0), mt = st.solve_free(F, 1.0);
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(48);
  for (int k = 0; k < 8; ++k) shift(6 * k + 2) = c.y();  // u_inf(c) = gdot c_y e_z
  EXPECT_LT((mt.U_Omega - m0.U_Omega - shift).norm(), 1e-10 * m0.U_Omega.norm());
  EXPECT_LT((mt.stresslet - m0.stresslet).norm(), 1e-10 * m0.stresslet.norm());
}

// The near-field correction is continuous at the edge of its range and vanishes
// there: correction(h) = R_FU(default) - R_FU(no near field) for a pair at gap h.
TEST(Structure, LubricationVanishesContinuouslyAtRangeEdge) {
  HydroParams def;
  HydroParams off;  // near field only below 2.1e-4 a gap: none at the gaps tested
  off.lubrication_full_gap = 2e-4;
  off.lubrication_range = 2.1e-4;
  auto correction = [&](double h) {
    StokesianSystem a(def), b(off);
    const std::vector<V3> x = {V3(0, 0, 0), V3(0.6 * (2 + h), 0.8 * (2 + h), 0)};
    a.set_positions(x);
    b.set_positions(x);
    return Eigen::MatrixXd(a.R_FU() - b.R_FU());
  };
  const double edge = def.lubrication_range;
  const double full = correction(def.lubrication_full_gap).norm();
  EXPECT_GT(full, 1e-3);  // a real correction inside the range
  EXPECT_EQ(correction(edge + 1e-9).norm(), 0.0);
  // C2 taper: correction(edge - e) ~ 10 e^3 (e in units of the taper width 1 a) times
  // the untapered correction, which is smaller than `full`.
  for (double e : {1e-2, 1e-3}) EXPECT_LT(correction(edge - e).norm(), 11 * e * e * e * full) << e;
  // and it shrinks monotonically across the taper
  double prev = full;
  for (double h = def.lubrication_full_gap + 0.1; h < edge; h += 0.1) {
    const double c = correction(h).norm();
    EXPECT_LT(c, prev) << h;
    prev = c;
  }
}

// Far apart, force-free particles follow the undisturbed flow: the disturbance of a
// force-free sphere in shear decays as (a/r)^2, so at r = 1e3 a the relative velocity
// is below 1e-5 gdot a.
TEST(Structure, FarApartFollowTheFlow) {
  StokesianSystem sys;
  sys.set_positions({V3(0, 0, 0), V3(1000, 300, -200), V3(-400, 900, 1000)});
  const Motion m = sys.solve_free(Eigen::VectorXd::Zero(18), 1.0);
  EXPECT_LT((m.U_Omega - sys.undisturbed(1.0)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(sys.lubrication_pairs(), 0);
}

// solve_rigid with every particle its own group is solve_free; a rigid group satisfies
// its force/torque balance and moves rigidly.
TEST(Structure, RigidSolverIdentities) {
  StokesianSystem sys;
  const auto x = random_cluster(7, 11);
  sys.set_positions(x);
  Eigen::VectorXd F = Eigen::VectorXd::Random(42);
  const Motion free = sys.solve_free(F, 1.0);
  const RigidMotion single = sys.solve_rigid({}, F, 1.0);
  EXPECT_LT((single.particles.U_Omega - free.U_Omega).norm(), 1e-10 * free.U_Omega.norm());
  const std::vector<int> grp = {0, 2, 3, 5};
  const RigidMotion rm = sys.solve_rigid({grp}, F, 1.0);
  const Eigen::VectorXd dU = rm.particles.U_Omega - sys.undisturbed(1.0);
  const Eigen::VectorXd FH = -sys.R_FU() * dU + sys.R_FE_E(1.0);
  V3 f = V3::Zero(), t = V3::Zero();
  for (int k : grp) {
    const V3 r = x[k] - rm.centroid[0];
    const V3 Fk = FH.segment<3>(6 * k) + F.segment<3>(6 * k);
    f += Fk;
    t += FH.segment<3>(6 * k + 3) + F.segment<3>(6 * k + 3) + r.cross(Fk);
    const V3 Uk = rm.velocity[0] + rm.angular_velocity[0].cross(r);
    EXPECT_LT((rm.particles.U_Omega.segment<3>(6 * k) - Uk).norm(), 1e-10);
    EXPECT_LT((rm.particles.U_Omega.segment<3>(6 * k + 3) - rm.angular_velocity[0]).norm(), 1e-10);
  }
  EXPECT_LT(f.norm() + t.norm(), 1e-9 * F.norm());
  for (int k : {1, 4, 6}) {  // free particles: their own balance
    const Eigen::Matrix<double, 6, 1> b = FH.segment<6>(6 * k) + F.segment<6>(6 * k);
    EXPECT_LT(b.norm(), 1e-9 * F.norm());
  }
}

// (R/dt - J) x = b is solved exactly (residual), for a symmetric negative J (Cholesky)
// and a non-symmetric J (LU fallback).
TEST(Structure, ShiftedSolve) {
  StokesianSystem sys;
  sys.set_positions(random_cluster(5, 3));
  const Eigen::VectorXd b = Eigen::VectorXd::Random(30);
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(30, 30);
  for (const Eigen::MatrixXd& J : {Eigen::MatrixXd(-A * A.transpose()), Eigen::MatrixXd(50 * A)}) {
    const Eigen::VectorXd x = sys.solve_shifted(J, 1e-2, b);
    EXPECT_LT((sys.R_FU() / 1e-2 * x - J * x - b).norm(), 1e-9 * b.norm());
  }
  EXPECT_LT((sys.R_FU() * sys.solve_resistance(b) - b).norm(), 1e-10 * b.norm());
}

// Reuse: with refresh_fraction f, a move that changes every separation vector by less
// than f keeps the far field (lubrication still updated); a larger move rebuilds it.
TEST(Structure, ReuseCriterion) {
  HydroParams p;
  p.refresh_fraction = 0.01;
  StokesianSystem sys(p);
  auto x = random_cluster(6, 5);
  sys.set_positions(x);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 1);
  auto y = x;
  y[1] += V3(0.004, 0, 0);  // < 1 % of every distance (>= 2)
  sys.set_positions(y);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 1);
  EXPECT_EQ(sys.reuse_stats().far_field_reuses, 1);
  EXPECT_GT(sys.reuse_stats().last_max_change, 0.0);
  y[1] += V3(0.05, 0, 0);
  sys.set_positions(y);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 2);
  // the reused far field differs from a fresh one only by the far-field change
  StokesianSystem fresh;
  y[2] += V3(0, 0.005, 0);
  sys.set_positions(y);
  fresh.set_positions(y);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 2);
  const double rel = (sys.R_FU() - fresh.R_FU()).norm() / fresh.R_FU().norm();
  EXPECT_GT(rel, 0.0);
  EXPECT_LT(rel, 1e-2);
}

// Rotated reuse is exact for a rigid motion: the far-field grand mobility of Q x + t is
// Q M(x) Q^T (frame covariance), so a far field kept from x and turned by the Kabsch
// rotation must equal a fresh build at Q x + t: R_FU, R_FE : E, velocities and
// stresslets to round-off (1e-10 relative: the fresh and the turned matrices are
// computed along different paths, each to ~1e-13; the stage factorizations amplify it
// by at most the conditioning, ~1e3 here).
TEST(Structure, RotatedReuseIsExactForRigidMotion) {
  HydroParams p;
  p.refresh_fraction = 0.01;
  StokesianSystem sys(p), fresh(p);
  auto x = random_cluster(6, 5);
  sys.set_positions(x);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, V3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  for (auto& v : x) v = Q * v + V3(0.4, -1.1, 2.0);
  sys.set_positions(x);
  fresh.set_positions(x);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 1);
  EXPECT_EQ(sys.reuse_stats().far_field_rotations, 1);
  EXPECT_LT(sys.reuse_stats().last_max_change, 1e-12);
  const auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); };
  EXPECT_LT(rel(sys.R_FU(), fresh.R_FU()), 1e-10);
  EXPECT_LT(rel(sys.R_FE_E(1.0), fresh.R_FE_E(1.0)), 1e-10);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(36);
  F[3] = 1.0;  // a torque on particle 0 and a force on particle 4
  F[6 * 4 + 1] = -2.0;
  const Motion a = sys.solve_free(F, 1.0), b = fresh.solve_free(F, 1.0);
  EXPECT_LT(rel(a.U_Omega, b.U_Omega), 1e-10);
  EXPECT_LT(rel(a.stresslet, b.stresslet), 1e-10);
  // A deformation beyond the fraction still rebuilds.
  x[3] += V3(0.2, 0, 0);
  sys.set_positions(x);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 2);
}

// The reuse policies of set_positions (FarFieldUpdate). A rigid rotation by less than the
// fraction: KeepOrTurn keeps the far field in its old orientation (an error of the order
// of the angle in the far-field part), Turn and TurnNoRebuild turn it by the best fit, exact for a rigid
// motion (1e-10 relative: see RotatedReuseIsExactForRigidMotion). A deformation beyond
// the fraction: TurnNoRebuild does not rebuild (the stages of one step), the next Turn
// call does.
TEST(Structure, FarFieldUpdatePolicies) {
  HydroParams p;
  p.refresh_fraction = 0.01;
  using U = StokesianSystem::FarFieldUpdate;
  const auto x0 = random_cluster(6, 5);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.004, V3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  auto x = x0;
  for (auto& v : x) v = Q * v;
  StokesianSystem fresh(p);
  fresh.set_positions(x);
  const auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); };
  for (U u : {U::KeepOrTurn, U::Turn, U::TurnNoRebuild}) {
    StokesianSystem sys(p);
    sys.set_positions(x0);
    sys.set_positions(x, u);
    EXPECT_EQ(sys.reuse_stats().far_field_builds, 1);
    if (u == U::KeepOrTurn) {
      // the far field still in x0's orientation: measured 4.5e-6 (R_FU is dominated by
      // the exact self and lubrication terms), far above the round-off of a turned one
      EXPECT_GT(rel(sys.R_FU(), fresh.R_FU()), 1e-7);
    } else {
      EXPECT_LT(rel(sys.R_FU(), fresh.R_FU()), 1e-10);
    }
  }
  StokesianSystem sys(p);
  sys.set_positions(x0);
  auto y = x0;
  y[3] += V3(0.2, 0, 0);  // beyond the fraction
  sys.set_positions(y, U::TurnNoRebuild);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 1);
  EXPECT_GT(sys.reuse_stats().last_max_change, p.refresh_fraction);
  sys.set_positions(y, U::Turn);
  EXPECT_EQ(sys.reuse_stats().far_field_builds, 2);
}

// Follow (the stage points of one step): the rotation chosen by the last call that was not
// Follow, composed with the best fit from that call's positions. At those positions it is
// that call's far field (to round-off); after a further rigid rotation it equals a fresh build
// (the turned far field of a rigid motion is exact); beyond the fraction it does not
// rebuild, and the next KeepOrTurn call does.
TEST(Structure, FollowTurnsTheStartsFarFieldAndNeverRebuilds) {
  HydroParams p;
  p.refresh_fraction = 0.01;
  using U = StokesianSystem::FarFieldUpdate;
  const auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); };
  const auto x0 = random_cluster(6, 5);
  const auto turned = [&](const std::vector<V3>& x, double angle) {
    const Eigen::Matrix3d Q = Eigen::AngleAxisd(angle, V3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    std::vector<V3> y = x;
    for (auto& v : y) v = Q * v + V3(0.1, -0.2, 0.3);
    return y;
  };
  const auto x1 = turned(x0, 0.004);  // within the fraction: KeepOrTurn keeps x0's orientation
  StokesianSystem sys(p);
  sys.set_positions(x0);
  sys.set_positions(x1, U::KeepOrTurn);
  const Eigen::MatrixXd kept = sys.R_FU();
  sys.set_positions(x1, U::Follow);  // at the anchor: the anchor's far field (the best fit
  // of a configuration onto itself is the identity up to the SVD's round-off: 1.5e-14)
  EXPECT_LT(rel(sys.R_FU(), kept), 1e-12);
  // A further rigid rotation from the anchor: turned on top of the kept orientation, so
  // the far field in use is x0's turned to x0 -> x1 (kept) then x1 -> x2 (followed):
  // equal to the KeepOrTurn far field at x1 turned by the same rotation.
  const auto x2 = turned(x1, 0.003);
  sys.set_positions(x2, U::Follow);
  StokesianSystem ref(p);
  ref.set_positions(x0);
  ref.set_positions(x2, U::Turn);  // x0's far field turned straight to x2 (best fit)
  // KeepOrTurn's kept orientation at x1 lags x1 by 0.004 rad; Follow carries that lag
  // (it is smooth within the step, not more accurate), so it differs from the best fit
  // by the KeepOrTurn error (4.5e-6 in FarFieldUpdatePolicies), not by round-off.
  EXPECT_GT(rel(sys.R_FU(), ref.R_FU()), 1e-7);
  // From a fresh build (no lag) Follow is exact for rigid motion.
  StokesianSystem sys2(p), fresh(p);
  sys2.set_positions(x1);
  sys2.set_positions(x2, U::Follow);
  fresh.set_positions(x2);
  EXPECT_LT(rel(sys2.R_FU(), fresh.R_FU()), 1e-10);
  EXPECT_EQ(sys2.reuse_stats().far_field_builds, 1);
  // Beyond the fraction: no rebuild under Follow, the next KeepOrTurn rebuilds.
  auto y = x1;
  y[3] += V3(0.2, 0, 0);
  sys2.set_positions(y, U::Follow);
  EXPECT_EQ(sys2.reuse_stats().far_field_builds, 1);
  EXPECT_GT(sys2.reuse_stats().last_max_change, p.refresh_fraction);
  sys2.set_positions(y, U::KeepOrTurn);
  EXPECT_EQ(sys2.reuse_stats().far_field_builds, 2);
}

TEST(BadInput, ErrorsNotCrashes) {
  StokesianSystem sys;
  EXPECT_THROW(sys.set_positions({}), shearagg::Error);
  try {
    sys.set_positions({});
  } catch (const shearagg::Error& e) {
    EXPECT_EQ(e.kind(), shearagg::ErrorKind::Input);
  }
  EXPECT_THROW(sys.set_positions({V3(0, 0, 0), V3(std::nan(""), 0, 0)}), shearagg::Error);
  EXPECT_THROW(sys.set_positions({V3(0, 0, 0), V3(INFINITY, 0, 0)}), shearagg::Error);
  try {
    sys.set_positions({V3(0, 0, 0), V3(1.5, 0, 0)});  // gap -0.5 a
    FAIL() << "overlap accepted";
  } catch (const shearagg::Error& e) {
    EXPECT_EQ(e.kind(), shearagg::ErrorKind::Numerical);
  }
  // a JKR-like contact (gap -0.004 a) is accepted and uses the h = delta correction
  EXPECT_NO_THROW(sys.set_positions({V3(0, 0, 0), V3(1.996, 0, 0)}));
  EXPECT_THROW(sys.solve_free(Eigen::VectorXd::Zero(5), 1.0), shearagg::Error);
  EXPECT_THROW(sys.solve_free(Eigen::VectorXd::Constant(12, std::nan("")), 1.0), shearagg::Error);
  EXPECT_THROW(sys.solve_rigid({{0, 7}}, Eigen::VectorXd::Zero(12), 1.0), shearagg::Error);
  EXPECT_THROW(sys.solve_rigid({{0, 1}, {1}}, Eigen::VectorXd::Zero(12), 1.0), shearagg::Error);
  HydroParams bad;
  bad.lubrication_range = 0.5;  // below full gap
  EXPECT_THROW(StokesianSystem{bad}, shearagg::Error);
}

// Reuse accuracy against the exact reference (a full re-inversion at every step): two
// small rigid aggregates carried by the shear; with refresh fraction f the velocity
// error stays below f of the disturbance motion (measured ~0.35 f, docs/hydro.md).
TEST(Structure, ReuseErrorBoundedByFraction) {
  auto x = random_cluster(5, 21);
  for (const V3& p : random_cluster(5, 22)) x.push_back(p + V3(0.5, 3.0, -9.0));
  std::vector<std::vector<int>> groups = {{0, 1, 2, 3, 4}, {5, 6, 7, 8, 9}};
  HydroParams p;
  p.refresh_fraction = 0.02;
  StokesianSystem reuse(p), full;
  const Eigen::VectorXd F = Eigen::VectorXd::Zero(60);
  double worst = 0;
  for (int step = 0; step < 40; ++step) {
    reuse.set_positions(x);
    full.set_positions(x);
    const RigidMotion a = reuse.solve_rigid(groups, F, 1.0), b = full.solve_rigid(groups, F, 1.0);
    const double dist = (b.particles.U_Omega - full.undisturbed(1.0)).norm();
    worst = std::max(worst, (a.particles.U_Omega - b.particles.U_Omega).norm() / dist);
    for (int k = 0; k < 10; ++k) x[k] += 0.01 * b.particles.U_Omega.segment<3>(6 * k);
  }
  EXPECT_GT(reuse.reuse_stats().far_field_reuses, 5);  // the strategy was exercised
  EXPECT_LT(worst, p.refresh_fraction);
  EXPECT_GT(worst, 0.0);
}

// Mobility solves by conjugate gradients preconditioned with the factor of an earlier
// configuration turned by the best-fit rotation (HydroParams::iterative_*). After a
// rigid motion plus a small deformation of a 30-sphere cluster with near-contact pairs
// the solve is iterative and equals a fresh factorization's to 1e-8 relative (the
// stopping rule is 1e-10 on the preconditioned residual, about the relative error for a
// preconditioner close to R_FU; 1e-8 leaves room for the conditioning of R_FU). After a
// large deformation it falls back to a factorization, which is exact to round-off. Below
// iterative_min_particles it is never used.
TEST(Structure, IterativeSolvesEqualTheFactorization) {
  HydroParams p;
  p.refresh_fraction = 0.01;
  p.iterative_min_particles = 30;
  StokesianSystem sys(p);
  auto x = random_cluster(30, 11);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(180);
  F[3] = 1.0;
  F[6 * 17 + 1] = -2.0;
  F[6 * 29 + 2] = 0.5;
  sys.set_positions(x);
  sys.solve_free(F, 1.0);  // factors: the preconditioner of the next solves
  EXPECT_EQ(sys.reuse_stats().iterative_solves, 0);
  const auto rel = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); };
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.02, V3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1e-4);
  for (auto& v : x) v = Q * v + V3(0.01, 0, -0.02) + V3(g(rng), g(rng), g(rng));
  sys.set_positions(x);
  // The same system factored: a copy starts without a factor (FactorSlot), so it solves
  // by factorization with the same R_FU (the far field as the reuse rule left it).
  StokesianSystem fresh = sys;
  const Motion a = sys.solve_free(F, 1.0), b = fresh.solve_free(F, 1.0);
  EXPECT_EQ(sys.reuse_stats().iterative_solves, 1);
  EXPECT_EQ(fresh.reuse_stats().iterative_solves, 0);  // it factored
  EXPECT_EQ(fresh.reuse_stats().iterative_fallbacks, 0);
  EXPECT_LT(rel(a.U_Omega, b.U_Omega), 1e-8);
  std::printf("iterative solve: %ld iterations, relative difference %.1e\n", sys.reuse_stats().iterative_iterations,
              rel(a.U_Omega, b.U_Omega));
  // A large deformation (one sphere moved by 0.5 a, half the pairs' near field changed):
  // fall back or converge, and equal either way.
  x[7] += V3(0.5, 0.3, 0);
  x[21] += V3(-0.4, 0, 0.5);
  for (auto& v : x) v = Q * v;
  sys.set_positions(x);
  StokesianSystem fresh2 = sys;
  const Motion c = sys.solve_free(F, 1.0), d = fresh2.solve_free(F, 1.0);
  EXPECT_EQ(sys.reuse_stats().iterative_solves + sys.reuse_stats().iterative_fallbacks, 2);
  EXPECT_LT(rel(c.U_Omega, d.U_Omega), 1e-8);
  // Below the size switch: always the factorization.
  p.iterative_min_particles = 31;
  StokesianSystem small(p);
  small.set_positions(x);
  small.solve_free(F, 1.0);
  for (auto& v : x) v = Q * v;
  small.set_positions(x);
  small.solve_free(F, 1.0);
  EXPECT_EQ(small.reuse_stats().iterative_solves + small.reuse_stats().iterative_fallbacks, 0);
}
