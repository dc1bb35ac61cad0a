// Stokesian dynamics of rigid bodies (docs/model.md section 3, E8, and section 5, E16-E18
// with every bonded cluster moving rigidly; docs/hydro.md "Rigid bodies").
//
// A body is a set of particles that moves rigidly (a body of one particle is a free
// sphere). For body velocities V_g (of the centroid) and Omega_g, every particle k of
// body g moves with U_k = V_g + Omega_g x r_k, r_k = x_k - X_g, and the force and torque
// balance of each body, summed over its particles, is
//     A dV = F_c + b,     dV_g = (V_g - u_inf(X_g), Omega_g - omega_inf),
// with A = Sigma^T R Sigma the 6G x 6G rigid-body resistance (R the FTS grand resistance:
// far field M^-1 plus near field), F_c the colloidal force and torque on each body about
// its centroid, and b = -Sigma^T R c the shear drive (c_k = (-E_inf r_k, 0, -E_inf) per
// particle: the strain part of the undisturbed flow seen by a rigid body).
//
// The far field is exact at every evaluation (no reuse criterion), computed in the frame
// of body 0 (the largest):
//  - M_00, the grand mobility of body 0 alone, is constant in its body frame: it is
//    inverted once per set_bodies (all products with it are precomputed);
//  - the rest (the particles of every other body) enters through the Schur complement
//    S = M_RR - M_R0 M_00^-1 M_0R, so that, for generalized vectors p and q,
//        p^T M^-1 q = p_0^T M_00^-1 q_0 + (M_R0 M_00^-1 p_0 - p_R)^T S^-1 (M_R0 M_00^-1 q_0 - q_R)
//    (block inversion, exact): per evaluation O((11 N_0)^2 11 N_R) for H = L^-1 M_0R
//    (M_00 = L L^T) and O((11 N_R)^3) for S = M_RR - H^T H, instead of O((11 N)^3) for a
//    new far field.
// The near field of pairs inside body 0 is constant in its frame too (precomputed);
// pairs with a particle outside body 0 are evaluated every time (near_field_blocks).
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "hydro/params.hpp"
#include "hydro/tensors.hpp"

namespace shearagg::hydro {

class RigidBodyHydro {
 public:
  explicit RigidBodyHydro(HydroParams params);

  // Defines the bodies (groups of particle indices covering every particle once) at the
  // lab positions x; the body frames are the lab frame at this configuration, the
  // reference points the centroids. Body 0 must be (one of) the largest. Error(Input)
  // for an invalid partition, Error(Numerical) if the far field of body 0 is not
  // positive definite.
  // free_spins: every sphere of a body of more than one particle spins freely (its own 3
  // unknowns, torque-free up to the colloidal torques) while the centres move with the
  // body: a rigid network of centres, the model of a population-A aggregate without
  // floppy modes (its contacts carry no tangential or rolling load; docs/dem.md "A rigid
  // network with free spins"). Without, the spheres turn with their body.
  void set_bodies(const std::vector<std::vector<int>>& groups, const std::vector<Eigen::Vector3d>& x,
                  bool free_spins = false);
  // Number of unknowns (the size of A and b): per body its 6 velocities [V_g, Omega_g],
  // followed, with free spins and more than one particle, by the spin of each of its
  // particles (in the order of the body's list), relative to omega_inf.
  int unknowns() const { return m_; }
  // Column of particle k's spin (-1: it turns with its body).
  int spin_column(int k) const { return spin_col_[static_cast<size_t>(k)]; }
  int body_column(int g) const { return off_[static_cast<size_t>(g)]; }

  int bodies() const { return static_cast<int>(groups_.size()); }
  // Centroid of body g at set_bodies.
  const Eigen::Vector3d& initial_centroid(int g) const { return c0_[static_cast<size_t>(g)]; }
  // Largest |r_k| over the particles of body g plus the radius (outer radius).
  double body_radius(int g) const { return radius_[static_cast<size_t>(g)]; }
  long far_field_inversions() const { return inversions_; }

