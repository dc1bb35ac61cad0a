// Grand resistance assembly and solvers (docs/model.md section 3, E8; section 5, E18).
//
// Far field: the 11N x 11N grand mobility (Durlofsky, Brady & Bossis 1987) is stored in
// the order [S (5N); FT (6N)] and Cholesky-factorised, M' = L L^T. With L =
// [[L_e, 0], [X, L_s]], L_s L_s^T is the Schur complement M_uu - M_ue M_ee^-1 M_eu, whose
// inverse is the far-field R_FU (the FT block of M^-1): R_FU^inf = L_s^-T L_s^-1. All
// other far-field products (R_FE : E, stresslets) are O(N^2) triangular solves with L.
// Near field: pairwise blocks of (exact two-sphere resistance - two-body far field),
// lubrication_scalars() in far_field.cpp, evaluated at h = max(h, delta) and tapered to
// zero between lubrication_full_gap and lubrication_range (HydroParams).
#include "hydro/stokesian_system.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "hydro/far_field.hpp"

namespace shearagg::hydro {

namespace {
// dst = D src D^T for D = diag(Q, Q, ...) (3 x 3 blocks), src symmetric: every 3 x 3
// block turned, Q B_ij Q^T. As two passes over block columns with a transpose between
// them, (src D^T)^T D^T = D src D^T: each pass a product of n x 3 column panels with
// Q^T, contiguous and vectorized, instead of 4 n^2 / 9 separate 3 x 3 products (a turned
// set_positions with its R_FU 9-21 % faster at N = 50-200: BM_TurnedFarField,
// docs/performance.md "Turning the far field").
void turn_blocks(const Eigen::MatrixXd& src, const Eigen::Matrix3d& Q, Eigen::MatrixXd& dst) {
  const Eigen::Index n = src.rows();
  const Eigen::Matrix3d QT = Q.transpose();
  dst.resize(n, n);
  for (Eigen::Index j = 0; j < n; j += 3) dst.middleCols<3>(j).noalias() = src.middleCols<3>(j) * QT;
  dst.transposeInPlace();
  Eigen::Matrix<double, Eigen::Dynamic, 3> panel(n, 3);
  for (Eigen::Index j = 0; j < n; j += 3) {
    panel.noalias() = dst.middleCols<3>(j) * QT;
    dst.middleCols<3>(j) = panel;
  }
}

inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;  // m w = r x w
}
}  // namespace

StokesianSystem::StokesianSystem(HydroParams params) : p_(params) {
  if (!(p_.radius > 0) || !(p_.viscosity > 0) || !(p_.lubrication_cutoff > 0) ||
      !(p_.lubrication_full_gap >= p_.lubrication_cutoff) || !(p_.lubrication_range > p_.lubrication_full_gap) ||
      !(p_.refresh_fraction >= 0) || !(p_.min_gap < p_.lubrication_cutoff))
    fail(ErrorKind::Config,
         "hydro: invalid HydroParams (need radius, viscosity, lubrication_cutoff > 0, cutoff <= full_gap < "
         "range, refresh_fraction >= 0, min_gap < cutoff)");
}

void StokesianSystem::validate(const std::vector<Eigen::Vector3d>& x) const {
  if (x.empty()) fail(ErrorKind::Input, "hydro: empty particle set");
  for (size_t i = 0; i < x.size(); ++i)
    if (!x[i].allFinite()) fail(ErrorKind::Numerical, "hydro: non-finite position of particle " + std::to_string(i));
  const double a = p_.radius;
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = i + 1; j < x.size(); ++j) {
      const double h = (x[j] - x[i]).norm() / a - 2.0;
      if (h < p_.min_gap)
        fail(ErrorKind::Numerical, "hydro: particles " + std::to_string(i) + " and " + std::to_string(j) +
                                       " overlap (gap " + std::to_string(h) + " a < min_gap " +
                                       std::to_string(p_.min_gap) + " a)");
    }
}

namespace {
double max_pair_change(const std::vector<Eigen::Vector3d>& x0, const std::vector<Eigen::Vector3d>& x1,
                       const Eigen::Matrix3d& Q) {
  double worst = 0;
  for (size_t i = 0; i < x1.size(); ++i)
    for (size_t j = i + 1; j < x1.size(); ++j) {
      const Eigen::Vector3d r0 = x0[j] - x0[i];
      worst = std::max(worst, ((x1[j] - x1[i]) - Q * r0).norm() / r0.norm());
    }
  return worst;
}
// Kabsch: the proper rotation Q minimizing sum_k |Q (x0_k - c0) - (x1_k - c1)|^2.
Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : x) c += p;
  return c / static_cast<double>(x.size());
}
Eigen::Matrix3d best_rotation(const std::vector<Eigen::Vector3d>& x0, const std::vector<Eigen::Vector3d>& x1) {
  const Eigen::Vector3d c0 = centroid(x0), c1 = centroid(x1);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < x1.size(); ++k) H += (x0[k] - c0) * (x1[k] - c1).transpose();
  if (!(H.norm() > 0)) return Eigen::Matrix3d::Identity();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}
}  // namespace

