// Retarded van der Waals force between two equal spheres (docs/model.md 4.1, E9), internal units.
#pragma once
#include <cmath>

#include "contact/params.hpp"

namespace shearagg::contact {

// A central pair force and its derivative with respect to the gap h (internal units).
// Positive force = repulsion (acts on b along n_ab, the unit vector from a to b).
struct ForceAndSlope {
  double force = 0.0;  // F(h)
  double slope = 0.0;  // dF/dh
};

// E9 correction g(p) (both branches) and its derivative dg/dp.
//   p <= 1: g = (1 + 3.54 p)/(1 + 1.77 p)^2,          g' = -6.2658 p/(1 + 1.77 p)^3
//   p >  1: g = 0.98/p - 0.434/p^2 + 0.0674/p^3,     g' = -0.98/p^2 + 0.868/p^3 - 0.2022/p^4
double vdw_retardation(double p);
double vdw_retardation_slope(double p);

// E9: F_vdw(h) = -A_H a / (12 (h + z0)^2) g(p), p = 2 pi (h + z0)/lambda, with its slope.
// No cut-off here (the raw formula). Requires h + z0 > 0 (else Error Numerical: the pair
// should have been switched to contact at h = 0).
inline ForceAndSlope vdw_force(const ContactModel& m, double h);  // defined below

// As vdw_force but honouring m.vdw_cutoff: zero force and slope for h > m.vdw_cutoff.
ForceAndSlope vdw_force_cut(const ContactModel& m, double h);

// The interaction energy of the first branch is W = -A_H a/(12 (h+z0)) / (1 + 1.77 p) (the
// classical retarded form whose derivative is branch 1); used by tests as an independent
// check of the force formula (-dW/dh = F_vdw for p <= 1).
double vdw_energy_branch1(const ContactModel& m, double h);

// ---- inline implementation (the force field evaluates E9 for every pair: keep it cheap) ----

[[noreturn]] void vdw_overlap_error(double h);  // Error(Numerical)

inline ForceAndSlope vdw_force(const ContactModel& m, double h) {
  const double u = h + m.z0;  // surface separation plus minimum approach
  if (!(u > 0.0)) vdw_overlap_error(h);
  const double k = 2.0 * M_PI / m.lambda;  // dp/dh
  const double p = k * u;
  const double inv_u = 1.0 / u;
  double g, dg;
  if (p <= 1.0) {
    const double iq = 1.0 / (1.0 + 1.77 * p);
    g = (1.0 + 3.54 * p) * iq * iq;  // E9, first branch
    dg = -6.2658 * p * iq * iq * iq;
  } else {
    const double r = 1.0 / p;
    g = r * (0.98 + r * (-0.434 + r * 0.0674));  // E9, second branch
    dg = r * r * (-0.98 + r * (0.868 - r * 0.2022));
  }
  const double c = m.hamaker / 12.0 * inv_u * inv_u;  // A_H a / (12 (h + z0)^2), a = 1
  ForceAndSlope out;
  out.force = -c * g;                          // E9
  out.slope = c * (2.0 * g * inv_u - k * dg);  // d/dh of E9
  return out;
}

}  // namespace shearagg::contact
