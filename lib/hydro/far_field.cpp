// Far-field pair mobility (Durlofsky, Brady & Bossis 1987, appendix) and the two-body
// far-field resistance used to build the near-field correction. docs/model.md section 3.
#include "hydro/far_field.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace shearagg::hydro {

BlockScalars mobility_pair_scalars(double r, double a, double mu) {
  const double p = r / a, p2 = p * p, p3 = p2 * p, p4 = p3 * p, p5 = p4 * p;
  const double k1 = 1.0 / (6 * M_PI * mu * a), k2 = k1 / a, k3 = k2 / a;
  BlockScalars c;
  c.xa = k1 * (1.5 / p - 1.0 / p3);
  c.ya = k1 * (0.75 / p + 0.5 / p3);
  c.yb = k2 * (-0.75 / p2);
  c.xc = k3 * (0.75 / p3);
  c.yc = k3 * (-0.375 / p3);
  c.xg = k2 * (2.25 / p2 - 3.6 / p4);
  c.yg = k2 * (1.2 / p4);
  c.yh = k3 * (-1.125 / p3);
  c.xm = k3 * (-4.5 / p3 + 10.8 / p5);
  c.ym = k3 * (2.25 / p3 - 7.2 / p5);
  c.zm = k3 * (1.8 / p5);
  return c;
}

BlockScalars mobility_self_scalars(double a, double mu) {
  BlockScalars c;
  c.xa = c.ya = 1.0 / (6 * M_PI * mu * a);
  c.xc = c.yc = 1.0 / (8 * M_PI * mu * a * a * a);
  c.xm = c.ym = c.zm = 3.0 / (20 * M_PI * mu * a * a * a);  // (9/10) / (6 pi mu a^3)
  return c;
}

BlockScalars resistance_block_scalars(const PairScalars& s, int w, double a, double mu) {
  const double nA = 6 * M_PI * mu * a, nB = 4 * M_PI * mu * a * a, nC = 8 * M_PI * mu * a * a * a;
  const double nM = (20.0 / 3.0) * M_PI * mu * a * a * a;
  BlockScalars c;
  c.xa = nA * s(Family::XA, w);
  c.ya = nA * s(Family::YA, w);
  c.yb = nB * s(Family::YB, w);
  c.xc = nC * s(Family::XC, w);
  c.yc = nC * s(Family::YC, w);
  c.xg = nB * s(Family::XG, w);
  c.yg = nB * s(Family::YG, w);
  c.yh = nC * s(Family::YH, w);
  c.xm = nM * s(Family::XM, w);
  c.ym = nM * s(Family::YM, w);
  c.zm = nM * s(Family::ZM, w);
  return c;
}

PairScalars extract_pair_scalars(const Eigen::Matrix<double, 22, 22>& R, double mu) {
  const double nA = 6 * M_PI * mu, nB = 4 * M_PI * mu, nC = 8 * M_PI * mu, nM = (20.0 / 3.0) * M_PI * mu;
  Eigen::Matrix3d Dg = Eigen::Vector3d(2.0 / 3, -1.0 / 3, -1.0 / 3).asDiagonal();  // G . e_x, d = e_x
  Eigen::Matrix3d Dm = Eigen::Vector3d(1.0, -0.5, -0.5).asDiagonal();              // eigentensor of d0
  Eigen::Matrix3d Exy = Eigen::Matrix3d::Zero(), Eyz = Eigen::Matrix3d::Zero();
  Exy(0, 1) = Exy(1, 0) = 1;
  Eyz(1, 2) = Eyz(2, 1) = 1;
  const Vec5 vg = to_basis(Dg), vm = to_basis(Dm), w = to_basis(Exy), z = to_basis(Eyz);
  PairScalars out;
  for (int which = 0; which < 2; ++which) {
    const Block11 K = R.block<11, 11>(0, 11 * which);
    out(Family::XA, which) = K(0, 0) / nA;
    out(Family::YA, which) = K(1, 1) / nA;
    out(Family::YB, which) = K(4, 2) / nB;  // B_yz = yb eps_yzx
    out(Family::XC, which) = K(3, 3) / nC;
    out(Family::YC, which) = K(4, 4) / nC;
    const Vec5 g0 = K.block<5, 1>(6, 0), g1 = K.block<5, 1>(6, 1), h2 = K.block<5, 1>(6, 5);
    out(Family::XG, which) = g0.dot(vg) / vg.squaredNorm() / nB;
    out(Family::YG, which) = g1.dot(w) / w.squaredNorm() / nB;
    out(Family::YH, which) = h2.dot(w) / w.squaredNorm() / nC;
    const Eigen::Matrix<double, 5, 5> M = K.block<5, 5>(6, 6);
    out(Family::XM, which) = vm.dot(M * vm) / vm.squaredNorm() / nM;
    out(Family::YM, which) = w.dot(M * w) / w.squaredNorm() / nM;
    out(Family::ZM, which) = z.dot(M * z) / z.squaredNorm() / nM;
  }
  return out;
}

PairScalars two_body_far_field_resistance(double s) {
  const double a = 1.0, mu = 1.0;
  const Eigen::Vector3d d(1, 0, 0);
  Eigen::Matrix<double, 22, 22> M = Eigen::Matrix<double, 22, 22>::Zero();
  const Block11 self = pair_block(mobility_self_scalars(a, mu), d, true);
  const BlockScalars cs = mobility_pair_scalars(s * a, a, mu);
  M.block<11, 11>(0, 0) = self;
  M.block<11, 11>(11, 11) = self;
  M.block<11, 11>(0, 11) = pair_block(cs, d, false);   // response at 1, source 2: d = 1 -> 2
  M.block<11, 11>(11, 0) = pair_block(cs, -d, false);  // response at 2, source 1
  const Eigen::Matrix<double, 22, 22> R = M.llt().solve(Eigen::Matrix<double, 22, 22>::Identity());
  return extract_pair_scalars(R, mu);
}

