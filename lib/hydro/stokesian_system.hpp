// Stokesian dynamics of N equal spheres in the simple shear u_inf = gammadot y e_z
// (docs/model.md section 3, E8; section 5, E16-E18). FTS level: grand resistance =
// inverse of the far-field grand mobility (Durlofsky, Brady & Bossis 1987) plus, for
// every pair inside the lubrication range, the exact two-sphere resistance minus its
// two-body far-field part (Jeffrey & Onishi 1984; Jeffrey 1992), frozen at h = delta.
//
// Conventions (all vectors in internal units of HydroParams):
//   * generalized velocities/forces, 6N: [U_0(3), Omega_0(3), U_1(3), Omega_1(3), ...];
//   * stresslets, 5N: [c(S_0)(5), c(S_1)(5), ...] in the orthonormal basis of
//     tensors.hpp (c = ((sqrt3+1)/2 Sxx + (sqrt3-1)/2 Syy, sqrt2 Sxy,
//     (sqrt3-1)/2 Sxx + (sqrt3+1)/2 Syy, sqrt2 Sxz, sqrt2 Syz)); S is the particle
//     stresslet of the bulk stress (isolated sphere: S = (20/3) pi mu a^3 E_inf);
//   * E8: [F^H; T^H] = -R_FU . [U - u_inf(x); Omega - omega_inf] + R_FE : E_inf,
//     R_FE : E_inf returned as a 6N vector for the given shear rate (u_inf = gdot y e_z,
//     omega_inf = gdot/2 e_x, E_yz = E_zy = gdot/2);
//   * S = -R_SU . [U - u_inf; Omega - omega_inf] + R_SE : E_inf.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <vector>

#include "hydro/params.hpp"
#include "hydro/tensors.hpp"

namespace shearagg::hydro {

// Result of a mobility solve. Velocities are absolute (lab frame, undisturbed flow
// included); stresslets as 5-vectors per particle (see above).
struct Motion {
  Eigen::VectorXd U_Omega;    // 6N
  Eigen::VectorXd stresslet;  // 5N
};

struct RigidMotion {
  // Per group: translational velocity of the group's reference point (the centroid of
  // its particle centres = centre of mass of equal spheres) and angular velocity.
  std::vector<Eigen::Vector3d> velocity, angular_velocity;
  std::vector<Eigen::Vector3d> centroid;
  Motion particles;  // every particle's velocity, angular velocity and stresslet
};

// Statistics of the reuse strategy.
struct ReuseStats {
  long far_field_builds = 0;     // full far-field assemblies + inversions
  long far_field_reuses = 0;     // set_positions calls that kept the far field
  long far_field_rotations = 0;  // reuses that turned it by the best-fit rotation
  double last_max_change = 0;    // max_ij |r_ij - Q r_ij(ref)| / |r_ij(ref)| at the last call
  // Mobility solves by preconditioned conjugate gradients (HydroParams::iterative_*):
  // converged ones, their iterations, and those that fell back to a fresh factorization.
  long iterative_solves = 0, iterative_iterations = 0, iterative_fallbacks = 0;
};

class StokesianSystem {
 public:
  explicit StokesianSystem(HydroParams params = {});

  const HydroParams& params() const { return p_; }

