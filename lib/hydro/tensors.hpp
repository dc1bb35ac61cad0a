// Tensor forms of the pair blocks of Stokesian dynamics (docs/model.md section 3) and the
// one 5-component basis of symmetric traceless tensors used everywhere in the module.
//
// Basis: orthonormal with respect to A:B (so S:E = c(S).c(E) and every block of the
// grand matrices stays symmetric), the basis of the reference Lamb file:
//   c(S) = ( (sqrt3+1)/2 Sxx + (sqrt3-1)/2 Syy,  sqrt2 Sxy,
//            (sqrt3-1)/2 Sxx + (sqrt3+1)/2 Syy,  sqrt2 Sxz,  sqrt2 Syz ).
// Projecting a 3rd/4th-order tensor on this basis projects it onto symmetric traceless
// tensors (the pitfall of docs/model.md section 3).
//
// Block layout of one particle pair (alpha, beta), 11 x 11: rows [F(3), T(3), S(5)],
// columns [U(3), Omega(3), E(5)] (resistance) or the transposed roles (mobility),
//   [[A, Bt, Gt], [B, C, Ht], [G, H, M]]
// with the tensor forms of Kim & Karrila (1991) section 11.3 / Jeffrey & Onishi (1984):
//   A_ij = xa d_i d_j + ya (delta_ij - d_i d_j),     C likewise,
//   B_ij = yb eps_ijk d_k,
//   G_ijk = xg (d_i d_j - delta_ij/3) d_k + yg (d_i delta_jk + d_j delta_ik - 2 d_i d_j d_k),
//   H_ijk = yh (eps_ikl d_l d_j + eps_jkl d_l d_i),
//   M_ijkl = xm d0 + ym d1 + zm d2 (KK 11.3 d^(0), d^(1), d^(2)),
// d the unit vector from alpha to beta (for a self block alpha = beta: from alpha to
// its partner). Upper-right blocks: self block Bt = B^T, Gt = G^T, Ht = H^T; cross
// block (alpha != beta) the transpose of the (beta, alpha) lower blocks, i.e. with
// d -> -d: Bt = -B^T, Gt = -G^T, Ht = H^T.
#pragma once
#include <Eigen/Dense>

namespace shearagg::hydro {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Block11 = Eigen::Matrix<double, 11, 11>;

// Row p = basis tensor e_p flattened as (3 i + j).
const Eigen::Matrix<double, 5, 9>& stresslet_basis();
Vec5 to_basis(const Eigen::Matrix3d& S);    // c_p = e_p : S  (S symmetric traceless)
Eigen::Matrix3d from_basis(const Vec5& c);  // S = sum_p c_p e_p

// The 11 dimensional scalars of one block (already multiplied by 6 pi mu a etc.).
struct BlockScalars {
  double xa = 0, ya = 0, yb = 0, xc = 0, yc = 0, xg = 0, yg = 0, yh = 0, xm = 0, ym = 0, zm = 0;
};

// with_M = false leaves the stresslet-strain block M at zero (not needed for forces,
// torques and R_FE : E; it is most of the cost).
Block11 pair_block(const BlockScalars& c, const Eigen::Vector3d& d, bool self_block, bool with_M = true);

}  // namespace shearagg::hydro
