// Rigid-body Stokesian dynamics with the far field of the largest body kept in its body
// frame and the rest coupled exactly through a Schur complement (rigid_bodies.hpp).
//
// Generalized vectors are per particle contiguous, 11 entries: velocities
// [U - u_inf, Omega - omega_inf, -E_inf] and forces on the fluid [F, T, S], the layout of
// pair_block. Sigma_k (11 x 6): rows U = [I, -[r_k]x], rows Omega = [0, I], rows S = 0.
// C_q (11 x 1 per particle, q = 0..4): the strain part c for the basis tensor E_q,
// rows U = -E_q r_k, rows Omega = 0, rows S = -e_q; c = sum_q e_q C_q.
#include "hydro/rigid_bodies.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "hydro/far_field.hpp"

namespace shearagg::hydro {

namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 cross_matrix(const Vec3& r) {
  Mat3 m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

// Sigma_k (11 x 6) for a particle at offset r from its body's reference point.
Eigen::Matrix<double, 11, 6> sigma_block(const Vec3& r) {
  Eigen::Matrix<double, 11, 6> s = Eigen::Matrix<double, 11, 6>::Zero();
  s.block<3, 3>(0, 0).setIdentity();
  s.block<3, 3>(0, 3) = -cross_matrix(r);
  s.block<3, 3>(3, 3).setIdentity();
  return s;
}

// C (11 x 5) for a particle at offset r: column q is the strain part for basis tensor q.
Eigen::Matrix<double, 11, 5> strain_block(const Vec3& r) {
  Eigen::Matrix<double, 11, 5> c = Eigen::Matrix<double, 11, 5>::Zero();
  for (int q = 0; q < 5; ++q) {
    c.block<3, 1>(0, q) = -from_basis(Vec5::Unit(q)) * r;
    c(6 + q, q) = -1.0;
  }
  return c;
}

}  // namespace

RigidBodyHydro::RigidBodyHydro(HydroParams params) : p_(params) {
  if (!(p_.radius > 0) || !(p_.viscosity > 0) || !(p_.lubrication_cutoff > 0) ||
      !(p_.lubrication_full_gap >= p_.lubrication_cutoff) || !(p_.lubrication_range > p_.lubrication_full_gap))
    fail(ErrorKind::Config, "hydro: invalid HydroParams for rigid bodies");
}

void RigidBodyHydro::set_bodies(const std::vector<std::vector<int>>& groups, const std::vector<Vec3>& x,
                                bool free_spins) {
  n_ = static_cast<int>(x.size());
  if (groups.empty() || n_ == 0) fail(ErrorKind::Input, "hydro: rigid bodies need at least one body");
  body_of_.assign(static_cast<size_t>(n_), -1);
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) fail(ErrorKind::Input, "hydro: rigid body " + std::to_string(g) + " is empty");
    for (int k : groups[g]) {
      if (k < 0 || k >= n_ || body_of_[static_cast<size_t>(k)] >= 0)
        fail(ErrorKind::Input, "hydro: rigid bodies must partition the particles (particle " + std::to_string(k) + ")");
      body_of_[static_cast<size_t>(k)] = static_cast<int>(g);
    }
    if (groups[g].size() > groups[0].size()) fail(ErrorKind::Internal, "hydro: body 0 must be the largest");
  }
  for (int k = 0; k < n_; ++k)
    if (body_of_[static_cast<size_t>(k)] < 0)
      fail(ErrorKind::Input, "hydro: particle " + std::to_string(k) + " is in no rigid body");
  groups_ = groups;
  const int G = bodies();
  c0_.assign(static_cast<size_t>(G), Vec3::Zero());
  radius_.assign(static_cast<size_t>(G), 0.0);
  xi_.assign(static_cast<size_t>(n_), Vec3::Zero());
  for (int g = 0; g < G; ++g) {
    for (int k : groups_[g]) c0_[g] += x[k];
    c0_[g] /= static_cast<double>(groups_[g].size());
    for (int k : groups_[g]) {
      xi_[k] = x[k] - c0_[g];
      radius_[g] = std::max(radius_[g], xi_[k].norm() + p_.radius);
    }
  }
  local_.assign(static_cast<size_t>(n_), -1);
  rest_.clear();
  for (size_t i = 0; i < groups_[0].size(); ++i) local_[groups_[0][i]] = static_cast<int>(i);
  for (int g = 1; g < G; ++g)
    for (int k : groups_[g]) {
      local_[k] = static_cast<int>(rest_.size());
      rest_.push_back(k);
    }
  n0_ = static_cast<int>(groups_[0].size());
  nr_ = static_cast<int>(rest_.size());
  // The unknowns, body by body: its 6 rigid velocities, then (free spins, a body of more
  // than one particle) the spin of each of its particles.
  off_.assign(static_cast<size_t>(G), 0);
  spin_col_.assign(static_cast<size_t>(n_), -1);
  m_ = 0;
  for (int g = 0; g < G; ++g) {
    off_[g] = m_;
    m_ += 6;
    if (free_spins && groups_[g].size() > 1)
      for (int k : groups_[g]) {
        spin_col_[k] = m_;
        m_ += 3;
      }
  }
  m0_ = G > 1 ? off_[1] : m_;

  // Body 0 in its frame: far field inverted once, products precomputed.
  std::vector<Vec3> y0;
  for (int k : groups_[0]) y0.push_back(xi_[k]);
  llt00_.compute(grand_mobility(y0, p_.radius, p_.viscosity));
  const Eigen::LLT<MatX>& llt = llt00_;
  if (llt.info() != Eigen::Success)
    fail(ErrorKind::Numerical, "hydro: far-field grand mobility of a rigid body is not positive definite");
  ++inversions_;
  MatX Sig0 = MatX::Zero(11 * n0_, m0_), C0(11 * n0_, 5);
  for (int i = 0; i < n0_; ++i) {
    const int k = groups_[0][i];
    Sig0.block<11, 6>(11 * i, 0) = body_block(k, y0[i]);
    if (spin_col_[k] >= 0) Sig0.block<3, 3>(11 * i + 3, spin_col_[k]).setIdentity();
    C0.block<11, 5>(11 * i, 0) = strain_block(y0[i]);
  }
  K0T_ = llt.solve(Sig0);
  Y0_ = llt.solve(C0);
  if (G > 1) {  // the half-solved products of the coupling (evaluate)
    K0h_ = llt.matrixL().solve(Sig0);
    Y0h_ = llt.matrixL().solve(C0);
  } else {
    K0h_.resize(0, 0);
    Y0h_.resize(0, 0);
  }
  A00_ = Sig0.transpose() * K0T_;
  B00_ = Sig0.transpose() * Y0_;
  near00_.clear();
  for (int i = 0; i < n0_; ++i)
    for (int j = i + 1; j < n0_; ++j) {
      NearPair np;
      if (!near_field_blocks(p_, y0[j] - y0[i], &np.aa, &np.ab, &np.bb)) continue;
      np.a = groups_[0][i];
      np.b = groups_[0][j];
      near00_.push_back(np);
    }
  // Their Sigma-weighted sums, with body-0 coordinates = xi and one body.
  MatX A = MatX::Zero(m_, m_), B = MatX::Zero(m_, 5);
  y_ = xi_;
  Yc_.assign(static_cast<size_t>(G), Vec3::Zero());
  for (const auto& np : near00_) add_near_pair(np, y_, A, B);
  A00_ += A.topLeftCorner(m0_, m0_);
  B00_ += B.topRows(m0_);
}