  // Sets the configuration. Throws Error(Input) for an empty set, Error(Numerical)
  // for non-finite coordinates or a pair with gap < params.min_gap (units of a).
  // Rebuilds the far field unless the reuse criterion allows keeping it: with Q the
  // rotation that best maps the reference configuration onto the new one (Kabsch, about
  // the centroids), every pair vector must satisfy |r_ij - Q r_ij(ref)| <=
  // refresh_fraction |r_ij(ref)|. The kept far field is turned: the far-field grand
  // mobility of a rigidly moved configuration is exactly the rotated one (M(Qx + t) =
  // Q M(x) Q^T per particle, vectors by Q and stresslets by its 5 x 5 representation),
  // so a tumbling aggregate keeps its far field for as long as it stays rigid to within
  // the fraction. The policy `update`:
  //   KeepOrTurn     the rotation in use is kept while the criterion holds for it, and
  //                  replaced by the best fit when not (the far field in use jumps at
  //                  every such turn: the default integrator's rule);
  //   Turn           turned by the best fit at every call, so that between rebuilds the
  //                  far field in use is a smooth function of the positions;
  //   TurnNoRebuild  as Turn, but a valid far field is never rebuilt: for the stage
  //                  points of one implicit step, whose right-hand side must be one
  //                  smooth function (a rebuild or a turn between two stages is a jump
  //                  that the error estimate takes for error; docs/dem.md "Smooth
  //                  far-field reuse"); the next call that may rebuild applies the
  //                  criterion again.
  //   Follow         the rotation chosen by the last call that was not Follow, composed
  //                  with the best-fit rotation from that call's positions to these;
  //                  never rebuilds. For the stage points of one step after a KeepOrTurn
  //                  (or Turn) call at its start: the far field in use is then a smooth
  //                  function of the positions within the step, equal to the start's at
  //                  the start, and it jumps only between steps (docs/hydro.md "Reuse
  //                  strategy").
  enum class FarFieldUpdate { KeepOrTurn, Turn, TurnNoRebuild, Follow };
  void set_positions(const std::vector<Eigen::Vector3d>& x, FarFieldUpdate update = FarFieldUpdate::KeepOrTurn);
  // Forces a far-field rebuild at the next set_positions (or now if positions set).
  void invalidate_far_field();

  // Two aggregates, exact coupling (docs/hydro.md "Two aggregates"): group_of[k] in {0, 1}
  // for every particle (empty: one configuration, the reuse rule above for all pairs).
  // With groups, only the far field of the larger group is reused (turned with its own
  // best-fit rotation while it stays rigid to within refresh_fraction); its coupling to
  // the smaller group and the smaller group itself are exact at every set_positions,
  // by the Schur complement S = M_11 - M_10 M_00^-1 M_01 (block inversion, exact):
  // relative motion of the two aggregates costs no rebuild and carries no reuse error.
  // Used when the smaller group has at most max_coupled_particles (its cost per call
  // grows as (11 N_1)^3); larger pairs fall back to the single-configuration rule.
  // Needs HydroParams::stresslets = false (Error(Internal) otherwise).
  void set_groups(const std::vector<int>& group_of);
  static constexpr int max_coupled_particles = 24;
  // Whether the two groups are coupled exactly now (set_groups with a smaller group of at
  // most max_coupled_particles; otherwise the single-configuration rule is in use).
  bool groups_coupled() const { return grouped_active() && static_cast<int>(group_of_.size()) == n_; }

  int size() const { return n_; }
  const std::vector<Eigen::Vector3d>& positions() const { return x_; }

  // Dense 6N x 6N R_FU (symmetric positive definite). The matrix and its Cholesky
  // factor are each made at the first call that needs them: a caller that only uses the
  // matrix (the implicit DEM at the start of a step) does not pay for the factor, and one
  // that only solves (the DEM at a stage point, the explicit integrators) does not pay
  // for the matrix: the factor is assembled straight into its own storage, lower
  // triangle only (docs/hydro.md "Cost per step").
  const Eigen::MatrixXd& R_FU() const {
    if (!rfu_valid_) assemble_R_FU();
    return R_FU_;
  }
  // The 6N vector R_FE : E_inf for shear rate gammadot.
  Eigen::VectorXd R_FE_E(double gammadot) const;
  // Undisturbed flow at every particle: [u_inf(x_a), omega_inf] (6N).
  Eigen::VectorXd undisturbed(double gammadot) const;

  // General linear flows u_inf(x) = G x (G = velocity gradient, G_ij = du_i/dx_j; the
  // shear of docs/model.md is G(2,1) = gammadot). E_inf = sym(G) must be traceless.
  static Eigen::Matrix3d shear_gradient(double gammadot);
  Eigen::VectorXd R_FE_E(const Eigen::Matrix3d& G) const;
  Eigen::VectorXd undisturbed(const Eigen::Matrix3d& G) const;
  Motion solve_free(const Eigen::VectorXd& F_T, const Eigen::Matrix3d& G) const;
  RigidMotion solve_rigid(const std::vector<std::vector<int>>& groups, const Eigen::VectorXd& F_T,
                          const Eigen::Matrix3d& G) const;
  Eigen::VectorXd stresslets(const Eigen::VectorXd& U_Omega, const Eigen::Matrix3d& G) const;

