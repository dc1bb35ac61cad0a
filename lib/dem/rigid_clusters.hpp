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
#pragma once
#include <string>

#include "core/config.hpp"
#include "dem/encounter_system.hpp"
#include "dem/stokesian_dem.hpp"
#include "dem/trajectory.hpp"

namespace shearagg::dem {

struct RigidRun {
  DemReport report;
  double stopped_at = -1;  // internal time of the hand-over to the flexible integrator; -1: none
  std::string reason;      // why it was handed over
};

// Simulates from internal time t0 to `duration` or to the hand-over; updates sys
// (positions, bonds with spring states) in place. Error(Usage) for a population
// without springs.
RigidRun simulate_rigid(EncounterSystem& sys, double t0, double duration, const RunConfig& cfg, const DemSettings& s,
                        TrajectoryWriter* traj);

}  // namespace shearagg::dem
