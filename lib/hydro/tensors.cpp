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
  Eigen::Matrix3d B;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += eps(i, j, k) * d(k);
      B(i, j) = c.yb * s;
    }
  K.block<3, 3>(3, 0) = B;
  // G and H as 9 x 3 (row 3i+j), projected to 5 x 3.
  Eigen::Matrix<double, 9, 3> G9, H9;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        G9(3 * i + j, k) = c.xg * (d(i) * d(j) - kd(i, j) / 3.0) * d(k) +
                           c.yg * (d(i) * kd(j, k) + d(j) * kd(i, k) - 2 * d(i) * d(j) * d(k));
        double h = 0;
        for (int l = 0; l < 3; ++l) h += eps(i, k, l) * d(l) * d(j) + eps(j, k, l) * d(l) * d(i);
        H9(3 * i + j, k) = c.yh * h;
      }
  const Eigen::Matrix<double, 5, 3> G = Bas * G9, H = Bas * H9;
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
