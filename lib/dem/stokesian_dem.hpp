// The Stokesian-dynamics DEM of one encounter (docs/model.md section 5, E16-E20).
//
// Overdamped motion (E16-E18): for every particle F^H + F^coll = 0 and T^H + T^coll = 0;
// with E8 the generalized velocity V = [U; Omega] (6N) solves
//     R_FU (V - V_inf(X)) = F_c(X) + R_FE : E_inf,
// R from lib/hydro (far-field grand mobility inverted + lubrication), F_c (forces and
// torques) from lib/contact (vdW, JKR with hysteresis, population-B springs).
//
// The integrators (DemIntegrator), each its own class (flexible.hpp): "explicit-paper" (E19, the
// published yardstick, explicit_paper.hpp) and "implicit" (default, the Rosenbrock
// W-method ROS2, rosenbrock_w.hpp); event location in event_location.hpp, the failure
// dump in failure_dump.hpp, trajectories in trajectory.hpp. This header is the entry
// point: settings, report, E20 duration, simulate().
// Internal units (core/units.hpp); gammadot = 1.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "dem/encounter_system.hpp"
#include "hydro/params.hpp"

namespace shearagg::dem {

struct EncounterCheckpoint;

struct DemSettings {
  // Made only from a run configuration (the schema holds every configurable default):
  // these four come from it; the caller may override any field afterwards.
  static DemSettings from_config(const RunConfig& cfg);
  // dem.integrator, or one of the development values ImplicitRos34pw2 and Rigid (not
  // configuration values yet: core/settings.hpp, rosenbrock_w.hpp, rigid_clusters.hpp and
  // docs/dem.md "Third-order W-method", "Rigid clusters (in development)")
  DemIntegrator integrator = DemIntegrator::Implicit;
  double dt_base = 0;          // dem.dt_base: E19 base step dt_b (internal)
  double tol = 0;              // dem.abs_tol: local error tolerance, units of a (rad for rotations)
  std::int64_t max_steps = 0;  // dem.max_steps
  // Fixed method constants (not configuration values; docs/dem.md "The implicit integrator").
  double gap_rtol = 0.1;           // relative tolerance on the normal gap of close pairs
  double approach_fraction = 0.3;  // a pair not in contact closes at most this fraction of its gap per step
  double event_tol = 0.0;          // overshoot allowed past a switch gap (units of a); 0 -> 0.1 z0
  double dt_max = 0.25;            // largest implicit step (1/gammadot)
  double dt_min = 1e-13;           // step-size floor: below it the run stops (numerical failure)
  double min_gap = -0.02;          // sanity bound on the gap of any pair (units of a): runaway overlap
  // Implicit integrator (docs/dem.md "Restructuring events"): the local error tolerance
  // is multiplied by yield_tol_factor within 0.05/gammadot after a spring yield, and by
  // run_in_tol_factor while a pair not in contact is closer than 0.05 a (a contact
  // run-in): both are contracting transients whose errors decay with them. 1 and 1
  // restore the uniform tolerance.
  double yield_tol_factor = 10.0;
  double run_in_tol_factor = 10.0;
  // Far field at the stage points of an implicit step (development, not a configuration
  // value; docs/dem.md "The far field at the stage points"): false, the reuse rule applied
  // again at each stage point (KeepOrTurn, which can turn or rebuild between two stages);
  // true, the rotation chosen at the step's start followed by the best-fit rotation to the
  // stage point (FarFieldUpdate::Follow): no rejections from the reuse rule, but at f 0.01
  // outside the default's band on whole B encounters.
  bool stage_far_field_follow = false;
  // Embedded solution of the default ROS2 step (development switch, not a configuration
  // value; docs/dem.md "The embedded solution on spring modes"): true (default),
  // y + h k1 - gamma h^2 A^-1 sym(J_springs) k1, free of the lag gamma h^2 lambda v of the
  // linearly implicit stage on spring modes of moderate rate lambda (1.7-1.9x fewer steps
  // on population-B aggregates); false, the linearly implicit Euler step y + h k1 (before
  // 2026-12-21). Population A (no springs) is the same either way.
  bool spring_lag_correction = true;
  // Mobility solves at the stage points by preconditioned conjugate gradients for
  // encounters of at least this many particles (hydro::HydroParams::iterative_min_particles;
  // not a configuration value: a method constant, measured in docs/hydro.md "Iterative
  // mobility solves"); 0 = always factor.
  int iterative_min_particles = hydro::HydroParams{}.iterative_min_particles;  // 80
  // DemIntegrator::Rigid: a body takes the shape of its quasi-static deformation
  // when that exceeds this somewhere (units of a; docs/dem.md "Rigid clusters").
  double rigid_reshape_tol = 0.005;
  // Population A with the implicit integrator (and DemIntegrator::Rigid): rigid frameworks
  // of centres move as rigid networks with free spins where that holds, the implicit
  // integrator takes the rest (rigid_clusters.hpp; docs/dem.md "Rigid networks of
  // population A"). A method constant, measured against the yardstick; false restores
  // the flexible integrator throughout (before 2026-12-21).
  bool rigid_networks = true;
  // Rigid networks: a pair of different bodies closer than this
  // (units of a) hands over to the flexible integrator (docs/dem.md "A rigid network with
  // free spins").
  double rigid_network_gap = 0.1;
  // ... and the rigid description resumes no sooner than this after the last change of
  // the contact graph (1/gammadot), so that new bonds have relaxed.
  double rigid_network_settle = 1.0;
  // ... and only while the largest cluster has at least this many particles (smaller
  // encounters cost seconds with the flexible integrator).
  int rigid_network_min_particles = 16;
  // Output and diagnostics (set by the caller, e.g. dem-encounter's options).
  bool quiet = true;
  double progress_seconds = 2.0;  // stderr progress interval (wall time)
  std::string trajectory_path;    // .xyz or .xdmf/.h5 (dem/trajectory.hpp) if not empty
  int trajectory_stride = 100;    // steps between frames
  std::string failure_dump_path;  // JSON dump of the last state on numerical failure
  // Legs (docs/dem.md "Legs and checkpoints"): every population-B encounter (the flexible
  // integrators) runs in legs that end at the multiples of leg_duration (1/gammadot), each
  // from the state the last one ended in: positions, the contact graph with its spring
  // states, the time, the step size the integrator proposed and the time of the last
  // spring yield, with the hydrodynamics made afresh. Population A's rigid networks end a
  // leg at the multiples of rigid_leg_duration reached while rigid (their flexible windows
  // are not cut), the state including the hand-over loop's (RigidNetworkState); their
  // legs are longer because each restart inverts the bodies' far fields again (~0.3 s at
  // 189 particles; docs/dem.md "Legs and checkpoints"). A's flexible encounters below
  // rigid_network_min_particles run in one piece. That state is all there is between two
  // legs, so an encounter stopped after a leg and resumed from it (resume_from) ends bit
  // for bit as the uninterrupted one. Method constants, not configuration values; 0: one leg.
  double leg_duration = 10.0;
  double rigid_leg_duration = 20.0;
  // Called after every leg but the last with the state the next leg starts from (the
  // caller writes it: dem-encounter --checkpoint).
  std::function<void(const EncounterCheckpoint&)> on_leg_end;
  // The state to continue from instead of the placed pair (a checkpoint of this encounter).
  const EncounterCheckpoint* resume_from = nullptr;

