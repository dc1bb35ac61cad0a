#include "contact/vdw.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace shearagg::contact {

double vdw_retardation(double p) {
  if (p <= 1.0) {
    const double q = 1.0 + 1.77 * p;
    return (1.0 + 3.54 * p) / (q * q);
  }
  const double r = 1.0 / p;
  return r * (0.98 + r * (-0.434 + r * 0.0674));
}

double vdw_retardation_slope(double p) {
  if (p <= 1.0) {
    const double q = 1.0 + 1.77 * p;
    // d/dp (1 + 3.54p)/q^2 = [3.54 q - 2*1.77 (1 + 3.54 p)]/q^3 = -(2*1.77*1.77) p / q^3
    return -6.2658 * p / (q * q * q);
  }
  const double r = 1.0 / p;
  return r * r * (-0.98 + r * (0.868 - r * 0.2022));
}

void vdw_overlap_error(double h) {
  std::ostringstream os;
  os << "van der Waals force (E9) evaluated at gap h = " << h << " a <= -z0 for a pair not in contact";
  fail(ErrorKind::Numerical, os.str());
}

ForceAndSlope vdw_force_cut(const ContactModel& m, double h) {
  if (h > m.vdw_cutoff) return {};
  return vdw_force(m, h);
}

double vdw_energy_branch1(const ContactModel& m, double h) {
  const double u = h + m.z0;
  const double p = 2.0 * M_PI * u / m.lambda;
  return -m.hamaker / (12.0 * u) / (1.0 + 1.77 * p);
}

}  // namespace shearagg::contact