// The far field to use at x, by the policy of the call (FarFieldUpdate):
// - KeepOrTurn: keep the rotation in use while it is within refresh_fraction, else turn
//   to the best fit while that is, else rebuild;
// - Turn: always turn to the best fit, rebuild when it is not within refresh_fraction;
// - TurnNoRebuild: always turn to the best fit, never rebuild a valid far field;
// - Follow: the anchor's rotation composed with the best fit from the anchor's positions
//   to x, never rebuild a valid far field.
// Within refresh_fraction in every pair vector either way, except TurnNoRebuild and
// Follow, which an integrator uses only between two calls that may rebuild (the stages
// of one step).
StokesianSystem::FarFieldAction StokesianSystem::reuse_action(const std::vector<Eigen::Vector3d>& ref,
                                                              const std::vector<Eigen::Vector3d>& x, bool valid,
                                                              const Eigen::Matrix3d& Q_in_use, FarFieldUpdate update,
                                                              const std::vector<Eigen::Vector3d>& anchor,
                                                              const Eigen::Matrix3d& Q_anchor, Eigen::Matrix3d* Q) {
  *Q = Q_in_use;
  if (!valid || ref.size() != x.size() || p_.refresh_fraction <= 0) return FarFieldAction::Rebuild;
  if (update == FarFieldUpdate::Follow && anchor.size() == x.size()) {
    *Q = best_rotation(anchor, x) * Q_anchor;
    stats_.last_max_change = max_pair_change(ref, x, *Q);
    return *Q == Q_in_use ? FarFieldAction::Keep : FarFieldAction::Rotate;
  }
  if (update == FarFieldUpdate::KeepOrTurn) {
    const double keep = max_pair_change(ref, x, Q_in_use);
    stats_.last_max_change = keep;
    if (keep <= p_.refresh_fraction) return FarFieldAction::Keep;
  }
  *Q = best_rotation(ref, x);
  const double turned = max_pair_change(ref, x, *Q);
  stats_.last_max_change = turned;
  return turned <= p_.refresh_fraction || update == FarFieldUpdate::TurnNoRebuild ? FarFieldAction::Rotate
                                                                                  : FarFieldAction::Rebuild;
}

void StokesianSystem::rotate_far_field(const Eigen::Matrix3d& Q) {
  Q_ = Q;
  rotated_ = !Q.isIdentity(0.0);
  rfe_valid_ = false;
  if (!rotated_) {
    Rinf_uu_ = Rinf_ref_;
    D5_.setIdentity();
    return;
  }
  for (int q = 0; q < 5; ++q) D5_.col(q) = to_basis(Q * from_basis(Vec5::Unit(q)) * Q.transpose());
  turn_blocks(Rinf_ref_, Q, Rinf_uu_);  // 3 x 3 blocks: U and Omega of every particle
  ++stats_.far_field_rotations;
}

void StokesianSystem::invalidate_far_field() {
  far_valid_ = false;
  if (n_ > 0) {
    build_far_field();
    invalidate_R_FU();
  }
}

void StokesianSystem::set_groups(const std::vector<int>& group_of) {
  if (p_.stresslets && !group_of.empty())
    fail(ErrorKind::Internal, "hydro: grouped far field without stresslets only (HydroParams::stresslets)");
  group_of_ = group_of;
  g0_.clear();
  g1_.clear();
  std::vector<int> a, b;
  for (size_t k = 0; k < group_of.size(); ++k) {
    if (group_of[k] != 0 && group_of[k] != 1) fail(ErrorKind::Internal, "hydro: group ids must be 0 or 1");
    (group_of[k] == 0 ? a : b).push_back(static_cast<int>(k));
  }
  if (b.size() > a.size()) std::swap(a, b);
  if (!b.empty() && static_cast<int>(b.size()) <= max_coupled_particles) {
    g0_ = a;
    g1_ = b;
  }
  g0_valid_ = false;
  far_valid_ = false;
}

void StokesianSystem::set_positions(const std::vector<Eigen::Vector3d>& x, FarFieldUpdate update) {
  validate(x);
  if (grouped_active() && x.size() == group_of_.size()) {
    set_positions_grouped(x, update);
    return;
  }
  Eigen::Matrix3d Q;
  const FarFieldAction act = reuse_action(x_ref_, x, far_valid_ && static_cast<int>(x.size()) == n_, Q_, update,
                                          x_anchor_, Q_anchor_, &Q);
  n_ = static_cast<int>(x.size());
  x_ = x;
  if (act == FarFieldAction::Rebuild) {
    build_far_field();
    stats_.last_max_change = 0;
  } else {
    ++stats_.far_field_reuses;
    if (act == FarFieldAction::Rotate) rotate_far_field(Q);
  }
  if (update != FarFieldUpdate::Follow) {
    x_anchor_ = x;
    Q_anchor_ = Q_;
  }
  build_lubrication();
  invalidate_R_FU();
}