Eigen::Matrix<double, 11, 6> RigidBodyHydro::body_block(int k, const Vec3& r) const {
  Eigen::Matrix<double, 11, 6> s = sigma_block(r);
  if (spin_col_[k] >= 0) s.block<3, 3>(3, 3).setZero();  // its spin is its own unknown
  return s;
}

void RigidBodyHydro::add_near_pair(const NearPair& p, const std::vector<Vec3>& y, MatX& A, MatX& B) const {
  const int ga = body_of_[p.a], gb = body_of_[p.b];
  const auto Sa = body_block(p.a, y[p.a] - Yc_[ga]), Sb = body_block(p.b, y[p.b] - Yc_[gb]);
  const auto Ca = strain_block(y[p.a] - Yc_[ga]), Cb = strain_block(y[p.b] - Yc_[gb]);
  const Eigen::Matrix<double, 6, 11> SaT = Sa.transpose(), SbT = Sb.transpose();
  const int ca = off_[ga], cb = off_[gb];
  A.block<6, 6>(ca, ca) += SaT * p.aa * Sa;
  A.block<6, 6>(ca, cb) += SaT * p.ab * Sb;
  A.block<6, 6>(cb, ca) += SbT * p.ab.transpose() * Sa;
  A.block<6, 6>(cb, cb) += SbT * p.bb * Sb;
  B.block<6, 5>(ca, 0) += SaT * (p.aa * Ca + p.ab * Cb);
  B.block<6, 5>(cb, 0) += SbT * (p.ab.transpose() * Ca + p.bb * Cb);
  // Free spins: the Omega rows (3..5) of each particle take their own 3 columns.
  const int sa = spin_col_[p.a], sb = spin_col_[p.b];
  if (sa < 0 && sb < 0) return;
  // Row blocks of the pair's resistance seen by a spin: rows 3..5 of aa, ab (a's) and of
  // ab^T, bb (b's); a spin's velocity enters through columns 3..5.
  const Block11 ba = p.ab.transpose();
  const Eigen::Matrix<double, 3, 11> Ra_a = p.aa.middleRows<3>(3), Ra_b = p.ab.middleRows<3>(3);
  const Eigen::Matrix<double, 3, 11> Rb_a = ba.middleRows<3>(3), Rb_b = p.bb.middleRows<3>(3);
  if (sa >= 0) {
    A.block<3, 3>(sa, sa) += Ra_a.middleCols<3>(3);
    A.block<3, 6>(sa, ca) += Ra_a * Sa;
    A.block<3, 6>(sa, cb) += Ra_b * Sb;
    A.block<6, 3>(ca, sa) += SaT * p.aa.middleCols<3>(3);
    A.block<6, 3>(cb, sa) += SbT * ba.middleCols<3>(3);
    B.block<3, 5>(sa, 0) += Ra_a * Ca + Ra_b * Cb;
    if (sb >= 0) {
      A.block<3, 3>(sa, sb) += Ra_b.middleCols<3>(3);
      A.block<3, 3>(sb, sa) += Rb_a.middleCols<3>(3);
    }
  }
  if (sb >= 0) {
    A.block<3, 3>(sb, sb) += Rb_b.middleCols<3>(3);
    A.block<3, 6>(sb, ca) += Rb_a * Sa;
    A.block<3, 6>(sb, cb) += Rb_b * Sb;
    A.block<6, 3>(ca, sb) += SaT * p.ab.middleCols<3>(3);
    A.block<6, 3>(cb, sb) += SbT * p.bb.middleCols<3>(3);
    B.block<3, 5>(sb, 0) += Rb_a * Ca + Rb_b * Cb;
  }
}

