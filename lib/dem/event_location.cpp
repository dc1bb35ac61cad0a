#include "dem/event_location.hpp"

#include <algorithm>
#include <cmath>

namespace shearagg::dem {

double crossing_fraction(const contact::ForceField& ff, const contact::ContactSet& contacts,
                         const std::vector<Vec3>& x0, const std::vector<Vec3>& x1, double allow) {
  const int n = static_cast<int>(x0.size());
  const double form_at = ff.switch_gap(false), break_at = ff.switch_gap(true);
  double frac = 1.0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const Vec3 r0 = x0[b] - x0[a];
      const Vec3 dr = (x1[b] - x1[a]) - r0;
      if (contacts.contains(a, b)) {
        const double g0 = r0.norm() - 2.0, g1 = (r0 + dr).norm() - 2.0;
        const double lim = break_at + allow;
        if (g1 > lim && g1 > g0) frac = std::min(frac, std::max(0.0, (break_at + 0.5 * allow - g0) / (g1 - g0)));
        continue;
      }
      const double dd = dr.squaredNorm();
      if (dd == 0) continue;
      const double s_min = std::clamp(-r0.dot(dr) / dd, 0.0, 1.0);
      const double closest = (r0 + s_min * dr).norm() - 2.0;
      if (closest >= form_at - allow) continue;
      // First s with |r0 + s dr| = 2 + form_at - allow/2 (aim inside the admissible window).
      const double D = 2.0 + form_at - 0.5 * allow;
      const double bq = r0.dot(dr), cq = r0.squaredNorm() - D * D;
      const double disc = bq * bq - dd * cq;
      const double s = disc > 0 ? (-bq - std::sqrt(disc)) / dd : s_min;
      frac = std::min(frac, std::max(0.0, s));
    }
  return frac;
}

double approach_fraction(const contact::ContactSet& contacts, const std::vector<Vec3>& x0, const std::vector<Vec3>& x1,
                         double fraction, double event_tol) {
  const int n = static_cast<int>(x0.size());
  double frac = 1.0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const Vec3 r0 = x0[b] - x0[a];
      const double r = r0.norm(), gap = r - 2.0;
      if (gap > 1.0 || contacts.contains(a, b)) continue;
      const double closing = -((x1[b] - x1[a]) - r0).dot(r0 / r);  // > 0: approaching
      const double allowed = fraction * std::max(gap, 0.0) + event_tol;
      if (closing > allowed) frac = std::min(frac, allowed / closing);
    }
  return frac;
}

}  // namespace shearagg::dem