// Two groups: the far field of g0 (reference frame, turned by G0Q_) and the exact
// coupling to g1 by the Schur complement (set_groups). All blocks are computed in the
// reference frame of g0, y = Q^T (x - c) + c_ref, and R_FU^inf is turned to the lab.
void StokesianSystem::set_positions_grouped(const std::vector<Eigen::Vector3d>& x, FarFieldUpdate update) {
  n_ = static_cast<int>(x.size());
  x_ = x;
  const int N0 = static_cast<int>(g0_.size()), N1 = static_cast<int>(g1_.size());
  const double a = p_.radius, mu = p_.viscosity;
  std::vector<Eigen::Vector3d> x0(static_cast<size_t>(N0)), x1(static_cast<size_t>(N1));
  for (int k = 0; k < N0; ++k) x0[k] = x[g0_[k]];
  for (int l = 0; l < N1; ++l) x1[l] = x[g1_[l]];
  // The reuse rule for g0 alone.
  Eigen::Matrix3d Q;
  const FarFieldAction act = reuse_action(x0_ref_, x0, g0_valid_, G0Q_, update, x0_anchor_, G0Q_anchor_, &Q);
  const bool rebuild = act == FarFieldAction::Rebuild;
  if (act == FarFieldAction::Rotate) {
    G0Q_ = Q;
    ++stats_.far_field_rotations;
  }
  if (rebuild) {
    const int n5 = 5 * N0, n6 = 6 * N0, n11 = 11 * N0;
    // The Cholesky factor of g0's grand mobility in the [S; FT] order of
    // build_far_field, kept: M_00^-1 is applied by two triangular solves (solve_g0), and
    // its FT block is L_s^-T L_s^-1 as in build_far_field (no explicit 11 N_0 inverse).
    G0fac_ = grand_mobility(x0, a, mu, true);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(G0fac_);
    if (llt.info() != Eigen::Success)
      fail(ErrorKind::Numerical, "hydro: far-field grand mobility is not positive definite (overlapping particles?)");
    G0perm_.resize(static_cast<size_t>(n11));
    for (int k = 0; k < N0; ++k)
      for (int l = 0; l < 11; ++l) G0perm_[11 * k + l] = l < 6 ? n5 + 6 * k + l : 5 * k + (l - 6);
    inverse_gram(G0fac_.bottomRightCorner(n6, n6), W_, G0uu_);
    // M_00^-1 [0; E_q] (the strain part of R_FE) for the five basis tensors.
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n11, 5);
    for (int k = 0; k < N0; ++k)
      for (int q = 0; q < 5; ++q) E(11 * k + 6 + q, q) = 1.0;
    G0e_ = solve_g0(E);
    x0_ref_ = x0;
    G0Q_.setIdentity();
    G0c_ref_ = centroid(x0);
    g0_valid_ = true;
    ++stats_.far_field_builds;
    stats_.last_max_change = 0;
  } else {
    ++stats_.far_field_reuses;
  }
  G0c_ = centroid(x0);
  if (update != FarFieldUpdate::Follow) {
    x0_anchor_ = x0;
    G0Q_anchor_ = G0Q_;
  }
  const Eigen::Matrix3d QT = G0Q_.transpose();
  auto body = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(QT * (p - G0c_) + G0c_ref_); };
  std::vector<Eigen::Vector3d> y0(static_cast<size_t>(N0)), y1(static_cast<size_t>(N1));
  for (int k = 0; k < N0; ++k) y0[k] = body(x0[k]);
  for (int l = 0; l < N1; ++l) y1[l] = body(x1[l]);
  // Exact coupling, at every call: Z = M_00^-1 M_01, S, and the far field of both groups
  // in g0's reference frame (Rb_). (A coupling kept while the pair vectors between the
  // groups stay within a fraction was measured 2-10x further from the yardstick on whole
  // small encounters: docs/hydro.md "Two aggregates".)
  {
    // With M_00 = P^T L L^T P (L the kept factor, P the [S; FT] order): Y = L^-1 P M_01
    // gives S = M_11 - Y^T Y, and the FT rows of Z = P^T L^-T Y are L_FF^-T Y_FT (L^-T
    // is upper triangular), so one solve with the whole factor and one with its FT block
    // replace the two whole solves of Z (only Z's FT rows are used, here and in
    // grouped_rfe, where Z^T e_0 = M_01^T M_00^-1 e_0).
    GM01_ = cross_mobility(y0, y1, a, mu);  // per-particle layout
    const Eigen::Index n11 = 11 * N0, n6 = 6 * N0;
    Eigen::MatrixXd Y(n11, 11 * N1);
    for (Eigen::Index i = 0; i < n11; ++i) Y.row(G0perm_[static_cast<size_t>(i)]) = GM01_.row(i);
    G0fac_.triangularView<Eigen::Lower>().solveInPlace(Y);
    Eigen::MatrixXd S = grand_mobility(y1, a, mu);
    S.noalias() -= Y.transpose() * Y;
    GS_.compute(S);
    if (GS_.info() != Eigen::Success)
      fail(ErrorKind::Numerical, "hydro: Schur complement of the coupled far field is not positive definite");
    // FT blocks of M^-1 in g0's reference frame: M00^-1 + Z S^-1 Z^T, -Z S^-1, S^-1.
    const Eigen::MatrixXd Sinv = GS_.solve(Eigen::MatrixXd::Identity(11 * N1, 11 * N1));
    GZb_ = Y.bottomRows(n6);  // FT rows of Z, in the DEM's order [U_k, Omega_k] per particle
    G0fac_.bottomRightCorner(n6, n6).triangularView<Eigen::Lower>().transpose().solveInPlace(GZb_);
    const Eigen::MatrixXd& Zb = GZb_;
    Eigen::MatrixXd Sb(11 * N1, 6 * N1);  // FT columns of S^-1
    for (int m = 0; m < 2 * N1; ++m) Sb.middleCols<3>(3 * m) = Sinv.middleCols<3>(11 * (m / 2) + 3 * (m % 2));
    const Eigen::MatrixXd T = Zb * Sinv;  // 6 N0 x 11 N1
    Eigen::MatrixXd B11(6 * N1, 6 * N1);  // S^-1 FT, FT
    for (int l = 0; l < 2 * N1; ++l) B11.middleRows<3>(3 * l) = Sb.middleRows<3>(11 * (l / 2) + 3 * (l % 2));
    const Eigen::MatrixXd B01 = -(Zb * Sb);  // 6 N0 x 6 N1
    bool contiguous = true;                  // g0 = 0 .. N0-1, g1 = N0 .. N-1 (the DEM's layout)
    for (int k = 0; k < N0 && contiguous; ++k) contiguous = g0_[k] == k;
    Rb_.resize(6 * n_, 6 * n_);
    if (contiguous) {
      Rb_.topLeftCorner(6 * N0, 6 * N0) = G0uu_;
      Rb_.topLeftCorner(6 * N0, 6 * N0).noalias() += T * Zb.transpose();
      Rb_.topRightCorner(6 * N0, 6 * N1) = B01;
      Rb_.bottomLeftCorner(6 * N1, 6 * N0) = B01.transpose();
      Rb_.bottomRightCorner(6 * N1, 6 * N1) = B11;
    } else {
      const Eigen::MatrixXd B00 = G0uu_ + T * Zb.transpose();
      for (int i = 0; i < N0; ++i)
        for (int j = 0; j < N0; ++j) Rb_.block<6, 6>(6 * g0_[i], 6 * g0_[j]) = B00.block<6, 6>(6 * i, 6 * j);
      for (int i = 0; i < N0; ++i)
        for (int l = 0; l < N1; ++l) {
          Rb_.block<6, 6>(6 * g0_[i], 6 * g1_[l]) = B01.block<6, 6>(6 * i, 6 * l);
          Rb_.block<6, 6>(6 * g1_[l], 6 * g0_[i]) = B01.block<6, 6>(6 * i, 6 * l).transpose();
        }
      for (int l = 0; l < N1; ++l)
        for (int m = 0; m < N1; ++m) Rb_.block<6, 6>(6 * g1_[l], 6 * g1_[m]) = B11.block<6, 6>(6 * l, 6 * m);
    }
  }
  // Turned to the lab frame: R_FU^inf = D Rb D^T, D = diag(G0Q_) over every particle.
  if (G0Q_.isIdentity(0.0))
    Rinf_uu_ = Rb_;
  else
    turn_blocks(Rb_, G0Q_, Rinf_uu_);
  far_valid_ = false;  // the single-configuration far field is not in use
  rfe_valid_ = false;
  build_lubrication();
  invalidate_R_FU();
}

