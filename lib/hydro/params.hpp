// Parameters of the Stokesian dynamics module (docs/model.md section 3). Internal units
// (lib/core/units.hpp): length a, time 1/gammadot, force 6 pi mu a^2 gammadot, so that
// by default radius = 1 and viscosity = 1/(6 pi).
// lib/hydro does not read the run configuration: the DEM fills these from it
// (dem::dem_hydro_params). The defaults below serve the hydro tests and stokes-probe;
// those the configuration also has are its schema defaults at a = 500 nm
// (DemHydroParams.TheHydroModulesOwnDefaultsAreTheSchemasAtTheReferenceRadius checks it).
#pragma once
#include <cmath>

namespace shearagg::hydro {

struct HydroParams {
  // Particle radius a (internal length unit). Default 1.
  double radius = 1.0;
  // Fluid viscosity mu (internal units). Default 1/(6 pi), i.e. 6 pi mu a = 1.
  double viscosity = 1.0 / (6.0 * M_PI);
  // Lubrication cut-off gap delta, in units of a (docs/model.md section 3: 0.1 nm / 500 nm).
  // A pair with gap h < delta (including contacts, h < 0) uses the near-field
  // correction evaluated at h = delta.
  double lubrication_cutoff = 2e-4;
  // Gap (units of a) up to which the full near-field correction is applied [choice]:
  // up to s = r/a = 4 a pair gets exactly its two-sphere resistance.
  double lubrication_full_gap = 2.0;
  // Lubrication range: gap (units of a) beyond which the near-field correction is
  // dropped [choice]. Between lubrication_full_gap and this gap the correction is
  // multiplied by a C2 taper 1 - (10 x^3 - 15 x^4 + 6 x^5), so it goes continuously
  // (with two continuous derivatives) to zero. At gap 3a (s = 5) every near-field
  // scalar is below 6.7e-4 in Kim & Karrila units (isolated sphere: 1), docs/hydro.md.
  double lubrication_range = 3.0;
  // Smallest admissible gap (units of a): set_positions throws Error(Numerical) for
  // pairs closer than this (JKR contacts overlap by at most ~0.004 a).
  double min_gap = -0.05;
  // Reuse [choice]: the far-field part (inverted grand mobility) is rebuilt only when
  // some pair separation vector r_ij has changed, since the last rebuild, by more than
  // refresh_fraction * |r_ij|. 0 = rebuild at every set_positions (exact SD).
  // Lubrication is always current.
  double refresh_fraction = 0.0;
  // Mobility solves (solve_free) of a system of at least iterative_min_particles
  // spheres by conjugate gradients, preconditioned with the Cholesky factor of the last
  // configuration that was factored, turned by the best-fit rotation since [choice]:
  // converged when the preconditioned residual is below iterative_rtol times the
  // solution, else factored afresh after iterative_max_iterations. An iteration (one
  // dense product, two triangular solves) costs O(N^2) against the factorization's
  // O(N^3); measured 6-7 iterations per solve in the DEM, a loss at N ~ 50 and 1.13-1.19x
  // per encounter at N ~ 100-140 (docs/hydro.md "Iterative mobility solves"). 0 = never.
  int iterative_min_particles = 80;
  int iterative_max_iterations = 8;
  double iterative_rtol = 1e-10;
  // Stresslets [choice of the caller]: false skips the stresslet-strain near-field
  // blocks (R_SE) and the stresslet output of the solvers (Motion::stresslet is then
  // empty and stresslets() is an error). The DEM needs only velocities; this makes the
  // near-field assembly ~3x cheaper. Forces, torques and R_FE : E are unchanged.
  bool stresslets = true;

  // The run configuration's rule for hydrodynamics.lubrication_range (config schema,
  // docs/hydro.md): the correction is applied in full up to 2/3 of the range, at most
  // 2a, and tapered to zero beyond. `range` in units of a.
  void set_lubrication_range(double range) {
    lubrication_range = range;
    lubrication_full_gap = std::fmin(2.0, 2.0 * range / 3.0);
  }
};

}  // namespace shearagg::hydro
