#include "dem/ballistic.hpp"

#include <cmath>

#include "core/error.hpp"

namespace shearagg::dem {

namespace {

// Contact distance for the bond test after a rigid stick: 2a up to round-off of
// the quadratic solve (relative 1e-9 of the diameter).
constexpr double kTouch = 2.0 * (1.0 + 1e-9);

void stick(EncounterSystem& sys, const Vec3& shift, bool springs) {
  for (int p = sys.n_i; p < sys.size(); ++p) sys.x[static_cast<size_t>(p)] += shift;
  for (int p = 0; p < sys.n_i; ++p)
    for (int q = sys.n_i; q < sys.size(); ++q)
      if ((sys.x[static_cast<size_t>(q)] - sys.x[static_cast<size_t>(p)]).norm() <= kTouch)
        sys.bonds.push_back(new_bond(sys.x, p, q, springs));
}

EncounterResult make_result(const EncounterSystem& sys, const Event& ev, const RunConfig& cfg, const std::string& model,
                            double time) {
  return make_encounter_result(sys, ev, cfg, model, "none", time, 1);
}

}  // namespace

double first_contact_travel(const EncounterSystem& sys, const Vec3& d) {
  double best = -1;
  for (int p = 0; p < sys.n_i; ++p)
    for (int q = sys.n_i; q < sys.size(); ++q) {
      // |r + s d|^2 = 4 with r = x_q - x_p: s^2 + 2 s (r.d) + |r|^2 - 4 = 0.
      const Vec3 r = sys.x[static_cast<size_t>(q)] - sys.x[static_cast<size_t>(p)];
      const double b = r.dot(d), c = r.squaredNorm() - 4.0;
      const double disc = b * b - c;
      if (disc < 0) continue;
      const double s = -b - std::sqrt(disc);  // the entering root
      if (s < 0) continue;                    // already past (or overlapping): not an approach
      if (best < 0 || s < best) best = s;
    }
  return best;
}

EncounterResult resolve_ballistic(EncounterSystem sys, const Event& ev, const RunConfig& cfg) {
  // Streamline of j's centre of mass: velocity gammadot y0 e_z (gammadot = 1).
  const double y0 = ev.offset.y();
  const Vec3 d(0, 0, y0 >= 0 ? 1.0 : -1.0);
  const double s = first_contact_travel(sys, d);
  const double speed = std::max(std::abs(y0), 1e-300);
  if (s >= 0) {
    stick(sys, s * d, cfg.springs_enabled());
    return make_result(sys, ev, cfg, "ballistic", s / speed);
  }
  // Miss: j passes by; report the time to travel from z0 to -z0.
  return make_result(sys, ev, cfg, "ballistic", 2.0 * std::abs(ev.offset.z()) / speed);
}

EncounterResult resolve_merge(EncounterSystem sys, const Event& ev, const RunConfig& cfg) {
  // Sweep j rigidly towards i along a coordinate axis, with j's centre of mass on the
  // line through one of i's particle centres, from a clear distance; the first contact
  // sticks. For compact shapes the first trial hits; the loop over i's particles and
  // the three axes covers non-convex ones (j's centre of mass in a hole of j). The
  // order of the trials is fixed, so the result is deterministic.
  Vec3 ci = Vec3::Zero(), cj = Vec3::Zero();
  for (int p = 0; p < sys.n_i; ++p) ci += sys.x[static_cast<size_t>(p)];
  for (int p = sys.n_i; p < sys.size(); ++p) cj += sys.x[static_cast<size_t>(p)];
  ci /= sys.n_i;
  cj /= sys.n_j;
  double ri = 0, rj = 0;
  for (int p = 0; p < sys.n_i; ++p) ri = std::max(ri, (sys.x[static_cast<size_t>(p)] - ci).norm());
  for (int p = sys.n_i; p < sys.size(); ++p) rj = std::max(rj, (sys.x[static_cast<size_t>(p)] - cj).norm());
  const double clear = 2.0 * (ri + rj) + 4.0;  // no contact possible at the start
  for (int p = 0; p < sys.n_i; ++p) {
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 d = Vec3::Zero();
      d[axis] = 1.0;
      EncounterSystem trial = sys;
      const Vec3 target = sys.x[static_cast<size_t>(p)] - clear * d;
      for (int q = sys.n_i; q < sys.size(); ++q) trial.x[static_cast<size_t>(q)] += target - cj;
      const double s = first_contact_travel(trial, d);
      if (s >= 0) {
        stick(trial, s * d, cfg.springs_enabled());
        return make_result(trial, ev, cfg, "merge", 0.0);
      }
    }
  }
  fail(ErrorKind::Internal, "merge resolver found no contact direction");
}

}  // namespace shearagg::dem