// M_00^-1 B for B in g0's per-particle layout (11 rows per particle), by the kept factor.
Eigen::MatrixXd StokesianSystem::solve_g0(const Eigen::MatrixXd& B) const {
  const Eigen::Index n = B.rows();
  Eigen::MatrixXd P(n, B.cols());
  for (Eigen::Index i = 0; i < n; ++i) P.row(G0perm_[static_cast<size_t>(i)]) = B.row(i);
  G0fac_.triangularView<Eigen::Lower>().solveInPlace(P);
  G0fac_.triangularView<Eigen::Lower>().transpose().solveInPlace(P);
  Eigen::MatrixXd out(n, B.cols());
  for (Eigen::Index i = 0; i < n; ++i) out.row(i) = P.row(G0perm_[static_cast<size_t>(i)]);
  return out;
}

Eigen::VectorXd StokesianSystem::grouped_rfe(const Vec5& e_lab) const {
  const int N0 = static_cast<int>(g0_.size()), N1 = static_cast<int>(g1_.size());
  const Vec5 e = to_basis(G0Q_.transpose() * from_basis(e_lab) * G0Q_);
  // M^-1 [0; e] by the block formula: v0 = M_00^-1 e_0, t = Z^T e_0 - e_1, u = S^-1 t,
  // (M^-1 e)_0 = v0 + Z u, (M^-1 e)_1 = -u.
  const Eigen::VectorXd v0 = G0e_ * e;  // M_00^-1 e_0
  Eigen::VectorXd e1 = Eigen::VectorXd::Zero(11 * N1);
  for (int l = 0; l < N1; ++l) e1.segment<5>(11 * l + 6) = e;
  const Eigen::VectorXd u = GS_.solve(GM01_.transpose() * v0 - e1);  // Z^T e_0 = M_01^T M_00^-1 e_0
  const Eigen::VectorXd zu = GZb_ * u;                                 // FT rows of Z u
  Eigen::VectorXd out(6 * n_);
  for (int k = 0; k < N0; ++k) {
    out.segment<3>(6 * g0_[k]) = G0Q_ * (v0.segment<3>(11 * k) + zu.segment<3>(6 * k));
    out.segment<3>(6 * g0_[k] + 3) = G0Q_ * (v0.segment<3>(11 * k + 3) + zu.segment<3>(6 * k + 3));
  }
  for (int l = 0; l < N1; ++l) {
    out.segment<3>(6 * g1_[l]) = -(G0Q_ * u.segment<3>(11 * l));
    out.segment<3>(6 * g1_[l] + 3) = -(G0Q_ * u.segment<3>(11 * l + 3));
  }
  return out;
}