std::vector<Vec3> RigidBodyHydro::positions(const std::vector<Vec3>& X, const std::vector<Mat3>& Q) const {
  std::vector<Vec3> x(static_cast<size_t>(n_));
  for (int k = 0; k < n_; ++k) {
    const int g = body_of_[k];
    x[k] = X[g] + Q[g] * xi_[k];
  }
  return x;
}

void RigidBodyHydro::evaluate(const std::vector<Vec3>& X, const std::vector<Mat3>& Q, double gammadot, MatX& A,
                              VecX& b) {
  const int G = bodies();
  SHEARAGG_CHECK(static_cast<int>(X.size()) == G && static_cast<int>(Q.size()) == G, "one pose per body");
  // Body-0 coordinates: y = Q_0^T (x - X_0).
  Q0_ = Q[0];
  const Mat3 Q0T = Q0_.transpose();
  Yc_.assign(static_cast<size_t>(G), Vec3::Zero());
  for (int g = 1; g < G; ++g) Yc_[g] = Q0T * (X[g] - X[0]);
  y_.assign(static_cast<size_t>(n_), Vec3::Zero());
  for (int k = 0; k < n_; ++k) {
    const int g = body_of_[k];
    y_[k] = g == 0 ? xi_[k] : Vec3(Yc_[g] + Q0T * Q[g] * xi_[k]);
    if (!y_[k].allFinite()) fail(ErrorKind::Numerical, "hydro: non-finite rigid-body pose");
  }
  Mat3 E = Mat3::Zero();
  E(1, 2) = E(2, 1) = 0.5 * gammadot;  // u_inf = gammadot y e_z
  E0_ = Q0T * E * Q0_;
  e0_ = to_basis(E0_);

  MatX Ab = MatX::Zero(m_, m_), Bb = MatX::Zero(m_, 5);
  Ab.topLeftCorner(m0_, m0_) = A00_;
  Bb.topRows(m0_) = B00_;
  near_.clear();
  if (G > 1) {
    const double a = p_.radius, mu = p_.viscosity;
    std::vector<Vec3> y0;
    for (int k : groups_[0]) y0.push_back(y_[k]);
    std::vector<Vec3> yr;
    for (int k : rest_) yr.push_back(y_[k]);
    // With M_00 = L L^T (set_bodies) and H = L^-1 M_0R, every product with M_00^-1 is one
    // of H's: S = M_RR - H^T H, and M_R0 M_00^-1 P = H^T (L^-1 P). One triangular solve
    // and one symmetric rank update instead of two general products (about half the
    // operations), exact up to rounding (tests RigidBodies.*).
    H_ = cross_mobility(y0, yr, a, mu);
    llt00_.matrixL().solveInPlace(H_);
    S_ = grand_mobility(yr, a, mu);
    S_.selfadjointView<Eigen::Lower>().rankUpdate(H_.transpose(), -1.0);
    S_llt_.compute(S_);  // reads the lower triangle
    if (S_llt_.info() != Eigen::Success)
      fail(ErrorKind::Numerical, "hydro: Schur complement of the rigid-body far field is not positive definite");
    // W = [M_R0 M_00^-1 Sigma~ - Sigma~_R | M_R0 M_00^-1 C_0 - C_R].
    MatX& W = W_;
    W.setZero(11 * nr_, m_ + 5);
    W.leftCols(m0_).noalias() = H_.transpose() * K0h_;
    W.rightCols(5).noalias() = H_.transpose() * Y0h_;
    for (int l = 0; l < nr_; ++l) {
      const int k = rest_[l], g = body_of_[k];
      const Vec3 r = y_[k] - Yc_[g];
      W.block<11, 6>(11 * l, off_[g]) -= body_block(k, r);
      if (spin_col_[k] >= 0) W.block<3, 3>(11 * l + 3, spin_col_[k]) -= Mat3::Identity();
      W.block<11, 5>(11 * l, m_) -= strain_block(r);
    }
    // W^T S^-1 W = V^T V with V = L_S^-1 W: one triangular solve and a symmetric rank
    // update (lower triangle) instead of a full solve and a general product.
    S_llt_.matrixL().solveInPlace(W);
    MatX& WtSW = G_;
    WtSW.setZero(m_ + 5, m_ + 5);
    WtSW.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose());
    Ab += WtSW.topLeftCorner(m_, m_).selfadjointView<Eigen::Lower>().toDenseMatrix();
    Bb += WtSW.bottomLeftCorner(5, m_).transpose();
    // Near field of pairs with a particle outside body 0.
    const double reach = 2.0 * a + p_.lubrication_range * a;
    for (int k : rest_) {
      for (int i : groups_[0]) {
        if ((y_[k] - y_[i]).norm() >= reach) continue;
        NearPair np;
        if (!near_field_blocks(p_, y_[k] - y_[i], &np.aa, &np.ab, &np.bb)) continue;
        np.a = i;
        np.b = k;
        near_.push_back(np);
      }
    }
    for (int l1 = 0; l1 < nr_; ++l1)
      for (int l2 = l1 + 1; l2 < nr_; ++l2) {
        const int k1 = rest_[l1], k2 = rest_[l2];
        if ((y_[k2] - y_[k1]).norm() >= reach) continue;
        NearPair np;
        if (!near_field_blocks(p_, y_[k2] - y_[k1], &np.aa, &np.ab, &np.bb)) continue;
        np.a = k1;
        np.b = k2;
        near_.push_back(np);
      }
    for (const auto& np : near_) add_near_pair(np, y_, Ab, Bb);
  }
  // To the lab frame: every 3-vector of the body ordering turns with Q_0.
  A.resize(m_, m_);
  b.resize(m_);
  const VecX bb = -Bb * e0_;
  for (int i = 0; i < m_ / 3; ++i) {
    b.segment<3>(3 * i) = Q0_ * bb.segment<3>(3 * i);
    for (int j = 0; j < m_ / 3; ++j) A.block<3, 3>(3 * i, 3 * j) = Q0_ * Ab.block<3, 3>(3 * i, 3 * j) * Q0T;
  }
}