  // Lab positions of every particle for body poses (centroid X_g, rotation Q_g from the
  // body frame to the lab).
  std::vector<Eigen::Vector3d> positions(const std::vector<Eigen::Vector3d>& X,
                                         const std::vector<Eigen::Matrix3d>& Q) const;

  // Rigid-body resistance A (unknowns() square, lab frame, the ordering above: 6G x 6G,
  // [V_0, Omega_0, V_1, ...], without free spins) and shear drive b for the poses and the
  // simple shear of rate gammadot (u_inf = gammadot y e_z). Caches what particle_loads
  // needs.
  void evaluate(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Matrix3d>& Q, double gammadot,
                Eigen::MatrixXd& A, Eigen::VectorXd& b);

  // Hydrodynamic force and torque on every particle (6N, lab frame) at the last
  // evaluate's configuration when the bodies move with dV (unknowns(), relative to the
  // undisturbed flow as above): F^H = -[R (Sigma dV + c)]_FT.
  Eigen::VectorXd particle_loads(const Eigen::VectorXd& dV) const;

 private:
  struct NearPair {
    int a, b;
    Block11 aa, ab, bb;
  };
  // Sigma^T-weighted product helpers in body-0 coordinates.
  void add_near_pair(const NearPair& p, const std::vector<Eigen::Vector3d>& y, Eigen::MatrixXd& A,
                     Eigen::MatrixXd& B) const;
  // Sigma_k's body columns (11 x 6) for particle k at offset r; with a free spin its Omega
  // rows are zero (the spin has its own columns, the identity in those rows).
  Eigen::Matrix<double, 11, 6> body_block(int k, const Eigen::Vector3d& r) const;
  std::vector<int> off_, spin_col_;
  int m_ = 0, m0_ = 0;  // unknowns in all, of body 0

  HydroParams p_;
  std::vector<std::vector<int>> groups_;
  std::vector<int> body_of_, local_;  // body of particle k; index of k within body 0 or within the rest
  std::vector<int> rest_;             // particles outside body 0, in order
  std::vector<Eigen::Vector3d> xi_, c0_;
  std::vector<double> radius_;
  int n_ = 0, n0_ = 0, nr_ = 0;
  long inversions_ = 0;
  // Body 0, in its body frame (constant).
  Eigen::LLT<Eigen::MatrixXd> llt00_;  // M_00 = L L^T
  Eigen::MatrixXd K0T_;              // M_00^-1 Sigma_0 (11 N_0 x m_0)
  Eigen::MatrixXd Y0_;               // M_00^-1 C_q, q = 0..4 (11 N_0 x 5): c_0 = sum_q e_q C_q
  Eigen::MatrixXd K0h_, Y0h_;        // L^-1 Sigma_0, L^-1 C_q (only when there are other bodies)
  Eigen::MatrixXd A00_;  // Sigma_0^T (M_00^-1 + L_00) Sigma_0 (m_0 x m_0)
  Eigen::MatrixXd B00_;  // Sigma_0^T (M_00^-1 + L_00) C_q (m_0 x 5)
  std::vector<NearPair> near00_;     // near-field pairs inside body 0 (body frame)
  // Cache of the last evaluate (body-0 coordinates).
  Eigen::Matrix3d Q0_ = Eigen::Matrix3d::Identity();
  Vec5 e0_ = Vec5::Zero();
  Eigen::Matrix3d E0_ = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> y_, Yc_;  // particle positions, body centroids
  Eigen::MatrixXd H_;  // L^-1 M_0R
  Eigen::MatrixXd S_;      // M_RR - H^T H (lower triangle)
  Eigen::MatrixXd W_, G_;  // buffers of evaluate, reused (same size: no new allocation)
  Eigen::LLT<Eigen::MatrixXd> S_llt_;
  std::vector<NearPair> near_;  // near-field pairs with a particle outside body 0
};

}  // namespace shearagg::hydro
