#include "dem/flexible.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "dem/explicit_paper.hpp"
#include "dem/failure_dump.hpp"
#include "dem/rosenbrock_w.hpp"

namespace shearagg::dem {

using Clock = std::chrono::steady_clock;

FlexibleState::FlexibleState(EncounterSystem& sys_, const RunConfig& cfg_, const DemSettings& s_,
                             TrajectoryWriter* traj_, double t0)
    : sys(sys_),
      cfg(cfg_),
      s(s_),
      model(contact::make_model(contact::params_from_config(cfg_), cfg_.units())),
      ff(model),
      hs(dem_hydro_params(cfg_, s_)),
      n(sys_.size()),
      x(sys_.x),
      t(t0),
      traj(traj_) {
  if (cfg.hydro.far_field_coupling == FarFieldCoupling::Exact) hs.set_groups(sys.origin);
  contact::add_bonds(contacts, sys.bonds, 0, model);
  event_tol = s.event_tol > 0 ? s.event_tol : 0.1 * model.z0;
}

void FlexibleState::accept(const std::vector<Vec3>& xn, const std::vector<Vec3>& theta, double dt) {
  for (const auto& p : xn)
    if (!p.allFinite()) numerical("non-finite position");
  const std::vector<Vec3> xo = x;
  x = xn;
  const contact::StepReport r = ff.advance(xo, x, theta, contacts);
  rep.contacts_formed += static_cast<int>(r.formed.size());
  rep.contacts_broken += static_cast<int>(r.broken.size());
  rep.yields += r.yielded_tangential + r.yielded_torsion;
  if (in_yield_relaxation()) ++rep.steps_after_yield;
  if (r.yielded_tangential + r.yielded_torsion > 0) last_yield_t_ = t + dt;
  t += dt;
  ++rep.steps;
  bool run_in = false;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double gap = (x[b] - x[a]).norm() - 2.0;
      rep.min_gap_seen = std::min(rep.min_gap_seen, gap);
      if (gap < s.min_gap)
        numerical("runaway overlap: particles " + std::to_string(a) + " and " + std::to_string(b) + " at gap " +
                  std::to_string(gap) + " a (bound " + std::to_string(s.min_gap) + " a)");
      if (!run_in && gap < kRunInGap && !contacts.contains(a, b)) run_in = true;
    }
  if (run_in) ++rep.steps_in_run_in;
  run_in_ = run_in;
}

void FlexibleState::write_frame() {
  if (traj) traj->frame(t, rep.steps, x, contacts);
}

void FlexibleState::numerical(const std::string& what) {
  failed = true;
  if (traj) traj->discard();
  std::string where;
  if (!s.failure_dump_path.empty() &&
      write_failure_dump(s.failure_dump_path,
                         {what, t, prior_steps + rep.steps, prior_rejected + rep.rejected, &x, &contacts}, cfg.units()))
    where = " (last state written to " + s.failure_dump_path + ")";
  fail(ErrorKind::Numerical, "numerical failure at t = " + std::to_string(t) + "/gammadot, step " +
                                 std::to_string(prior_steps + rep.steps) + ": " + what + where);
}

void FlexibleState::finish(double wall_seconds) {
  write_frame();
  sys.x = x;
  sys.bonds.clear();
  for (const auto& c : contacts.pairs()) sys.bonds.push_back(contact::bond_from_contact(c, c.a, c.b));
  rep.simulated_time = t;
  rep.far_field_builds = hs.reuse_stats().far_field_builds;
  rep.far_field_rotations = hs.reuse_stats().far_field_rotations;
  rep.iterative_solves = hs.reuse_stats().iterative_solves;
  rep.iterative_fallbacks = hs.reuse_stats().iterative_fallbacks;
  rep.wall_seconds = wall_seconds;
}

std::unique_ptr<FlexibleIntegrator> make_flexible_integrator(DemIntegrator integrator, FlexibleState& st) {
  switch (integrator) {
    case DemIntegrator::Implicit:
      return std::make_unique<RosenbrockW>(st, ros2_tableau());
    case DemIntegrator::ImplicitRos34pw2:
      return std::make_unique<RosenbrockW>(st, ros34pw2_tableau());
    case DemIntegrator::ExplicitPaper:
      return std::make_unique<ExplicitPaper>(st);
    case DemIntegrator::Rigid:
      break;
  }
  fail(ErrorKind::Usage, std::string("'") + setting_name(integrator) + "' is not a flexible integrator");
}

DemReport run_flexible(FlexibleState& st, FlexibleIntegrator& integrator, double duration,
                       const std::function<bool(const FlexibleState&)>& stop, double* h_io, bool initial_frame) {
  const auto wall0 = Clock::now();
  auto last_progress = wall0;
  double h = h_io && *h_io > 0 ? *h_io : integrator.first_step();
  // The step handed on to a later leg: the controller's, not the proposal after the last
  // step was clipped to land on `duration` (that proposal scales with the clipped length).
  double h_in = h;
  bool clipped = false;
  if (initial_frame) st.write_frame();
  try {
    while (st.t < duration * (1 - 1e-14)) {
      const std::int64_t steps_before = st.rep.steps;  // a frame only after an accepted step
      h_in = h;
      clipped = duration - st.t < h;
      if (st.prior_steps + st.prior_rejected + st.rep.steps + st.rep.rejected >= st.s.max_steps)
        st.numerical("more than dem.max_steps = " + std::to_string(st.s.max_steps) + " steps");
      h = integrator.attempt(h, duration);
      if (!st.s.quiet && std::chrono::duration<double>(Clock::now() - last_progress).count() > st.s.progress_seconds) {
        last_progress = Clock::now();
        const double total = st.encounter_duration > 0 ? st.encounter_duration : duration;
        std::fprintf(stderr, "dem-encounter: t %.4g/%.4g (%.1f%%), steps %lld (rejected %lld), contacts %zu\n", st.t,
                     total, 100 * st.t / total, static_cast<long long>(st.prior_steps + st.rep.steps),
                     static_cast<long long>(st.prior_rejected + st.rep.rejected), st.contacts.size());
      }
      if (st.traj && st.rep.steps != steps_before && st.rep.steps % std::max(1, st.s.trajectory_stride) == 0)
        st.write_frame();
      if (stop && st.rep.steps != steps_before && stop(st)) break;
    }
  } catch (const Error& e) {
    // Failures detected inside lib/hydro or lib/contact get the same diagnostic dump.
    if (e.kind() == ErrorKind::Numerical && !st.failed) st.numerical(e.what());
    throw;
  }
  st.finish(std::chrono::duration<double>(Clock::now() - wall0).count());
  if (h_io) *h_io = clipped ? std::max(h, h_in) : h;
  return st.rep;
}

Eigen::VectorXd undisturbed_velocity(const std::vector<Vec3>& x) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6 * static_cast<Eigen::Index>(x.size()));
  for (size_t b = 0; b < x.size(); ++b) {
    v[6 * b + 2] = x[b].y();
    v[6 * b + 3] = 0.5;
  }
  return v;
}

}  // namespace shearagg::dem
