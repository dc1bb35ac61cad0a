#include "contact/jkr.hpp"

#include <cmath>

#include "core/error.hpp"

namespace shearagg::contact {

namespace {
thread_local int g_last_iterations = 0;
const double kTpo = 0.7937005259840998;  // 2^(-1/3): t at s = 0 (F = -F_adh)
}  // namespace

double jkr_gap(const ContactModel& m, double force) {
  const double x = 1.0 + force / m.f_adh;
  const double s = std::sqrt(x > 0.0 ? x : 0.0);
  return m.h_scale * std::cbrt(0.5 * (1.0 + s)) * (1.0 - 3.0 * s) / 3.0;  // E11
}

double jkr_gap_slope(const ContactModel& m, double force) {
  const double x = 1.0 + force / m.f_adh;
  const double s = std::sqrt(x > 0.0 ? x : 0.0);
  // dh/ds = -(2/9) (b0^2/a) (2 + 3 s) ((1 + s)/2)^(-2/3);  ds/dF = 1/(2 s F_adh)
  const double t = std::cbrt(0.5 * (1.0 + s));
  const double dhds = -(2.0 / 9.0) * m.h_scale * (2.0 + 3.0 * s) / (t * t);
  return dhds / (2.0 * s * m.f_adh);
}

ForceAndSlope jkr_force(const ContactModel& m, double h) {
  ForceAndSlope r;
  if (h >= m.h_po) {  // at or beyond pull-off: F = -F_adh, dF/dh = 0 (exact at h = h_po)
    g_last_iterations = 0;
    r.force = -m.f_adh;
    r.slope = 0.0;
    return r;
  }
  const double y = h / m.h_scale;
  // q(t) = 6 t^4 - 4 t + 3 y, root on t >= t_po. Start at t0 = t_po + (|y|/2)^(1/4), close to
  // the root for large compression (t ~ (|y|/2)^(1/4)); Newton needs q(t0) >= 0 to approach
  // from above, which the doubling loop enforces where t0 falls short (small |y|).
  auto q = [y](double t) { return ((6.0 * t * t * t) * t - 4.0 * t) + 3.0 * y; };
  double t = kTpo + std::sqrt(std::sqrt(std::fabs(y) * 0.5));
  int doublings = 0;
  while (q(t) < 0.0) {
    t *= 2.0;
    SHEARAGG_CHECK(++doublings < 200, "JKR inversion: no upper bracket (non-finite gap?)");
  }
  int it = 0;
  for (; it < 100; ++it) {
    const double qt = q(t);
    const double dq = 24.0 * t * t * t - 4.0;  // >= 8 on t >= t_po
    const double step = qt / dq;
    double t_new = t - step;
    if (t_new < kTpo) t_new = kTpo;  // the root is >= t_po; guards round-off near h_po
    // Monotone convergence from above: stop when the step no longer decreases t.
    if (!(t_new < t) || step <= 4e-16 * t) {
      t = t_new < t ? t_new : t;
      break;
    }
    t = t_new;
  }
  g_last_iterations = it + 1;
  SHEARAGG_CHECK(std::isfinite(t), "JKR inversion produced a non-finite root");
  double s = 2.0 * t * t * t - 1.0;
  if (s < 0.0) s = 0.0;
  r.force = m.f_adh * (s * s - 1.0);
  // dF/dh = (dF/ds)/(dh/ds) = 2 s F_adh / (-(2/9)(b0^2/a)(2 + 3 s)/t^2)
  r.slope = -9.0 * s * m.f_adh * t * t / (m.h_scale * (2.0 + 3.0 * s));
  return r;
}

int jkr_last_iterations() { return g_last_iterations; }

}  // namespace shearagg::contact
