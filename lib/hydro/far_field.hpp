// Far-field (FTS, Rotne-Prager level with Faxen terms) pair mobility of Durlofsky,
// Brady & Bossis, J. Fluid Mech. 180 (1987) appendix, and the near-field correction
// (exact two-sphere resistance minus its two-body far-field part). docs/model.md section 3.
//
// Mobility convention: (U - u_inf, Omega - Omega_inf, -E_inf) = M . (F, T, S) with F,
// T, S the force, torque and stresslet exerted by the particles ON THE FLUID
// (S = minus the particle stresslet of the bulk stress). The pair scalars are those of
// docs/model.md section 3 with d from the responding particle to the source particle.
#pragma once
#include <vector>

#include "hydro/params.hpp"
#include "hydro/resistance_functions.hpp"
#include "hydro/tensors.hpp"

namespace shearagg::hydro {

// Dimensional mobility scalars of a cross block (alpha != beta) at centre distance r.
BlockScalars mobility_pair_scalars(double r, double radius, double viscosity);
// Single-particle (self) mobility scalars.
BlockScalars mobility_self_scalars(double radius, double viscosity);

// Resistance scalars (Kim & Karrila normalisation) -> dimensional block scalars:
// which = 0 (self, "11" functions) or 1 (cross, "12" functions).
BlockScalars resistance_block_scalars(const PairScalars& s, int which, double radius, double viscosity);

// Two-body far-field resistance: the inverse of the 22 x 22 grand mobility of an
// isolated pair at s = r/a, expressed as the 22 resistance scalars (KK normalisation).
// This is exactly the two-body part of the inverted N-body far-field mobility, so
// exact - this is what is added in the near field (nothing counted twice).
PairScalars two_body_far_field_resistance(double s);

// Near-field ("lubrication", d-form) scalars exact(s) - two_body_far_field(s), KK
// normalisation, without cut-off or taper.
PairScalars lubrication_scalars(double s);

// The same from a table built at first use (what StokesianSystem uses): cubic Hermite
// interpolation in u = ln(s - 2) on a uniform grid (du = 0.02) for 1e-6 <= s - 2 <= 20,
// node slopes by central differences of lubrication_scalars; the direct function
// outside. Measured error at most 1e-7 of max(|value|, 1e-3), the level of round-off of
// the direct difference (test ResistanceFunctions.LubricationTableInterpolation).
PairScalars lubrication_scalars_tabulated(double s);

// Extract the 22 resistance scalars (KK normalisation, radius 1, viscosity mu) from a
// 22 x 22 grand resistance of a pair along +x in the per-particle [F, T, S] layout.
PairScalars extract_pair_scalars(const Eigen::Matrix<double, 22, 22>& R, double viscosity);

// Far-field grand mobility (11 n x 11 n) of equal spheres at positions y: self blocks
// and pair blocks (mobility_*_scalars, pair_block with d from i to j in block (i, j)).
// Layout: per particle [F, T, S] (stresslets_first = false) or [S (5 n); FT (6 n)], the
// order whose Cholesky factor gives the FT Schur complement directly.
Eigen::MatrixXd grand_mobility(const std::vector<Eigen::Vector3d>& y, double radius, double viscosity,
                               bool stresslets_first = false);

// Far-field mobility blocks between two sets of spheres (11 n0 x 11 n1, per-particle
// layout; block (k, l) with d from y0[k] to y1[l]): the off-diagonal block of the grand
// mobility of the union.
Eigen::MatrixXd cross_mobility(const std::vector<Eigen::Vector3d>& y0, const std::vector<Eigen::Vector3d>& y1,
                               double radius, double viscosity);

// Near-field blocks of one pair at centre offset r = x_b - x_a (E8, near field): the
// tabulated lubrication scalars at s = 2 + max(h, lubrication_cutoff) (frozen below the
// cut-off, docs/model.md section 3), times the C2 taper between lubrication_full_gap and
// lubrication_range, as resistance blocks in the per-particle [F, T, S] x [U, Omega, -E]
// layout: aa (a's self block), ab (a's row, b's column; the (b, a) block is ab^T), bb.
// The stresslet-strain part is left at zero unless p.stresslets. Returns false (blocks
// untouched) for a pair beyond lubrication_range.
bool near_field_blocks(const HydroParams& p, const Eigen::Vector3d& r, Block11* aa, Block11* ab, Block11* bb);

}  // namespace shearagg::hydro