// R = L^-T L^-1 for the lower-triangular Cholesky factor L (n x n), using that W = L^-1
// is lower triangular (n^3/3 + n^3/3 flops instead of n^3 + n^3 for a triangular solve
// against the full identity and a rank-n update with the full W). Panels of `panel`
// columns: W(c:, c:c+w) = L(c:, c:)^-1 I(c:, c:c+w); then row panels of W, whose rows
// r..r+w-1 vanish right of column r+w, give R(0:r+w, 0:r+w) += W(r:r+w, 0:r+w)^T W(...).
// A configuration of at most `panel` columns is the single-panel case, the same
// operations as the full solve and update (same rounding).
void StokesianSystem::inverse_gram(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::MatrixXd& W, Eigen::MatrixXd& R) {
  constexpr Eigen::Index panel = 96;
  const Eigen::Index n = L.rows();
  W.setZero(n, n);
  for (Eigen::Index c = 0; c < n; c += panel) {
    const Eigen::Index w = std::min(panel, n - c);
    auto Wp = W.block(c, c, n - c, w);
    Wp.topRows(w).setIdentity();
    L.bottomRightCorner(n - c, n - c).triangularView<Eigen::Lower>().solveInPlace(Wp);
  }
  R.setZero(n, n);
  for (Eigen::Index r = 0; r < n; r += panel) {
    const Eigen::Index w = std::min(panel, n - r);
    R.topLeftCorner(r + w, r + w).selfadjointView<Eigen::Lower>().rankUpdate(W.block(r, 0, w, r + w).transpose());
  }
  R.triangularView<Eigen::StrictlyUpper>() = R.transpose();
}

void StokesianSystem::build_far_field() {
  const int N = n_;
  const double a = p_.radius, mu = p_.viscosity;
  Mfac_ = grand_mobility(x_, a, mu, true);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(Mfac_);
  if (llt.info() != Eigen::Success)
    fail(ErrorKind::Numerical, "hydro: far-field grand mobility is not positive definite (overlapping particles?)");
  const int n6 = 6 * N;
  inverse_gram(Mfac_.bottomRightCorner(n6, n6), W_, Rinf_uu_);
  Rinf_ref_ = Rinf_uu_;
  Q_.setIdentity();
  D5_.setIdentity();
  rotated_ = false;
  x_ref_ = x_;
  far_valid_ = true;
  rfe_valid_ = false;
  ++stats_.far_field_builds;
}

void StokesianSystem::build_lubrication() {
  lub_.clear();
  for (int i = 0; i < n_; ++i)
    for (int j = i + 1; j < n_; ++j) {
      LubPair lp;
      if (!near_field_blocks(p_, x_[j] - x_[i], &lp.aa, &lp.ab, &lp.bb)) continue;
      lp.a = i;
      lp.b = j;
      lub_.push_back(lp);
    }
}

void StokesianSystem::invalidate_R_FU() {
  rfu_valid_ = false;
  llt_valid_ = false;
}

// R_FU = R_FU^inf + the near-field blocks. The factor below adds the same terms in the
// same order to the lower triangle, so both see bit-identical lower triangles.
void StokesianSystem::assemble_R_FU() const {
  R_FU_ = Rinf_uu_;
  for (const LubPair& lp : lub_) {
    R_FU_.block<6, 6>(6 * lp.a, 6 * lp.a) += lp.aa.topLeftCorner<6, 6>();
    R_FU_.block<6, 6>(6 * lp.b, 6 * lp.b) += lp.bb.topLeftCorner<6, 6>();
    R_FU_.block<6, 6>(6 * lp.a, 6 * lp.b) += lp.ab.topLeftCorner<6, 6>();
    R_FU_.block<6, 6>(6 * lp.b, 6 * lp.a) += lp.ab.topLeftCorner<6, 6>().transpose();
  }
  rfu_valid_ = true;
}

// Cholesky of R_FU in place in R_fac_ (no copy of the matrix: Eigen's LLT reads and
// writes the lower triangle only). Pairs have a < b, so their (b, a) block is the lower
// one; the diagonal blocks are added whole (their upper part is scratch).
const StokesianSystem::Factor& StokesianSystem::factor() const {
  if (!llt_valid_ || !R_llt_.llt) {
    const Eigen::Index n = Rinf_uu_.rows();
    if (R_fac_.rows() != n) R_fac_.setZero(n, n);  // allocated once per N (the scratch initialized)
    R_fac_.triangularView<Eigen::Lower>() = Rinf_uu_;
    for (const LubPair& lp : lub_) {
      R_fac_.block<6, 6>(6 * lp.a, 6 * lp.a) += lp.aa.topLeftCorner<6, 6>();
      R_fac_.block<6, 6>(6 * lp.b, 6 * lp.b) += lp.bb.topLeftCorner<6, 6>();
      R_fac_.block<6, 6>(6 * lp.b, 6 * lp.a) += lp.ab.topLeftCorner<6, 6>().transpose();
    }
    R_llt_.llt.reset();
    R_llt_.llt.emplace(R_fac_);
    x_fac_ = x_;
    if (R_llt_.llt->info() != Eigen::Success) fail(ErrorKind::Numerical, "hydro: R_FU is not positive definite");
    llt_valid_ = true;
  }
  return *R_llt_.llt;
}