  // Overdamped balance E18 for the given colloidal forces/torques (6N, the forces
  // acting on the particles besides the hydrodynamic ones): returns absolute
  // velocities and the stresslets.
  Motion solve_free(const Eigen::VectorXd& F_T, double gammadot) const;
  // Rigid groups (each a list of particle indices moving as one body; particles in no
  // group move freely; a particle may belong to one group only). F_T as above; each
  // group's total force and torque about its centroid balance the hydrodynamics.
  RigidMotion solve_rigid(const std::vector<std::vector<int>>& groups, const Eigen::VectorXd& F_T,
                          double gammadot) const;

  // Stresslets for given velocities (6N, absolute) at shear rate gammadot.
  Eigen::VectorXd stresslets(const Eigen::VectorXd& U_Omega, double gammadot) const;

  // Solves R_FU x = b with the cached Cholesky factor of R_FU.
  Eigen::VectorXd solve_resistance(const Eigen::VectorXd& b) const;
  // Solves (R_FU / dt - J) x = b (linearly-implicit integrators). Uses Cholesky when
  // the matrix is positive definite (J symmetric negative semi-definite), else LU.
  Eigen::VectorXd solve_shifted(const Eigen::MatrixXd& J, double dt, const Eigen::VectorXd& b) const;

  const ReuseStats& reuse_stats() const { return stats_; }
  // Number of pairs with a near-field correction at the current configuration.
  int lubrication_pairs() const { return static_cast<int>(lub_.size()); }

 private:
  struct LubPair {
    int a, b;
    Block11 aa, ab, bb;  // resistance blocks in the per-particle [F,T,S] x [U,Omega,-E] layout
  };
  void validate(const std::vector<Eigen::Vector3d>& x) const;
  enum class FarFieldAction { Keep, Rotate, Rebuild };
  // Keep (the rotation in use), Rotate (to the best fit, *Q) or Rebuild, for the far
  // field of the reference positions `ref` (valid: built), by the policy `update`.
  // Follow composes the best fit from `anchor` (the positions of the last call that was
  // not Follow) with Q_anchor (the rotation chosen there).
  FarFieldAction reuse_action(const std::vector<Eigen::Vector3d>& ref, const std::vector<Eigen::Vector3d>& x,
                              bool valid, const Eigen::Matrix3d& Q_in_use, FarFieldUpdate update,
                              const std::vector<Eigen::Vector3d>& anchor, const Eigen::Matrix3d& Q_anchor,
                              Eigen::Matrix3d* Q);
  void rotate_far_field(const Eigen::Matrix3d& Q);
  void build_far_field();
  // R = L^-T L^-1 (full symmetric) for a lower-triangular L; W: scratch for L^-1.
  static void inverse_gram(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::MatrixXd& W, Eigen::MatrixXd& R);
  void build_lubrication();
  void invalidate_R_FU();                                 // the configuration changed: matrix and factor are stale
  void assemble_R_FU() const;                             // R_FU_ = R_FU^inf + near field (full matrix)
  Eigen::VectorXd e_inf(const Eigen::Matrix3d& G) const;  // 5N vector of E_inf in the basis
  // Solves the far-field grand mobility: returns M^{-1} [eps(5N); du(6N)] in the same
  // ordering (stresslet part first).
  Eigen::VectorXd far_field_resistance_apply(const Eigen::VectorXd& eps5, const Eigen::VectorXd& du6) const;
  Eigen::VectorXd stresslets_from_relative(const Eigen::VectorXd& dU, const Eigen::Matrix3d& G) const;

