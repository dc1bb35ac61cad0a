// The one place where SI values and the internal dimensionless system meet
// (docs/model.md section 1, internal units [choice]):
//   length  a                      (primary-particle radius)
//   time    1/gammadot             (inverse shear rate)
//   force   6 pi mu a^2 gammadot   (so a single sphere's Stokes drag coefficient is 1)
// Derived: velocity a*gammadot, torque force*a, energy force*a, viscosity such that
// 6 pi mu a = 1, i.e. mu_internal = 1/(6 pi); stiffness force/a.
// Every file stores SI values; readers call to_internal_*, writers to_si_*.
#pragma once
#include <cmath>

namespace shearagg {

struct Units {
  double length = 1.0;  // m per internal length unit (= a)
  double time = 1.0;    // s per internal time unit (= 1/gammadot)
  double force = 1.0;   // N per internal force unit (= 6 pi mu a^2 gammadot)

  static Units from_physical(double radius_m, double shear_rate_per_s, double viscosity_pa_s) {
    Units u;
    u.length = radius_m;
    u.time = 1.0 / shear_rate_per_s;
    u.force = 6.0 * M_PI * viscosity_pa_s * radius_m * radius_m * shear_rate_per_s;
    return u;
  }

  double velocity() const { return length / time; }
  double torque() const { return force * length; }
  double energy() const { return force * length; }
  double stiffness() const { return force / length; }            // N/m
  double torsional_stiffness() const { return force * length; }  // N m / rad
  double surface_energy() const { return force / length; }       // J/m^2 = N/m
  double pressure() const { return force / (length * length); }  // Pa
  double volume() const { return length * length * length; }
  double frequency() const { return 1.0 / time; }
  // Internal viscosity: 6 pi mu a = 1 with a = 1.
  static constexpr double internal_viscosity() { return 1.0 / (6.0 * M_PI); }
};

}  // namespace shearagg
