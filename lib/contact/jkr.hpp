// JKR contact between two equal spheres (docs/model.md 4.2, E10-E12), internal units.
//
// E11 gives the gap as a function of the normal load F (positive = compressive/repulsive):
//   h(F) = (b0^2/a) ((1 + s)/2)^(1/3) (1 - 3 s)/3,   s = sqrt(1 + F/F_adh),   F >= -F_adh.
// With t = ((1 + s)/2)^(1/3) (s = 2 t^3 - 1, t >= t_po = 2^(-1/3)) this is
//   h / (b0^2/a) = y = t (4 - 6 t^3)/3   <=>   q(t) = 6 t^4 - 4 t + 3 y = 0,
// and q is convex and strictly increasing on t >= t_po (q' = 24 t^3 - 4 >= 8 there), so for
// every y <= y_po = h_po/(b0^2/a) there is exactly one root, which Newton's method started
// at any t0 with q(t0) >= 0 approaches monotonically from above (no overshoot, no failure).
// That gives F_JKR(h) = F_adh (s^2 - 1) on the whole branch h <= h_po.
#pragma once
#include "contact/params.hpp"
#include "contact/vdw.hpp"

namespace shearagg::contact {

// E11: gap h (units of a) at normal load F (units of the internal force), F >= -F_adh.
double jkr_gap(const ContactModel& m, double force);
// dh/dF at load F (F > -F_adh; at F = -F_adh the slope is infinite).
double jkr_gap_slope(const ContactModel& m, double force);

// The JKR force as a function of the gap, the inverse of E11, with dF/dh.
// For h <= h_po: the unique root (robust Newton on t, see above), slope = 1/(dh/dF)
// (= 0 at h = h_po, where dh/dF is infinite). For h > h_po (beyond rupture; a pair in
// contact there is switched off by the state update): clamped to F = -F_adh, slope 0,
// so the contact branch is continuous up to the switch.
ForceAndSlope jkr_force(const ContactModel& m, double h);

// Number of Newton iterations the last call of jkr_force on this thread needed
// (diagnostic for tests).
int jkr_last_iterations();

}  // namespace shearagg::contact
