#include "dem/stokesian_dem.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/error.hpp"
#include "dem/flexible.hpp"
#include "dem/rigid_clusters.hpp"
#include "dem/rosenbrock_w.hpp"
#include "dem/trajectory.hpp"

namespace shearagg::dem {

using Clock = std::chrono::steady_clock;

hydro::HydroParams dem_hydro_params(const RunConfig& cfg) {
  hydro::HydroParams p;
  const double a = cfg.system.radius;
  p.lubrication_cutoff = cfg.hydro.lubrication_cutoff / a;
  p.set_lubrication_range(cfg.hydro.lubrication_range / a);
  p.refresh_fraction = cfg.hydro.far_field_refresh;
  p.stresslets = false;  // the DEM needs velocities only
  return p;
}

hydro::HydroParams dem_hydro_params(const RunConfig& cfg, const DemSettings& s) {
  hydro::HydroParams p = dem_hydro_params(cfg);
  p.iterative_min_particles = s.iterative_min_particles;
  return p;
}

DemSettings DemSettings::from_config(const RunConfig& cfg) {
  DemSettings s;
  s.integrator = cfg.dem.integrator;
  s.dt_base = cfg.dem.dt_base * cfg.system.shear_rate;  // s -> 1/gammadot
  s.tol = cfg.dem.abs_tol;
  s.max_steps = cfg.dem.max_steps;
  return s;
}

nlohmann::json DemReport::to_json() const {
  nlohmann::json j = {
      {"steps", steps},
      {"rejected_steps", rejected},
      {"contacts_formed", contacts_formed},
      {"contacts_broken", contacts_broken},
      {"spring_yields", yields},
      {"min_gap_over_radius", min_gap_seen},
      {"far_field_builds", far_field_builds},
      {"far_field_rotations", far_field_rotations},
      {"iterative_solves", iterative_solves},
      {"iterative_fallbacks", iterative_fallbacks},
      {"accepted_limited_by", {{"translation", limited_by[0]}, {"rotation", limited_by[1]}, {"gap", limited_by[2]}}},
      {"rejected_by",
       {{"translation", rejected_by[0]},
        {"rotation", rejected_by[1]},
        {"gap", rejected_by[2]},
        {"stage_overlap", rejected_by[3]},
        {"contact_event", rejected_by[4]}}},
      {"steps_in_run_in", steps_in_run_in},
      {"steps_after_yield", steps_after_yield},
      {"wall_seconds", wall_seconds}};
  if (rigid_used)
    j["rigid_clusters"] = {
        {"max_load_over_yield", rigid_max_load_ratio}, {"body_far_field_inversions", rigid_body_builds},
        {"handovers_to_flexible", rigid_handovers},    {"reshapes", rigid_reshapes},
        {"flexible_time", rigid_flexible_time},        {"last_handover_reason", rigid_handover_reason}};
  return j;
}

double encounter_duration(const Event& ev, double n_rot) {
  const double y0 = std::max(std::abs(ev.offset.y()), 1e-12);
  return std::max(0.0, std::abs(ev.offset.z()) - (ev.radius_i + ev.radius_j)) / y0 + 4.0 * M_PI * n_rot;
}

namespace {
// The positions and bonds of a checkpoint (EncounterCheckpoint) into sys, after checking
// that it fits the encounter (Error(Mismatch) otherwise).
void restore(EncounterSystem& sys, const EncounterCheckpoint& c, double duration) {
  if (c.x.size() != sys.x.size())
    fail(ErrorKind::Mismatch, "checkpoint: it has " + std::to_string(c.x.size()) + " particles, the encounter " +
                                  std::to_string(sys.x.size()));
  if (!(c.t > 0 && c.t < duration))
    fail(ErrorKind::Mismatch, "checkpoint: its time " + std::to_string(c.t) +
                                  " is not inside the encounter (duration " + std::to_string(duration) + ")");
  sys.x = c.x;
  sys.bonds = c.bonds;
}
}  // namespace

DemReport simulate(EncounterSystem& sys, double duration, const RunConfig& cfg, const DemSettings& s) {
  const auto wall0 = Clock::now();
  std::unique_ptr<TrajectoryWriter> traj;
  if (!s.trajectory_path.empty())
    traj = std::make_unique<TrajectoryWriter>(s.trajectory_path, cfg.units(), sys.origin,
                                              std::array<std::int64_t, 2>{sys.id_i, sys.id_j});
  DemReport rep;
  // Population A's rigid networks, considered from rigid_network_min_particles in all.
  const bool networks = s.integrator == DemIntegrator::Implicit && s.rigid_networks && !cfg.springs_enabled() &&
                        sys.size() >= s.rigid_network_min_particles;
  if (s.integrator == DemIntegrator::Rigid || networks) {
    // Population A's rigid networks end a leg at each multiple of rigid_leg_duration reached
    // while rigid (the development integrator Rigid of population B runs no legs).
    const double L = networks && s.rigid_leg_duration > 0 ? s.rigid_leg_duration : 0;
    if (s.resume_from && !(L > 0 && s.resume_from->rigid))
      fail(ErrorKind::Mismatch, L > 0 ? "checkpoint: it is not one of rigid networks, as this encounter is"
                                      : "checkpoint: this encounter moves rigid clusters, which are not run in legs");
    // Rigid clusters while the yield monitor allows; a flexible window (the implicit
    // integrator) where it does not, then rigid again. A window that is followed by
    // less than kMinRigid of rigid motion doubles for the next time, so that a cluster
    // that stays near yield is not re-made rigid (one far-field inversion each) over
    // and over.
    // Population A's windows are only a minimum (the flexible part ends when the rigid
    // description holds again), so they start shorter.
    constexpr double kFirstWindow = 0.5, kFirstWindowA = 0.1, kMinRigid = 1.0;  // 1/gammadot
    double t = 0, window = cfg.springs_enabled() ? kFirstWindow : kFirstWindowA;
    double rigid_since = 0;  // start of the present rigid part (legs do not restart it)
    double h_leg = 0;        // the first step of a rigid run that continues a leg
    bool first = true, initial_frame = true;
    std::vector<std::vector<int>> bodies;  // population A: the last valid rigid bodies
    if (s.resume_from) {
      const EncounterCheckpoint& c = *s.resume_from;
      restore(sys, c, duration);
      t = c.t;
      h_leg = c.h;
      rep = c.report;
      window = c.rigid->window;
      rigid_since = c.rigid->rigid_since;
      bodies = c.rigid->bodies;
      first = false;  // a resumed run's trajectory starts with the checkpoint's state, as population B's
    }
    while (t < duration * (1 - 1e-14)) {
      RigidLeg leg;
      if (L > 0) leg.end = (std::floor(t / L * (1 + 1e-12)) + 1) * L;  // t may sit a rounding below a multiple
      leg.h0 = h_leg;
      leg.initial_frame = initial_frame;
      const RigidRun rr = simulate_rigid(sys, t, duration, cfg, s, traj.get(), bodies, leg);
      initial_frame = true;
      h_leg = 0;
      if (!rr.bodies.empty()) bodies = rr.bodies;
      if (!s.quiet && rr.stopped_at >= 0)
        std::fprintf(stderr, "dem-encounter: rigid clusters handed over to the flexible integrator at t = %g: %s\n",
                     rr.stopped_at, rr.reason.c_str());
      if (first) {
        rep = rr.report;
      } else {
        rep.append(rr.report);
      }
      first = false;
      if (rr.leg_end) {
        t = rr.report.simulated_time;
        h_leg = rr.h_next;
        initial_frame = false;  // the leg's end frame is written
        if (s.on_leg_end) s.on_leg_end(EncounterCheckpoint{t, h_leg, -1e300, sys.x, sys.bonds, rep,
                                                           RigidNetworkState{window, rigid_since, bodies}});
        continue;
      }
      if (rr.stopped_at < 0) break;
      DemSettings si = s;
      si.integrator = DemIntegrator::Implicit;
      if (!cfg.springs_enabled()) {
        // Population A: flexible until the rigid description holds again (NetworkResume,
        // pairs of different clusters at twice the hand-over gap), at least `window`
        // after the hand-over (a hand-over by load would otherwise return at once).
        if (rr.stopped_at - rigid_since < kMinRigid && rigid_since > 0) window = std::min(2 * window, duration);
        FlexibleState st(sys, cfg, si, traj.get(), rr.stopped_at);
        RosenbrockW integ(st, ros2_tableau());
        NetworkResume resume(2 * s.rigid_network_gap, s.rigid_network_settle, s.rigid_network_min_particles, bodies);
        resume(st.t, st.x, st.contacts);  // the graph at the hand-over: its changes count from here
        const double t_min = rr.stopped_at + window;
        rep.append(run_flexible(st, integ, duration, [&](const FlexibleState& f) {
          const bool rigid = resume(f.t, f.x, f.contacts);  // at every step, so that every graph change is seen
          return f.t >= t_min && rigid;
        }));
        rep.rigid_flexible_time += st.t - rr.stopped_at;
        t = rigid_since = st.t;
        continue;
      }
      if (rr.stopped_at - t < kMinRigid && t > 0) window = std::min(2 * window, duration);
      const double t_end = std::min(duration, rr.stopped_at + window);
      FlexibleState st(sys, cfg, si, traj.get(), rr.stopped_at);
      RosenbrockW integ(st, ros2_tableau());
      rep.append(run_flexible(st, integ, t_end));
      rep.rigid_flexible_time += t_end - rr.stopped_at;
      t = rigid_since = t_end;
    }
  } else {
    // Legs ending at the multiples of leg_duration (DemSettings::leg_duration): each a
    // fresh FlexibleState from sys, carrying only what EncounterCheckpoint holds.
    // Population B only: population A's flexible encounters here are below
    // rigid_network_min_particles and last seconds, so they run in one leg, as before.
    const double L = s.leg_duration > 0 && cfg.springs_enabled() ? s.leg_duration : duration;
    double t = 0, h = 0, last_yield = -1e300;
    bool first = true;
    if (s.resume_from) {
      const EncounterCheckpoint& c = *s.resume_from;
      if (c.rigid) fail(ErrorKind::Mismatch, "checkpoint: it is one of rigid networks, this encounter's is not");
      restore(sys, c, duration);
      t = c.t;
      h = c.h;
      last_yield = c.last_yield_t;
      rep = c.report;
    }
    bool first_frame = true;
    while (true) {
      // the leg ends at the next multiple of L (t itself may sit a rounding below one)
      const double t_end = std::min(duration, (std::floor(t / L * (1 + 1e-12)) + 1) * L);
      FlexibleState st(sys, cfg, s, traj.get(), t);
      st.set_last_yield_time(last_yield);
      st.prior_steps = first && !s.resume_from ? 0 : rep.steps;
      st.prior_rejected = first && !s.resume_from ? 0 : rep.rejected;
      st.encounter_duration = duration;
      const auto integ = make_flexible_integrator(s.integrator, st);
      const DemReport leg = run_flexible(st, *integ, t_end, {}, &h, first_frame);
      if (first && !s.resume_from) {
        rep = leg;
      } else {
        rep.append(leg);
      }
      first = first_frame = false;
      t = st.t;
      last_yield = st.last_yield_time();
      if (!(t < duration * (1 - 1e-14))) break;
      if (s.on_leg_end) s.on_leg_end(EncounterCheckpoint{t, h, last_yield, sys.x, sys.bonds, rep, std::nullopt});
    }
  }
  if (traj) traj->close();
  rep.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  return rep;
}

void DemReport::append(const DemReport& later) {
  simulated_time = later.simulated_time;
  steps += later.steps;
  rejected += later.rejected;
  contacts_formed += later.contacts_formed;
  contacts_broken += later.contacts_broken;
  yields += later.yields;
  min_gap_seen = std::min(min_gap_seen, later.min_gap_seen);
  far_field_builds += later.far_field_builds;
  far_field_rotations += later.far_field_rotations;
  iterative_solves += later.iterative_solves;
  iterative_fallbacks += later.iterative_fallbacks;
  for (size_t i = 0; i < limited_by.size(); ++i) limited_by[i] += later.limited_by[i];
  for (size_t i = 0; i < rejected_by.size(); ++i) rejected_by[i] += later.rejected_by[i];
  steps_in_run_in += later.steps_in_run_in;
  steps_after_yield += later.steps_after_yield;
  if (later.rigid_used) {
    rigid_used = true;
    rigid_max_load_ratio = std::max(rigid_max_load_ratio, later.rigid_max_load_ratio);
    rigid_body_builds += later.rigid_body_builds;
    rigid_handovers += later.rigid_handovers;
    rigid_reshapes += later.rigid_reshapes;
    if (!later.rigid_handover_reason.empty()) rigid_handover_reason = later.rigid_handover_reason;
  }
}

EncounterResult resolve_stokesian(EncounterSystem sys, const Event& ev, const RunConfig& cfg, const DemSettings& s,
                                  double duration_override) {
  const double duration = duration_override >= 0 ? duration_override : encounter_duration(ev, cfg.dem.n_rot);
  const DemReport rep = simulate(sys, duration, cfg, s);
  EncounterResult r =
      make_encounter_result(sys, ev, cfg, "stokesian", setting_name(s.integrator), rep.simulated_time, rep.steps);
  r.diagnostics = rep.to_json();
  r.diagnostics["duration"] = duration * ev.units.time;
  r.diagnostics["duration_unit"] = "s";
  return r;
}

}  // namespace shearagg::dem