VecX RigidBodyHydro::particle_loads(const VecX& dV) const {
  const int G = bodies();
  SHEARAGG_CHECK(dV.size() == m_, "rigid velocity size");
  const Mat3 Q0T = Q0_.transpose();
  VecX dVb(m_);
  for (int i = 0; i < m_ / 3; ++i) dVb.segment<3>(3 * i) = Q0T * dV.segment<3>(3 * i);
  // v = Sigma dV + c in body-0 coordinates.
  VecX v(11 * n_);
  for (int k = 0; k < n_; ++k) {
    const int g = body_of_[k];
    const Vec3 r = y_[k] - Yc_[g];
    v.segment<11>(11 * k) = body_block(k, r) * dVb.segment<6>(off_[g]) + strain_block(r) * e0_;
    if (spin_col_[k] >= 0) v.segment<3>(11 * k + 3) += dVb.segment<3>(spin_col_[k]);
  }
  // Far field: M^-1 v by the block formula (M_00^-1 v_0 from the precomputed products).
  VecX out = VecX::Zero(11 * n_);
  const VecX m0 = K0T_ * dVb.head(m0_) + Y0_ * e0_;
  VecX s;
  if (G > 1) {
    VecX vr(11 * nr_);
    for (int l = 0; l < nr_; ++l) vr.segment<11>(11 * l) = v.segment<11>(11 * rest_[l]);
    // M_R0 M_00^-1 q_0 = H^T L^-1 q_0 (evaluate)
    const VecX mh = K0h_ * dVb.head(m0_) + Y0h_ * e0_;
    s = S_llt_.solve(H_.transpose() * mh - vr);
  }
  // M_00^-1 M_0R s = L^-T H s
  const VecX o0 = G > 1 ? VecX(m0 + llt00_.matrixU().solve(H_ * s)) : m0;
  for (int i = 0; i < n0_; ++i) out.segment<11>(11 * groups_[0][i]) = o0.segment<11>(11 * i);
  for (int l = 0; l < nr_; ++l) out.segment<11>(11 * rest_[l]) = -s.segment<11>(11 * l);
  // Near field.
  auto add = [&](const NearPair& p) {
    const Eigen::Matrix<double, 11, 1> va = v.segment<11>(11 * p.a), vb = v.segment<11>(11 * p.b);
    out.segment<11>(11 * p.a) += p.aa * va + p.ab * vb;
    out.segment<11>(11 * p.b) += p.ab.transpose() * va + p.bb * vb;
  };
  for (const auto& p : near00_) add(p);
  for (const auto& p : near_) add(p);
  // Force on the particle = minus the force on the fluid; to the lab frame.
  VecX f(6 * n_);
  for (int k = 0; k < n_; ++k) {
    f.segment<3>(6 * k) = -(Q0_ * out.segment<3>(11 * k));
    f.segment<3>(6 * k + 3) = -(Q0_ * out.segment<3>(11 * k + 3));
  }
  return f;
}

}  // namespace shearagg::hydro
