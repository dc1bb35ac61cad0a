// The flexible (particle-resolved) encounter engine of docs/model.md section 5 (E16-E20):
// the state every flexible integrator advances, the integrator interface, and the loop
// that drives one over an encounter. Each integrator is its own class (the values of
// DemIntegrator, core/settings.hpp):
//   explicit_paper.hpp  ExplicitPaper "explicit-paper", explicit Euler with the E19 step
//                       (the yardstick of the published method);
//   rosenbrock_w.hpp    Implicit "implicit" (default), the Rosenbrock W-method ROS2, and
//                       ImplicitRos34pw2 "implicit-ros34pw2", the third-order W-method
//                       ROS34PW2 (in development: DemSettings only, not a configuration value).
// The rigid-cluster integrator (rigid_clusters.hpp) hands over to these.
// Internal units (core/units.hpp); gammadot = 1.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "contact/force_field.hpp"
#include "contact/params.hpp"
#include "dem/stokesian_dem.hpp"
#include "dem/trajectory.hpp"
#include "hydro/stokesian_system.hpp"

namespace shearagg::dem {

// Positions, contact graph (with spring states), hydrodynamics and counters of one
// encounter. An integrator proposes moves; accept() is the only way the state advances.
struct FlexibleState {
  FlexibleState(EncounterSystem& sys, const RunConfig& cfg, const DemSettings& s, TrajectoryWriter* traj, double t0);

  // Commits a move: positions x -> xn, rods turned by theta (population B), the contact
  // state updated (E12 hysteresis, spring yield), time advanced by dt; a runaway overlap
  // (gap below DemSettings::min_gap) or a non-finite position is a numerical failure.
  void accept(const std::vector<Vec3>& xn, const std::vector<Vec3>& theta, double dt);
  void write_frame();
  // Writes the failure dump (if requested), discards the trajectory, throws Error(Numerical).
  [[noreturn]] void numerical(const std::string& what);
  // Hands the final positions and contact graph back to the system; fills the report.
  void finish(double wall_seconds);

  EncounterSystem& sys;
  const RunConfig& cfg;
  DemSettings s;
  contact::ContactModel model;
  contact::ForceField ff;
  hydro::StokesianSystem hs;
  int n;
  std::vector<Vec3> x;
  contact::ContactSet contacts;
  double t = 0;
  double event_tol = 0;  // overshoot allowed past a contact switch (units of a)
  bool failed = false;
  DemReport rep;
  TrajectoryWriter* traj = nullptr;

  // Cost diagnostics (DemReport::steps_in_run_in, steps_after_yield): a step ending with
  // a pair not in contact closer than kRunInGap is part of a contact run-in; a step
  // starting less than kYieldWindow after a spring yield is part of its relaxation.
  static constexpr double kRunInGap = 0.05;     // units of a
  static constexpr double kYieldWindow = 0.05;  // 1/gammadot (~10 relaxation times of k_t)
  bool in_yield_relaxation() const { return t - last_yield_t_ < kYieldWindow; }
  bool in_run_in() const { return run_in_; }  // at the last accepted state
  // The time of the last spring yield: carried from one leg of an encounter to the next
  // (simulate(), stokesian_dem.hpp), since it sets the tolerance of the steps after it.
  double last_yield_time() const { return last_yield_t_; }
  void set_last_yield_time(double t_yield) { last_yield_t_ = t_yield; }
  // Steps (accepted, rejected) of the encounter's earlier legs: dem.max_steps bounds the
  // whole encounter, and the progress line counts from its start.
  std::int64_t prior_steps = 0, prior_rejected = 0;
  double encounter_duration = 0;  // for the progress line (0: the end of this run)

 private:
  double last_yield_t_ = -1e300;
  bool run_in_ = false;
};

class FlexibleIntegrator {
 public:
  explicit FlexibleIntegrator(FlexibleState& st) : st_(st) {}
  virtual ~FlexibleIntegrator() = default;
  FlexibleIntegrator(const FlexibleIntegrator&) = delete;
  FlexibleIntegrator& operator=(const FlexibleIntegrator&) = delete;

  virtual double first_step() const = 0;
  // One attempted step of size h, not past t_end (accepted through FlexibleState::accept,
  // or rejected); returns the step size to try next.
  virtual double attempt(double h, double t_end) = 0;

 protected:
  FlexibleState& st_;
};

// Implicit, ImplicitRos34pw2 or ExplicitPaper; Error(Usage) for Rigid, which is not a
// flexible integrator (simulate() drives it).
std::unique_ptr<FlexibleIntegrator> make_flexible_integrator(DemIntegrator integrator, FlexibleState& st);

// Advances st to t = duration with the integrator, or until `stop` (if given), asked
// after every accepted step, returns true; the report of the run. The first step tries
// *h (the integrator's first_step() if h is null or *h <= 0), and *h gets the step the
// integrator proposes after the last one (for a later leg of the same encounter).
// initial_frame: write a trajectory frame of the starting state (false when it is the
// last frame of an earlier leg).
DemReport run_flexible(FlexibleState& st, FlexibleIntegrator& integrator, double duration,
                       const std::function<bool(const FlexibleState&)>& stop = {}, double* h = nullptr,
                       bool initial_frame = true);

// Undisturbed flow u = gammadot y e_z, omega = gammadot/2 e_x (docs/model.md section 1),
// gammadot = 1, as a generalized velocity (6N).
Eigen::VectorXd undisturbed_velocity(const std::vector<Vec3>& x);

}  // namespace shearagg::dem