  // Two groups (set_groups).
  bool grouped_active() const { return !group_of_.empty() && !g1_.empty(); }
  void set_positions_grouped(const std::vector<Eigen::Vector3d>& x, FarFieldUpdate update);
  Eigen::VectorXd grouped_rfe(const Vec5& e_lab) const;
  std::vector<int> group_of_, g0_, g1_;  // g0_: the reused (larger) group
  std::vector<Eigen::Vector3d> x0_ref_;  // g0_ positions at its last rebuild
  std::vector<Eigen::Vector3d> x0_anchor_;  // g0_ positions at the last call that was not Follow
  Eigen::Matrix3d G0Q_anchor_ = Eigen::Matrix3d::Identity();
  Eigen::MatrixXd G0fac_;                // Cholesky factor of g0's M ([S; FT] order), reference frame
  std::vector<int> G0perm_;              // per-particle index (11 per particle) -> [S; FT] index
  Eigen::MatrixXd solve_g0(const Eigen::MatrixXd& B) const;  // M_00^-1 B, per-particle layout
  Eigen::MatrixXd G0uu_;                 // FT block of g0's M^-1 (6 N_0)^2, reference frame
  // The far field of both groups in g0's reference frame (6N x 6N, DEM layout);
  // Rinf_uu_ is Rb_ turned by G0Q_.
  Eigen::MatrixXd Rb_;
  Eigen::MatrixXd G0e_;  // g0's M^-1 E_q (11 N_0 x 5, per-particle layout), reference frame
  Eigen::Matrix3d G0Q_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d G0c_ref_ = Eigen::Vector3d::Zero(), G0c_ = Eigen::Vector3d::Zero();
  Eigen::MatrixXd GM01_;            // M_01, reference frame (11 N_0 x 11 N_1, per-particle layout)
  Eigen::MatrixXd GZb_;             // FT rows of Z = M_00^-1 M_01 (6 N_0 x 11 N_1, [U_k, Omega_k] per particle)
  Eigen::LLT<Eigen::MatrixXd> GS_;  // Schur complement S
  bool g0_valid_ = false;

  HydroParams p_;
  int n_ = 0;
  std::vector<Eigen::Vector3d> x_, x_ref_;
  bool far_valid_ = false;
  Eigen::MatrixXd Mfac_;      // Cholesky factor (lower) of the permuted grand mobility [S; FT] at x_ref_
  Eigen::MatrixXd W_;         // scratch of build_far_field (L_s^-1), kept to avoid reallocation
  Eigen::MatrixXd Rinf_ref_;  // 6N x 6N far-field resistance (Schur complement inverse) at x_ref_
  Eigen::MatrixXd Rinf_uu_;   // the same turned to the current configuration: Q Rinf_ref Q^T
  Eigen::Matrix3d Q_ = Eigen::Matrix3d::Identity();                           // x_ref_ frame -> current frame
  std::vector<Eigen::Vector3d> x_anchor_;                                     // positions at the last call not Follow
  Eigen::Matrix3d Q_anchor_ = Eigen::Matrix3d::Identity();                    // Q_ chosen there
  Eigen::Matrix<double, 5, 5> D5_ = Eigen::Matrix<double, 5, 5>::Identity();  // Q on stresslet 5-vectors
  bool rotated_ = false;
  std::vector<LubPair> lub_;
  using Factor = Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>;
  const Factor& factor() const;  // Cholesky of R_FU, computed on demand
  bool preconditioned_solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const;
  mutable std::vector<Eigen::Vector3d> x_fac_;  // positions of the last factorization
  mutable Eigen::MatrixXd R_FU_;
  mutable bool rfu_valid_ = false;
  // Storage of the Cholesky factor (lower triangle; the strict upper one is scratch) and
  // the in-place factorization that refers to it.
  mutable Eigen::MatrixXd R_fac_;
  // The factorization refers to R_fac_ of its own system: a copied or moved system starts
  // without one (an Eigen::Ref would otherwise point into, or assign into, the source).
  struct FactorSlot {
    std::optional<Factor> llt;
    FactorSlot() = default;
    FactorSlot(const FactorSlot&) {}
    FactorSlot& operator=(const FactorSlot&) {
      llt.reset();
      return *this;
    }
  };
  mutable FactorSlot R_llt_;
  mutable bool llt_valid_ = false;
  // Far-field part of R_FE : E_inf for the strain rate rfe_e_ (valid until the far field
  // is rebuilt: it depends on nothing else).
  mutable Eigen::VectorXd rfe_far_;
  mutable Vec5 rfe_e_ = Vec5::Zero();
  mutable bool rfe_valid_ = false;
  mutable ReuseStats stats_;  // mutable: the solves count their iterations
};

}  // namespace shearagg::hydro