PairScalars lubrication_scalars(double s) { return exact_resistance(s) - two_body_far_field_resistance(s); }

namespace {
struct LubricationTable {
  static constexpr double u_min = -13.815510557964274;  // ln(1e-6)
  static constexpr double u_max = 2.995732273553991;    // ln(20)
  static constexpr double du = 0.02;
  int n = 0;
  std::vector<PairScalars> f, df;  // value and d/du at the nodes
  LubricationTable() {
    n = static_cast<int>(std::ceil((u_max - u_min) / du)) + 1;
    f.resize(static_cast<size_t>(n));
    df.resize(static_cast<size_t>(n));
    const double eps = 1e-4;  // central difference: truncation ~eps^2/6, round-off ~1e-16/eps
    for (int i = 0; i < n; ++i) {
      const double u = u_min + i * du;
      f[i] = lubrication_scalars(2.0 + std::exp(u));
      df[i] =
          (lubrication_scalars(2.0 + std::exp(u + eps)) - lubrication_scalars(2.0 + std::exp(u - eps))) * (0.5 / eps);
    }
  }
};
}  // namespace

PairScalars lubrication_scalars_tabulated(double s) {
  const double xi = s - 2.0;
  if (!(xi >= 1e-6) || !(xi <= 20.0)) return lubrication_scalars(s);  // also rejects NaN there
  static const LubricationTable T;
  const double x = (std::log(xi) - LubricationTable::u_min) / LubricationTable::du;
  const int i = std::min(std::max(static_cast<int>(x), 0), T.n - 2);
  const double t = x - i, t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  const double d = LubricationTable::du;
  PairScalars out;
  for (size_t k = 0; k < out.v.size(); ++k)
    out.v[k] = h00 * T.f[i].v[k] + h10 * d * T.df[i].v[k] + h01 * T.f[i + 1].v[k] + h11 * d * T.df[i + 1].v[k];
  return out;
}

namespace {
// C2 taper: 1 at x <= 0, 0 at x >= 1.
inline double taper(double x) {
  if (x <= 0) return 1.0;
  if (x >= 1) return 0.0;
  return 1.0 - x * x * x * (10 - 15 * x + 6 * x * x);
}
}  // namespace

Eigen::MatrixXd grand_mobility(const std::vector<Eigen::Vector3d>& y, double a, double mu, bool stresslets_first) {
  const int n = static_cast<int>(y.size()), n5 = 5 * n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(11 * n, 11 * n);
  auto g = [&](int k, int l) { return !stresslets_first ? 11 * k + l : (l < 6 ? n5 + 6 * k + l : 5 * k + (l - 6)); };
  auto place = [&](int ka, int kb, const Block11& B) {
    for (int i = 0; i < 11; ++i) {
      const int gi = g(ka, i);
      for (int j = 0; j < 11; ++j) M(gi, g(kb, j)) = B(i, j);
    }
  };
  const Block11 self = pair_block(mobility_self_scalars(a, mu), Eigen::Vector3d::UnitX(), true);
  for (int k = 0; k < n; ++k) place(k, k, self);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector3d r = y[j] - y[i];
      const double d = r.norm();
      const Block11 B = pair_block(mobility_pair_scalars(d, a, mu), r / d, false);
      place(i, j, B);
      place(j, i, B.transpose());
    }
  return M;
}

Eigen::MatrixXd cross_mobility(const std::vector<Eigen::Vector3d>& y0, const std::vector<Eigen::Vector3d>& y1, double a,
                               double mu) {
  const int n0 = static_cast<int>(y0.size()), n1 = static_cast<int>(y1.size());
  Eigen::MatrixXd M(11 * n0, 11 * n1);
  for (int k = 0; k < n0; ++k)
    for (int l = 0; l < n1; ++l) {
      const Eigen::Vector3d r = y1[l] - y0[k];
      const double d = r.norm();
      if (!(d > 0)) fail(ErrorKind::Numerical, "hydro: coincident particles");
      M.block<11, 11>(11 * k, 11 * l) = pair_block(mobility_pair_scalars(d, a, mu), r / d, false);
    }
  return M;
}

bool near_field_blocks(const HydroParams& p, const Eigen::Vector3d& r, Block11* aa, Block11* ab, Block11* bb) {
  const double a = p.radius, mu = p.viscosity;
  const double dist = r.norm();
  const double h = dist / a - 2.0;
  if (h >= p.lubrication_range) return false;
  const double w = taper((h - p.lubrication_full_gap) / (p.lubrication_range - p.lubrication_full_gap));
  const double s_eff = 2.0 + std::max(h, p.lubrication_cutoff);
  const PairScalars L = lubrication_scalars_tabulated(s_eff) * w;
  const Eigen::Vector3d d = r / dist;
  *aa = pair_block(resistance_block_scalars(L, 0, a, mu), d, true, p.stresslets);
  // bb is aa with d -> -d: the blocks odd in d (B, G and their transposes) change sign.
  *bb = *aa;
  bb->block<3, 3>(3, 0) *= -1;  // B
  bb->block<3, 3>(0, 3) *= -1;  // B^T
  bb->block<5, 3>(6, 0) *= -1;  // G
  bb->block<3, 5>(0, 6) *= -1;  // G^T
  *ab = pair_block(resistance_block_scalars(L, 1, a, mu), d, false, p.stresslets);
  return true;
}

}  // namespace shearagg::hydro