 private:
  DemSettings() = default;
};

// Why an attempted step was rejected (DemReport::rejected_by).
enum class RejectCause { Translation = 0, Rotation = 1, Gap = 2, StageOverlap = 3, ContactEvent = 4 };

struct DemReport {
  double simulated_time = 0;  // internal
  std::int64_t steps = 0, rejected = 0;
  int contacts_formed = 0, contacts_broken = 0, yields = 0;
  double min_gap_seen = 1e300;
  long far_field_builds = 0, far_field_rotations = 0;
  // Stage-point mobility solves by conjugate gradients (DemSettings::iterative_min_particles):
  // converged, and fallen back to a fresh factorization.
  long iterative_solves = 0, iterative_fallbacks = 0;
  // Implicit integrator: which error component limited accepted steps (translation,
  // rotation, gap) and why steps were rejected (same three, stage overlap, contact event).
  std::array<std::int64_t, 3> limited_by{};
  std::array<std::int64_t, 5> rejected_by{};
  // Where the accepted steps went (flexible integrators, flexible.hpp): steps ending with
  // a pair not in contact closer than 0.05 a (contact run-ins), steps within 0.05/gammadot
  // after a spring yield (its relaxation). The rest is the motion between such events.
  std::int64_t steps_in_run_in = 0, steps_after_yield = 0;
  double wall_seconds = 0;
  // DemIntegrator::Rigid (rigid_clusters.hpp): the largest spring load of the yield
  // monitor as a fraction of its yield limit, far-field inversions of rigid bodies, the
  // hand-overs to the flexible integrator, the simulated time spent flexible, and the
  // reason of the last hand-over.
  bool rigid_used = false;
  double rigid_max_load_ratio = 0;
  long rigid_body_builds = 0;
  int rigid_handovers = 0;
  long rigid_reshapes = 0;
  double rigid_flexible_time = 0;
  std::string rigid_handover_reason;
  // Adds the counts of a later part of the same encounter (after a hand-over).
  void append(const DemReport& later);
  nlohmann::json to_json() const;
};

// The state between two legs of an encounter (DemSettings::leg_duration), internal units.
// Population A's rigid networks also need the hand-over loop's state (simulate()).
struct RigidNetworkState {
  double window = 0;       // the next flexible window's minimum length (1/gammadot)
  double rigid_since = 0;  // start of the rigid part the leg ended in (1/gammadot)
  std::vector<std::vector<int>> bodies;  // the last valid rigid bodies (RigidRun::bodies)
};
struct EncounterCheckpoint {
  double t = 0;                   // simulated time at the end of the leg (1/gammadot)
  double h = 0;                   // the step size the integrator proposed next
  double last_yield_t = -1e300;   // time of the last spring yield (FlexibleState)
  std::vector<Vec3> x;            // particle centres (units of a)
  std::vector<Bond> bonds;        // the contact graph, global indices, with spring states
  DemReport report;               // the counts of the legs so far
  std::optional<RigidNetworkState> rigid;  // population A's rigid networks only
};

// Hydrodynamic parameters of the DEM (internal units) from the run configuration.
hydro::HydroParams dem_hydro_params(const RunConfig& cfg);
// The same with the method constants of the settings (iterative solves).
hydro::HydroParams dem_hydro_params(const RunConfig& cfg, const DemSettings& s);

// E20: gammadot t_s = (|z0_j| - (R_i + R_j)) / |y0_j| + 4 pi n_rot.
double encounter_duration(const Event& ev, double n_rot);

// Simulates `sys` for `duration` (internal time) in shear; updates positions and bonds
// (the contact graph, with spring states) in place. Throws Error(Numerical) on NaN/Inf,
// runaway overlap, step-size collapse or too many steps, after writing the failure dump.
DemReport simulate(EncounterSystem& sys, double duration, const RunConfig& cfg, const DemSettings& s);

// dem-encounter --model stokesian: simulate the placed pair to the E20 duration (or
// `duration` when >= 0, 1/gammadot), classify the outcome, fill the result.
EncounterResult resolve_stokesian(EncounterSystem sys, const Event& ev, const RunConfig& cfg, const DemSettings& s,
                                  double duration = -1);

}  // namespace shearagg::dem

namespace shearagg::dem {
// Single-aggregate mode (debugging restructuring and rotation): aggregate `id` of the
// snapshot alone in shear for `duration` (1/gammadot), centre of mass at the origin.
// Outcome "miss" if it stays one aggregate, "split" otherwise; event_index = -1.
EncounterResult simulate_single(const Population& pop, std::int64_t id, double duration, const RunConfig& cfg,
                                const DemSettings& s);
}  // namespace shearagg::dem
