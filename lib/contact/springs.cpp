#include "contact/springs.hpp"

#include <cmath>

namespace shearagg::contact {

namespace {

Mat3 cross_matrix(const Vec3& v) {  // [v]x w = v x w
  Mat3 c;
  c << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return c;
}

// Re-anchor or cap one rod. sign = +1 for u_ab (points along +n), -1 for u_ba.
bool yield_rod(const ContactModel& m, const Vec3& n, Vec3& u, double sign) {
  const Vec3 pu = u - u.dot(n) * n;            // P u
  const double xi = m.rod_length * pu.norm();  // |xi| = L |P u|
  if (!(xi > m.xi_max)) return false;
  if (m.yield == YieldRule::Reanchor) {
    u = sign * n;  // unstrained: the rod points at the partner's centre again
  } else {
    // Cap: xi = -L P u has magnitude xi_max along its current direction.
    const double sigma = m.xi_max / m.rod_length;  // < 1 (make_model checks xi_max < 2a)
    u = sign * std::sqrt(1.0 - sigma * sigma) * n + sigma * (pu / pu.norm());
  }
  return true;
}

}  // namespace

SpringState spring_at_creation(const Vec3& n) {
  SpringState s;
  s.rod_a = n;
  s.rod_b = -n;
  s.torsion = 0.0;
  return s;
}

SpringStrain spring_strain(const ContactModel& m, const Vec3& d, const SpringState& s) {
  const Vec3 n = d.normalized();
  SpringStrain e;
  e.xi_ab = -m.rod_length * (s.rod_a - s.rod_a.dot(n) * n);  // -L P u_ab
  e.xi_ba = -m.rod_length * (s.rod_b - s.rod_b.dot(n) * n);  // -L P u_ba
  return e;
}

PairLoads spring_loads(const ContactModel& m, const Vec3& d, const SpringState& s) {
  const Vec3 n = d.normalized();
  const SpringStrain e = spring_strain(m, d, s);
  PairLoads l;
  l.f_a = m.k_t * (e.xi_ab - e.xi_ba);                                         // E13
  l.f_b = -l.f_a;                                                              // E13
  l.t_a = m.rod_length * m.k_t * n.cross(e.xi_ab) + m.k_phi * s.torsion * n;   // E14 + E15
  l.t_b = -m.rod_length * m.k_t * n.cross(e.xi_ba) - m.k_phi * s.torsion * n;  // E14 + E15
  return l;
}

double spring_energy(const ContactModel& m, const Vec3& d, const SpringState& s) {
  const SpringStrain e = spring_strain(m, d, s);
  return 0.5 * m.k_t * (e.xi_ab.squaredNorm() + e.xi_ba.squaredNorm()) + 0.5 * m.k_phi * s.torsion * s.torsion;
}

Mat12 spring_jacobian(const ContactModel& m, const Vec3& d, const SpringState& s) {
  const double r = d.norm();
  const Vec3 n = d / r;
  const Mat3 I = Mat3::Identity();
  const Mat3 P = I - n * n.transpose();
  const Mat3 Pr = P / r;  // dn/dd
  const double L = m.rod_length, k = m.k_t, kp = m.k_phi, phi = s.torsion;
  const SpringStrain e = spring_strain(m, d, s);
  const Vec3& ua = s.rod_a;
  const Vec3& ub = s.rod_b;
  // d xi / d d = L [(n.u) I + n u^T] dn/dd   (from xi = -L (u - (u.n) n))
  const Mat3 Ga = L * (ua.dot(n) * I + n * ua.transpose()) * Pr;
  const Mat3 Gb = L * (ub.dot(n) * I + n * ub.transpose()) * Pr;
  // d xi_ab / d theta_a = L P [u_ab]x ; d xi_ba / d theta_b = L P [u_ba]x
  const Mat3 Ha = L * P * cross_matrix(ua);
  const Mat3 Hb = L * P * cross_matrix(ub);
  const Mat3 Nx = cross_matrix(n);
  const Mat3 nn = n * n.transpose();

  // F_a = k (xi_ab - xi_ba)
  const Mat3 dFa_dd = k * (Ga - Gb);
  const Mat3 dFa_dta = k * Ha;
  const Mat3 dFa_dtb = -k * Hb;
  // T_a = L k n x xi_ab + kp phi n
  const Mat3 dTa_dd = L * k * (-cross_matrix(e.xi_ab) * Pr + Nx * Ga) + kp * phi * Pr;
  const Mat3 dTa_dta = L * k * Nx * Ha - kp * nn;
  const Mat3 dTa_dtb = kp * nn;
  // T_b = -L k n x xi_ba - kp phi n
  const Mat3 dTb_dd = -L * k * (-cross_matrix(e.xi_ba) * Pr + Nx * Gb) - kp * phi * Pr;
  const Mat3 dTb_dta = kp * nn;
  const Mat3 dTb_dtb = -L * k * Nx * Hb - kp * nn;

  // Rows [F_a, T_a, F_b, T_b], columns [x_a, theta_a, x_b, theta_b]; d/dx_b = d/dd = -d/dx_a.
  Mat12 J = Mat12::Zero();
  J.block<3, 3>(0, 0) = -dFa_dd;
  J.block<3, 3>(0, 3) = dFa_dta;
  J.block<3, 3>(0, 6) = dFa_dd;
  J.block<3, 3>(0, 9) = dFa_dtb;
  J.block<3, 3>(3, 0) = -dTa_dd;
  J.block<3, 3>(3, 3) = dTa_dta;
  J.block<3, 3>(3, 6) = dTa_dd;
  J.block<3, 3>(3, 9) = dTa_dtb;
  J.block<3, 3>(6, 0) = dFa_dd;  // F_b = -F_a
  J.block<3, 3>(6, 3) = -dFa_dta;
  J.block<3, 3>(6, 6) = -dFa_dd;
  J.block<3, 3>(6, 9) = -dFa_dtb;
  J.block<3, 3>(9, 0) = -dTb_dd;
  J.block<3, 3>(9, 3) = dTb_dta;
  J.block<3, 3>(9, 6) = dTb_dd;
  J.block<3, 3>(9, 9) = dTb_dtb;
  return J;
}

Vec3 rotate(const Vec3& theta, const Vec3& v) {
  const double angle = theta.norm();
  if (angle < 1e-300) return v;
  const Vec3 k = theta / angle;
  const double c = std::cos(angle), sn = std::sin(angle);
  return v * c + k.cross(v) * sn + k * (k.dot(v) * (1.0 - c));
}

void advance_spring(SpringState& s, const Vec3& theta_a, const Vec3& theta_b, const Vec3& axis) {
  s.rod_a = rotate(theta_a, s.rod_a).normalized();
  s.rod_b = rotate(theta_b, s.rod_b).normalized();
  s.torsion += (theta_b - theta_a).dot(axis);  // E15: d phi = (Omega_b - Omega_a) . n dt
}

YieldEvents apply_yield(const ContactModel& m, const Vec3& d, SpringState& s) {
  const Vec3 n = d.normalized();
  YieldEvents y;
  y.rod_a = yield_rod(m, n, s.rod_a, +1.0);
  y.rod_b = yield_rod(m, n, s.rod_b, -1.0);
  if (std::fabs(s.torsion) > m.phi_max) {
    y.torsion = true;
    s.torsion = (m.yield == YieldRule::Reanchor) ? 0.0 : std::copysign(m.phi_max, s.torsion);
  }
  return y;
}

}  // namespace shearagg::contact