// R_FU x = b by conjugate gradients, preconditioned with the Cholesky factor kept from
// the last factorization (an earlier configuration), turned onto this one by the best-fit
// rotation: R_FU of a rigidly turned configuration is D R_FU D^T (D = Q on every
// 3-vector), so the preconditioner D P^-1 D^T leaves only what deformed. Only for
// systems of at least HydroParams::iterative_min_particles. Converged when the
// preconditioned residual (about the error, for a preconditioner close to R_FU) is below
// iterative_rtol times the solution; returns false, leaving *x unset, when there is no
// such factor or it has not converged within iterative_max_iterations (the caller then
// factors afresh, and that factor preconditions the next solves).
bool StokesianSystem::preconditioned_solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const {
  if (p_.iterative_min_particles <= 0 || n_ < p_.iterative_min_particles) return false;
  if (llt_valid_ || !R_llt_.llt || R_fac_.rows() != 6 * n_ || x_fac_.size() != x_.size()) return false;
  const Factor& L = *R_llt_.llt;
  const Eigen::MatrixXd& R = R_FU();
  const Eigen::Matrix3d Q = best_rotation(x_fac_, x_);
  const Eigen::Index m = b.size() / 3;
  Eigen::VectorXd w(b.size());
  auto precondition = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    for (Eigen::Index k = 0; k < m; ++k) w.segment<3>(3 * k).noalias() = Q.transpose() * v.segment<3>(3 * k);
    L.solveInPlace(w);
    for (Eigen::Index k = 0; k < m; ++k) out.segment<3>(3 * k).noalias() = Q * w.segment<3>(3 * k);
  };
  Eigen::VectorXd xk(b.size()), r(b.size()), z(b.size()), q(b.size());
  precondition(b, xk);
  r = b;
  r.noalias() -= R * xk;
  precondition(r, z);
  Eigen::VectorXd d = z;
  double rz = r.dot(z);
  for (int it = 1; it <= p_.iterative_max_iterations; ++it) {
    q.noalias() = R * d;
    const double alpha = rz / d.dot(q);
    xk += alpha * d;
    r -= alpha * q;
    precondition(r, z);
    ++stats_.iterative_iterations;
    if (!(z.allFinite() && xk.allFinite())) break;
    if (z.norm() <= p_.iterative_rtol * xk.norm()) {
      *x = std::move(xk);
      ++stats_.iterative_solves;
      return true;
    }
    const double rz_new = r.dot(z);
    d = z + (rz_new / rz) * d;
    rz = rz_new;
  }
  ++stats_.iterative_fallbacks;
  return false;
}

Eigen::Matrix3d StokesianSystem::shear_gradient(double gammadot) {
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  G(2, 1) = gammadot;  // u_inf = gammadot y e_z
  return G;
}

Eigen::VectorXd StokesianSystem::e_inf(const Eigen::Matrix3d& G) const {
  if (!G.allFinite()) fail(ErrorKind::Numerical, "hydro: non-finite velocity gradient");
  if (std::abs(G.trace()) > 1e-12 * (1 + G.norm()))
    fail(ErrorKind::Input, "hydro: velocity gradient must be traceless");
  const Eigen::Matrix3d E = 0.5 * (G + G.transpose());
  const Vec5 c = to_basis(E);
  Eigen::VectorXd e(5 * n_);
  for (int k = 0; k < n_; ++k) e.segment<5>(5 * k) = c;
  return e;
}

Eigen::VectorXd StokesianSystem::undisturbed(const Eigen::Matrix3d& G) const {
  // omega_inf = (1/2) curl u_inf
  const Eigen::Vector3d om(0.5 * (G(2, 1) - G(1, 2)), 0.5 * (G(0, 2) - G(2, 0)), 0.5 * (G(1, 0) - G(0, 1)));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(6 * n_);
  for (int k = 0; k < n_; ++k) {
    u.segment<3>(6 * k) = G * x_[k];
    u.segment<3>(6 * k + 3) = om;
  }
  return u;
}

