// Tensor forms of the pair blocks (Kim & Karrila 1991, section 11.3). See tensors.hpp.
#include "hydro/tensors.hpp"

#include <cmath>

namespace shearagg::hydro {

namespace {
Eigen::Matrix<double, 5, 9> make_basis() {
  const double r3 = std::sqrt(3.0), r2 = std::sqrt(2.0);
  // e1, e3: diagonal tensors with e:S = (alpha - gamma) Sxx + (beta - gamma) Syy for
  // traceless S, gamma = -1/sqrt3 (so that they are traceless and of unit norm).
  const double g = -1.0 / r3;
  const double a1 = (r3 + 1) / 2 + g, b1 = (r3 - 1) / 2 + g;
  Eigen::Matrix<double, 5, 9> B = Eigen::Matrix<double, 5, 9>::Zero();
  B(0, 0) = a1, B(0, 4) = b1, B(0, 8) = g;
  B(1, 1) = B(1, 3) = 1 / r2;
  B(2, 0) = b1, B(2, 4) = a1, B(2, 8) = g;
  B(3, 2) = B(3, 6) = 1 / r2;
  B(4, 5) = B(4, 7) = 1 / r2;
  return B;
}
inline double eps(int i, int j, int k) {
  return 0.5 * (i - j) * (j - k) * (k - i);  // Levi-Civita for indices 0..2
}
inline double kd(int i, int j) { return i == j ? 1.0 : 0.0; }
}  // namespace

const Eigen::Matrix<double, 5, 9>& stresslet_basis() {
  static const Eigen::Matrix<double, 5, 9> B = make_basis();
  return B;
}

Vec5 to_basis(const Eigen::Matrix3d& S) {
  Eigen::Matrix<double, 9, 1> f;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f(3 * i + j) = S(i, j);
  return stresslet_basis() * f;
}

Eigen::Matrix3d from_basis(const Vec5& c) {
  const Eigen::Matrix<double, 9, 1> f = stresslet_basis().transpose() * c;
  Eigen::Matrix3d S;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S(i, j) = f(3 * i + j);
  return S;
}

Block11 pair_block(const BlockScalars& c, const Eigen::Vector3d& d, bool self_block, bool with_M) {
  const auto& Bas = stresslet_basis();
  const Eigen::Matrix3d dd = d * d.transpose();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Block11 K = Block11::Zero();
  K.block<3, 3>(0, 0) = c.xa * dd + c.ya * (I - dd);
  K.block<3, 3>(3, 3) = c.xc * dd + c.yc * (I - dd);
  // B_ij = yb eps_ijk d_k
  Eigen::Matrix3d B;
  B << 0, c.yb * d(2), -c.yb * d(1), -c.yb * d(2), 0, c.yb * d(0), c.yb * d(1), -c.yb * d(0), 0;
  K.block<3, 3>(3, 0) = B;
  // G and H column by column: for fixed k, G_ijk and H_ijk are symmetric traceless
  // 3 x 3 tensors, projected on the basis with sym5 (= stresslet_basis() applied to them):
  //   G_.k = xg (d d^T - I/3) d_k + yg (d e_k^T + e_k d^T - 2 d_k d d^T),
  //   H_.k = yh (a_k d^T + d a_k^T),  a_k = e_k x d  (eps_ikl d_l = (e_k x d)_i).
  const double r3 = std::sqrt(3.0), r2 = std::sqrt(2.0);
  const double p = (r3 + 1) / 2, q = (r3 - 1) / 2;
  auto sym5 = [&](const Eigen::Matrix3d& S) {
    Vec5 v;
    v << p * S(0, 0) + q * S(1, 1), r2 * S(0, 1), q * S(0, 0) + p * S(1, 1), r2 * S(0, 2), r2 * S(1, 2);
    return v;
  };
  Eigen::Matrix<double, 5, 3> G, H;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d ek = Eigen::Vector3d::Unit(k);
    const Eigen::Matrix3d Gk =
        c.xg * d(k) * (dd - I / 3.0) + c.yg * (d * ek.transpose() + ek * d.transpose() - 2 * d(k) * dd);
    const Eigen::Vector3d ak = ek.cross(d);
    const Eigen::Matrix3d Hk = c.yh * (ak * d.transpose() + d * ak.transpose());
    G.col(k) = sym5(Gk);
    H.col(k) = sym5(Hk);
  }
  K.block<5, 3>(6, 0) = G;
  K.block<5, 3>(6, 3) = H;
  if (self_block) {
    K.block<3, 3>(0, 3) = B.transpose();
    K.block<3, 5>(0, 6) = G.transpose();
  } else {
    K.block<3, 3>(0, 3) = -B.transpose();
    K.block<3, 5>(0, 6) = -G.transpose();
  }
  K.block<3, 5>(3, 6) = H.transpose();
  if (!with_M) return K;
  // M (KK 11.3): d0, d1, d2 as a 9 x 9 map, projected to 5 x 5.
  Eigen::Matrix<double, 9, 9> M9;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          const double di = d(i), dj = d(j), dk = d(k), dl = d(l);
          const double d0 = 1.5 * (di * dj - kd(i, j) / 3) * (dk * dl - kd(k, l) / 3);
          const double four = di * kd(j, l) * dk + dj * kd(i, l) * dk + di * kd(j, k) * dl + dj * kd(i, k) * dl;
          const double d1 = 0.5 * four - 2 * di * dj * dk * dl;
          const double d2 = 0.5 * (kd(i, k) * kd(j, l) + kd(j, k) * kd(i, l) - kd(i, j) * kd(k, l) +
                                   di * dj * kd(k, l) + kd(i, j) * dk * dl - four + di * dj * dk * dl);
          M9(3 * i + j, 3 * k + l) = c.xm * d0 + c.ym * d1 + c.zm * d2;
        }
  K.block<5, 5>(6, 6) = Bas * M9 * Bas.transpose();
  return K;
}

}  // namespace shearagg::hydro
