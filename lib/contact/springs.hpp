// Population B bond springs (docs/model.md 4.3, Becker & Briesen 2008), internal units (a = 1).
//
// Reading of the model [choice, docs/contact.md "Spring reading"]: each bonded particle
// carries a body-fixed rod of length L = 2a, stored here as a lab-frame unit vector that is
// rotated with the particle (u_ab on a, u_ba on b; at creation u_ab = n_ab, u_ba = -n_ab).
// With d = x_b - x_a, r = |d|, n = d/r, P = I - n n^T (projector on the tangent plane):
//   xi_ab = P (x_b - (x_a + L u_ab)) = -L P u_ab,   xi_ba = P (x_a - (x_b + L u_ba)) = -L P u_ba
//   (P d = 0, so the centre-to-centre part drops out exactly)
//   E13: F_a = k_t (xi_ab - xi_ba),   F_b = -F_a
//   E14: T_a = L k_t n x xi_ab,       T_b = -L k_t n x xi_ba
//   E15: T_a += k_phi phi n,          T_b -= k_phi phi n,   d phi/dt = (Omega_b - Omega_a) . n
// Energy U = (k_t/2)(|xi_ab|^2 + |xi_ba|^2) + (k_phi/2) phi^2; E13-E14 are -grad U up to
// relative O(|xi|^2/L^2) (the factor n.u_ab ~ 1) and O(|h|/L) (lever L = 2a vs r = 2a + h).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "contact/params.hpp"

namespace shearagg::contact {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat12 = Eigen::Matrix<double, 12, 12>;

// Spring state of one bond (maps 1:1 to shearagg::Bond's rod_p, rod_q, torsion).
struct SpringState {
  Vec3 rod_a = Vec3::Zero();  // u_ab: unit, lab frame, rotates with particle a
  Vec3 rod_b = Vec3::Zero();  // u_ba: unit, lab frame, rotates with particle b
  double torsion = 0.0;       // phi_ab, rad
};

// Unstrained springs for a bond created with unit normal n (from a to b).
SpringState spring_at_creation(const Vec3& n);

struct SpringStrain {
  Vec3 xi_ab = Vec3::Zero();
  Vec3 xi_ba = Vec3::Zero();
};
// Tangential elongations for centre offset d = x_b - x_a.
SpringStrain spring_strain(const ContactModel& m, const Vec3& d, const SpringState& s);

// Forces and torques of one bond's springs (E13-E15). Positive force along +n pushes b away.
struct PairLoads {
  Vec3 f_a = Vec3::Zero(), t_a = Vec3::Zero(), f_b = Vec3::Zero(), t_b = Vec3::Zero();
};
PairLoads spring_loads(const ContactModel& m, const Vec3& d, const SpringState& s);

// U = (k_t/2)(|xi_ab|^2 + |xi_ba|^2) + (k_phi/2) phi^2.
double spring_energy(const ContactModel& m, const Vec3& d, const SpringState& s);

// Analytic Jacobian of E13-E15: d[F_a, T_a, F_b, T_b] / d[x_a, theta_a, x_b, theta_b] (12 x 12),
// theta an infinitesimal rotation vector of the particle (rods: du = dtheta x u;
// torsion: dphi = (dtheta_b - dtheta_a) . n).
Mat12 spring_jacobian(const ContactModel& m, const Vec3& d, const SpringState& s);

// Rodrigues rotation of v by the rotation vector theta (angle |theta| about theta/|theta|).
Vec3 rotate(const Vec3& theta, const Vec3& v);

// Advance one step: rods rotated by the particles' rotation vectors theta_a, theta_b
// (Omega dt), re-normalised; torsion += (theta_b - theta_a) . axis, with axis the bond normal
// over the step (ForceField uses the normalised mean of the old and new n).
void advance_spring(SpringState& s, const Vec3& theta_a, const Vec3& theta_b, const Vec3& axis);

// Yield rule at the current normal (docs/model.md 4.3): a tangential spring with |xi| > xi_max, or
// the torsion with |phi| > phi_max, is re-anchored unstrained (YieldRule::Reanchor: rod along
// the current centre line, phi = 0) or capped at the maximum (YieldRule::Cap: xi = xi_max
// along the current xi direction, phi = phi_max sign(phi)). The JKR contact is untouched.
struct YieldEvents {
  bool rod_a = false, rod_b = false, torsion = false;
  bool any() const { return rod_a || rod_b || torsion; }
};
YieldEvents apply_yield(const ContactModel& m, const Vec3& d, SpringState& s);

}  // namespace shearagg::contact