Eigen::VectorXd StokesianSystem::undisturbed(double gammadot) const { return undisturbed(shear_gradient(gammadot)); }
Eigen::VectorXd StokesianSystem::R_FE_E(double gammadot) const { return R_FE_E(shear_gradient(gammadot)); }
Motion StokesianSystem::solve_free(const Eigen::VectorXd& F_T, double gammadot) const {
  if (!std::isfinite(gammadot)) fail(ErrorKind::Numerical, "hydro: non-finite shear rate");
  return solve_free(F_T, shear_gradient(gammadot));
}
RigidMotion StokesianSystem::solve_rigid(const std::vector<std::vector<int>>& groups, const Eigen::VectorXd& F_T,
                                         double gammadot) const {
  if (!std::isfinite(gammadot)) fail(ErrorKind::Numerical, "hydro: non-finite shear rate");
  return solve_rigid(groups, F_T, shear_gradient(gammadot));
}
Eigen::VectorXd StokesianSystem::stresslets(const Eigen::VectorXd& U_Omega, double gammadot) const {
  return stresslets(U_Omega, shear_gradient(gammadot));
}

Eigen::VectorXd StokesianSystem::far_field_resistance_apply(const Eigen::VectorXd& eps5,
                                                            const Eigen::VectorXd& du6) const {
  // The factor is that of the reference configuration: turn the inputs back by Q^T,
  // solve, turn the outputs by Q (rotate_far_field).
  Eigen::VectorXd v(11 * n_);
  if (!rotated_) {
    v.head(5 * n_) = eps5;
    v.tail(6 * n_) = du6;
  } else {
    for (int k = 0; k < n_; ++k) v.segment<5>(5 * k) = D5_.transpose() * eps5.segment<5>(5 * k);
    for (int k = 0; k < 2 * n_; ++k) v.segment<3>(5 * n_ + 3 * k) = Q_.transpose() * du6.segment<3>(3 * k);
  }
  Mfac_.triangularView<Eigen::Lower>().solveInPlace(v);
  Mfac_.triangularView<Eigen::Lower>().transpose().solveInPlace(v);
  if (rotated_) {
    for (int k = 0; k < n_; ++k) v.segment<5>(5 * k) = (D5_ * v.segment<5>(5 * k)).eval();
    for (int k = 0; k < 2 * n_; ++k) v.segment<3>(5 * n_ + 3 * k) = (Q_ * v.segment<3>(5 * n_ + 3 * k)).eval();
  }
  return v;
}

Eigen::VectorXd StokesianSystem::R_FE_E(const Eigen::Matrix3d& G) const {
  SHEARAGG_CHECK(n_ > 0, "set_positions first");
  const Eigen::VectorXd e = e_inf(G);
  // F^H = -R_uu dU - R_ue eps with eps = -E_inf, so R_FE : E_inf = R_ue e.
  const Vec5 e1 = e.head<5>();  // the same for every particle
  if (grouped_active() && static_cast<int>(group_of_.size()) == n_) {
    rfe_far_ = grouped_rfe(e1);
    rfe_e_ = e1;
    rfe_valid_ = true;
  } else if (!rfe_valid_ || e1 != rfe_e_) {
    rfe_far_ = far_field_resistance_apply(e, Eigen::VectorXd::Zero(6 * n_)).tail(6 * n_);
    rfe_e_ = e1;
    rfe_valid_ = true;
  }
  Eigen::VectorXd out = rfe_far_;
  for (const LubPair& lp : lub_) {
    const Vec5 ea = e.segment<5>(5 * lp.a), eb = e.segment<5>(5 * lp.b);
    out.segment<6>(6 * lp.a) += lp.aa.block<6, 5>(0, 6) * ea + lp.ab.block<6, 5>(0, 6) * eb;
    out.segment<6>(6 * lp.b) += lp.ab.block<5, 6>(6, 0).transpose() * ea + lp.bb.block<6, 5>(0, 6) * eb;
  }
  return out;
}

Eigen::VectorXd StokesianSystem::stresslets_from_relative(const Eigen::VectorXd& dU, const Eigen::Matrix3d& G) const {
  if (!p_.stresslets) return Eigen::VectorXd();  // not assembled (HydroParams::stresslets)
  const Eigen::VectorXd eps = -e_inf(G);
  // S_fluid = R_eu dU + R_ee eps; the particle stresslet is S = -S_fluid.
  Eigen::VectorXd Sf = far_field_resistance_apply(eps, dU).head(5 * n_);
  for (const LubPair& lp : lub_) {
    Eigen::Matrix<double, 11, 1> va, vb;
    va << dU.segment<6>(6 * lp.a), eps.segment<5>(5 * lp.a);
    vb << dU.segment<6>(6 * lp.b), eps.segment<5>(5 * lp.b);
    Sf.segment<5>(5 * lp.a) += lp.aa.bottomRows<5>() * va + lp.ab.bottomRows<5>() * vb;
    Sf.segment<5>(5 * lp.b) += lp.ab.rightCols<5>().transpose() * va + lp.bb.bottomRows<5>() * vb;
  }
  return -Sf;
}

Eigen::VectorXd StokesianSystem::stresslets(const Eigen::VectorXd& U_Omega, const Eigen::Matrix3d& G) const {
  SHEARAGG_CHECK(U_Omega.size() == 6 * n_, "velocity vector size");
  if (!p_.stresslets)
    fail(ErrorKind::Internal, "hydro: stresslets requested from a system built without them (HydroParams::stresslets)");
  return stresslets_from_relative(U_Omega - undisturbed(G), G);
}

Eigen::VectorXd StokesianSystem::solve_resistance(const Eigen::VectorXd& b) const {
  SHEARAGG_CHECK(b.size() == 6 * n_, "right-hand side size");
  return factor().solve(b);
}