namespace shearagg::dem {

EncounterResult simulate_single(const Population& pop, std::int64_t id, double duration, const RunConfig& cfg,
                                const DemSettings& s) {
  const Aggregate* agg = nullptr;
  for (const auto& a : pop.aggregates)
    if (a.id == id) agg = &a;
  if (!agg) fail(ErrorKind::Input, "aggregate id " + std::to_string(id) + " is not in the snapshot");
  EncounterSystem sys;
  sys.id_i = id;
  sys.n_i = agg->size();
  Vec3 c = Vec3::Zero();
  for (const auto& x : agg->x) c += x;
  c /= agg->size();
  for (const auto& x : agg->x) {
    sys.x.push_back(x - c);
    sys.origin.push_back(0);
  }
  sys.bonds = agg->bonds;
  const DemReport rep = simulate(sys, duration, cfg, s);
  // Alone in shear: no event (index -1, no partner, no snapshot or event digest); the
  // outcome says whether the aggregate stayed whole.
  Event ev;
  ev.event_index = -1;
  ev.id_i = id;
  ev.id_j = -1;
  ev.units = pop.units;
  EncounterResult r = make_encounter_result(sys, ev, cfg, "stokesian-single", setting_name(s.integrator),
                                            rep.simulated_time, rep.steps);
  r.outcome = r.aggregates.size() == 1 ? "miss" : "split";
  r.diagnostics = rep.to_json();
  r.viscosity = pop.viscosity;
  return r;
}

}  // namespace shearagg::dem
