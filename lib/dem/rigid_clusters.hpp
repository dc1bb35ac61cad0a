// Population B with every bonded cluster moving as a rigid body (DemSettings::integrator
// = "rigid"). IN DEVELOPMENT, not a configuration value: accurate where the bonds are
// lightly loaded (a doublet's whole encounter within 2.6e-4 a of the yardstick, 20x
// fewer steps than the default), but on floppy clusters its quasi-static deformation
// departs from the flexible solution (phase drift ~0.006 a per 1/gammadot on a random
// 9-tree) and on a ballistic 50-cluster it still fails; docs/dem.md "Rigid clusters
// (in development)" has the measurements and the open questions.
//
// A population-B bond resists every relative motion of its two particles (JKR normal
// force, two tangential springs, a torsional spring; docs/model.md 4.2-4.3), so a cluster of
// bonded particles deforms only elastically, by load / stiffness, until a spring
// yields. Below yield the clusters are integrated as rigid bodies: poses (centroid,
// unit quaternion) advanced by the embedded Runge-Kutta pair of Dormand & Prince 5(4)
// with exact rigid kinematics, the hydrodynamics of hydro::RigidBodyHydro (far field
// exact at every evaluation), van der Waals between particles of different bodies.
// A pair of different bodies that reaches contact (h = 0, located like the flexible
// integrator's event location) bonds with unstrained springs and the two bodies merge.
//
// Yield monitor: after every accepted step the loads that the bonds carry (hydrodynamic
// loads of the rigid motion and every colloidal force) give the quasi-static elastic
// deformation K delta = f of each body (K the stiffness of its bonds: JKR normal
// stiffness and the spring Jacobian, E13-E15). If any spring would come within
// `rigid_yield_fraction` of its yield limit (xi_max, phi_max), or a pair that is not
// bonded would come into contact, the rigid description stops being valid: the
// encounter is handed over, at that state, to the flexible implicit integrator for a
// window of time (simulate() in stokesian_dem.cpp), after which the rigid description
// resumes from the new state (its bonds, possibly restructured, define the bodies).
//
// Population A (no springs; docs/dem.md "Rigid networks of population A"; part of the
// default implicit integrator, DemSettings::rigid_networks): a JKR contact carries only a
// normal force, so a cluster cannot resist rolling or sliding but the lengths of its
// bonds are held. A cluster whose framework of centres has no floppy mode
// (floppy_modes() = 0) moves as a rigid network of centres with every sphere spinning
// freely (hydro::RigidBodyHydro with free spins). A floppy cluster is split into its
// rigid core (peeled of particles with fewer than three bonds) and the peeled particles,
// bodies of their own held to the rest by their bonds as length constraints (Lagrange
// multipliers: the bond forces). The rigid description is refused at the start (the
// flexible integrator takes over) when no such split exists, the largest body has fewer
// than DemSettings::rigid_network_min_particles particles or an unbonded pair of
// different bodies is within DemSettings::rigid_network_gap; it ends when such a pair
// comes within that gap or when a bond's tension under the loads of the rigid motion
// approaches the JKR pull-off force.
#pragma once
#include <string>
#include <vector>

#include "contact/force_field.hpp"

#include "core/config.hpp"
#include "dem/encounter_system.hpp"
#include "dem/stokesian_dem.hpp"
#include "dem/trajectory.hpp"

namespace shearagg::dem {

struct RigidRun {
  DemReport report;
  double stopped_at = -1;  // internal time of the hand-over to the flexible integrator; -1: none
  std::string reason;      // why it was handed over
  // Population A: the bodies of the last valid rigid description (particle indices),
  // the hint for the next one (NetworkResume, simulate_rigid).
  std::vector<std::vector<int>> bodies;
  // Stopped at RigidLeg::end (no hand-over): the run continues there from sys with a fresh
  // engine, first step h_next (the controller's step from before the clip to the leg end).
  bool leg_end = false;
  double h_next = 0;
};

// Population A's legs (docs/dem.md "Legs and checkpoints"): a rigid run may stop at the leg
// end `end` (> 0; <= 0: none) with sys holding the rigid poses (no quasi-static
// deformation added); the next run starts from there with first step h0 (<= 0: the
// engine's own first step) and writes no first trajectory frame unless initial_frame.
struct RigidLeg {
  double end = -1;
  double h0 = 0;
  bool initial_frame = true;
};

// Floppy modes of the framework of centres of `group` (indices into x) joined by the
// contacts of cs between them: 3P minus its rigid motions (6, or 5 for centres on a line)
// minus the rank of its rigidity matrix. 0: every motion that keeps the bond lengths is
// rigid (population A's clusters are then rigid networks, docs/dem.md).
int floppy_modes(const std::vector<Vec3>& x, const std::vector<int>& group, const contact::ContactSet& cs);

// Population A: whether the rigid description may take over again from the flexible
// integrator at time t and state (positions x, contacts cs): the largest cluster has at
// least min_particles particles, every cluster is rigid (floppy_modes = 0), the contact
// graph has not changed for `settle` (1/gammadot), and no pair of different clusters is
// within `gap` (units of a). The rigidity is recomputed only when the graph changes.
class NetworkResume {
 public:
  // hint: the bodies of the last rigid description (RigidRun::bodies), used where a
  // cluster has no rigid core but is made of them.
  NetworkResume(double gap, double settle, int min_particles, std::vector<std::vector<int>> hint = {})
      : gap_(gap), settle_(settle), min_particles_(min_particles), hint_(std::move(hint)) {}
  bool operator()(double t, const std::vector<Vec3>& x, const contact::ContactSet& cs);

 private:
  double gap_, settle_, changed_at_ = -1e300;
  int min_particles_;
  std::vector<std::vector<int>> hint_;
  bool checked_ = false, rigid_ = false;
  std::vector<std::pair<int, int>> graph_;  // the contact pairs at the last rigidity check
  std::vector<int> body_of_;
};

// Simulates from internal time t0 to `duration`, to the hand-over or to leg.end; updates sys
// (positions, bonds with spring states) in place. A population without springs
// (A) runs as rigid networks (docs/dem.md "Rigid networks of population A").
// hint: population A, the bodies of the last rigid description (RigidRun::bodies).
RigidRun simulate_rigid(EncounterSystem& sys, double t0, double duration, const RunConfig& cfg, const DemSettings& s,
                        TrajectoryWriter* traj, const std::vector<std::vector<int>>& hint = {},
                        const RigidLeg& leg = {});

}  // namespace shearagg::dem