Eigen::VectorXd StokesianSystem::solve_shifted(const Eigen::MatrixXd& J, double dt, const Eigen::VectorXd& b) const {
  SHEARAGG_CHECK(J.rows() == 6 * n_ && J.cols() == 6 * n_ && b.size() == 6 * n_, "shifted system size");
  if (!(dt > 0)) fail(ErrorKind::Numerical, "hydro: solve_shifted needs dt > 0");
  const Eigen::MatrixXd A = R_FU() / dt - J;
  Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() == Eigen::Success) return llt.solve(b);
  return A.partialPivLu().solve(b);
}

Motion StokesianSystem::solve_free(const Eigen::VectorXd& F_T, const Eigen::Matrix3d& G) const {
  SHEARAGG_CHECK(n_ > 0, "set_positions first");
  if (F_T.size() != 6 * n_) fail(ErrorKind::Input, "hydro: force/torque vector must have 6N entries");
  if (!F_T.allFinite()) fail(ErrorKind::Numerical, "hydro: non-finite forces or torques");
  // E18: R_FU (U - u_inf) = F^coll + R_FE : E_inf.
  const Eigen::VectorXd b = F_T + R_FE_E(G);
  Eigen::VectorXd dU;
  if (!preconditioned_solve(b, &dU)) dU = factor().solve(b);
  Motion m;
  m.U_Omega = dU + undisturbed(G);
  m.stresslet = stresslets_from_relative(dU, G);
  return m;
}

RigidMotion StokesianSystem::solve_rigid(const std::vector<std::vector<int>>& groups, const Eigen::VectorXd& F_T,
                                         const Eigen::Matrix3d& Gv) const {
  SHEARAGG_CHECK(n_ > 0, "set_positions first");
  if (F_T.size() != 6 * n_) fail(ErrorKind::Input, "hydro: force/torque vector must have 6N entries");
  if (!F_T.allFinite()) fail(ErrorKind::Numerical, "hydro: non-finite forces or torques");
  std::vector<int> owner(n_, -1);
  std::vector<std::vector<int>> all = groups;
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) fail(ErrorKind::Input, "hydro: rigid group " + std::to_string(g) + " is empty");
    for (int k : groups[g]) {
      if (k < 0 || k >= n_)
        fail(ErrorKind::Input, "hydro: rigid group " + std::to_string(g) + " names particle " + std::to_string(k) +
                                   " (have " + std::to_string(n_) + ")");
      if (owner[k] >= 0) fail(ErrorKind::Input, "hydro: particle " + std::to_string(k) + " is in two rigid groups");
      owner[k] = static_cast<int>(g);
    }
  }
  for (int k = 0; k < n_; ++k)
    if (owner[k] < 0) {
      owner[k] = static_cast<int>(all.size());
      all.push_back({k});
    }
  const int G = static_cast<int>(all.size());
  std::vector<Eigen::Vector3d> X(G, Eigen::Vector3d::Zero());
  for (int g = 0; g < G; ++g) {
    for (int k : all[g]) X[g] += x_[k];
    X[g] /= static_cast<double>(all[g].size());
  }
  const Eigen::Matrix3d E = 0.5 * (Gv + Gv.transpose());
  // Kinematics: dU_k = Sigma_k dV_g + w_k, Sigma_k = [[I, -[r]x], [0, I]], w_k = (-E r, 0).
  Eigen::MatrixXd Sig = Eigen::MatrixXd::Zero(6 * n_, 6 * G);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(6 * n_);
  for (int k = 0; k < n_; ++k) {
    const int g = owner[k];
    const Eigen::Vector3d r = x_[k] - X[g];
    Sig.block<3, 3>(6 * k, 6 * g).setIdentity();
    Sig.block<3, 3>(6 * k, 6 * g + 3) = -cross_matrix(r);
    Sig.block<3, 3>(6 * k + 3, 6 * g + 3).setIdentity();
    w.segment<3>(6 * k) = -E * r;
  }
  const Eigen::MatrixXd& R = R_FU();
  const Eigen::MatrixXd RS = R * Sig;
  const Eigen::MatrixXd A = Sig.transpose() * RS;
  const Eigen::VectorXd rhs = Sig.transpose() * (F_T + R_FE_E(Gv) - R * w);
  Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success) fail(ErrorKind::Numerical, "hydro: rigid-body resistance not positive definite");
  const Eigen::VectorXd dV = llt.solve(rhs);
  const Eigen::VectorXd dU = Sig * dV + w;
  RigidMotion out;
  const Eigen::VectorXd uinf = undisturbed(Gv);
  out.particles.U_Omega = dU + uinf;
  out.particles.stresslet = stresslets_from_relative(dU, Gv);
  const Eigen::Vector3d Om = uinf.segment<3>(3);
  for (size_t g = 0; g < groups.size(); ++g) {
    out.centroid.push_back(X[g]);
    out.velocity.push_back(dV.segment<3>(6 * g) + Gv * X[g]);
    out.angular_velocity.push_back(dV.segment<3>(6 * g + 3) + Om);
  }
  return out;
}

}  // namespace shearagg::hydro
