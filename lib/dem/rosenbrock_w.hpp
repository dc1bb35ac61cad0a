// The implicit flexible integrators: Rosenbrock W-methods for the overdamped motion of
// docs/model.md E16-E18, one class driven by a coefficient table.
//   "implicit" (the default)  ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999): 2 stages,
//                             gamma = 1 + 1/sqrt 2, L-stable, second order for any
//                             Jacobian approximation, embedded first-order estimate;
//   "implicit-ros34pw2"       ROS34PW2 (Rang & Angermann 2005, BIT 45:761): 4 stages,
//                             L-stable, stiffly accurate, third order for any Jacobian
//                             approximation, embedded second-order estimate; its stage
//                             points projected on the bond lengths and one smooth far
//                             field per step. IN DEVELOPMENT, not a configuration value
//                             (DemSettings only): converges as a third-order method,
//                             but at equal accuracy not faster than ROS2 (2-2.4x fewer
//                             steps on big aggregates at 2-2.4x the cost per step;
//                             docs/dem.md "Third-order W-method").
// Every stage solves with the same stage matrix A = R - gamma h sym(J_c): J_c the
// analytic Jacobian of the colloidal forces, normal stiffness only for pairs in contact.
// The hydrodynamics is re-evaluated at every stage point. The embedded error estimate is
// filtered through A, with step-size control; event location (event_location.hpp)
// shortens a step that would carry a pair past a contact switch. Choices and
// measurements: docs/dem.md "The implicit integrator" and "Third-order W-method".
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "dem/flexible.hpp"

namespace shearagg::dem {

// A Rosenbrock W-method in the form without Jacobian-vector products (Hairer & Wanner,
// Solving ODEs II, Section IV.7; scaled to velocities): with W the Jacobian approximation and
// Y_i = y_n + h sum_{j<i} a_ij v_j,
//   (I - gamma h W) v_i = f(Y_i) + sum_{j<i} c_ij v_j,
//   y_{n+1} = y_n + h sum_i m_i v_i,   error estimate h sum_i e_i v_i.
// Multiplied by the resistance R (W = R^-1 J_c, f = R^-1 F): A v_i = R (f(Y_i) + ...).
struct RosenbrockTableau {
  std::string name;
  int stages = 0;
  double gamma = 0;
  std::vector<std::vector<double>> a, c;  // strictly lower triangular (row i: j < i)
  std::vector<double> m, e;
  int embedded_order = 0;  // order of the embedded solution: error ~ h^(q+1)
  // How the integrator treats the stages of this method (docs/dem.md "Third-order
  // W-method"). Both false: the contact force linearized at straight stage points and
  // the far field by the default reuse rule, consistent to second order (ROS2). Both
  // true (ROS34PW2): the stage points put back on the bond lengths (the chord of every
  // turning bond removed, the exact force evaluated there), and the far field turned
  // by the best fit at every evaluation and never rebuilt inside a step, so that every
  // stage sees one smooth right-hand side.
  bool project_stage_chords = false;
  bool smooth_far_field = false;

  // From the classical coefficients (Hairer & Wanner, IV.7): alpha strictly lower
  // triangular, Gamma lower triangular with gamma on the diagonal, weights b and the
  // embedded weights bhat: a = alpha Gamma^-1 gamma, c = -(Gamma^-1 gamma) off the
  // diagonal, m = b Gamma^-1 gamma, e = (b - bhat) Gamma^-1 gamma.
  static RosenbrockTableau from_classical(std::string name, const Eigen::MatrixXd& alpha, const Eigen::MatrixXd& Gamma,
                                          const Eigen::VectorXd& b, const Eigen::VectorXd& bhat, int embedded_order);
};

const RosenbrockTableau& ros2_tableau();
const RosenbrockTableau& ros34pw2_tableau();

class RosenbrockW final : public FlexibleIntegrator {
 public:
  RosenbrockW(FlexibleState& st, const RosenbrockTableau& tab);
  double first_step() const override { return 1e-3; }
  double attempt(double h, double t_end) override;

 private:
  double step(double h);
  void linearize_contacts(const std::vector<Vec3>& xs, Eigen::VectorXd& fs) const;
  void normal_stiffness_only(contact::Jacobian& J) const;
  double contact_stiffness(double h, const contact::ForceAndSlope& f) const;
  void remove_bond_chords(std::vector<Vec3>& xn) const;
  double reject(double h_new, RejectCause why);
  double error_norm(const Eigen::VectorXd& err, const Eigen::VectorXd& err_raw, int* which) const;
  double error_root(double e) const;  // e^(1/(q+1))

  const RosenbrockTableau& tab_;
  // Per-step cache at the current state (valid until a step is accepted).
  bool hydro_current_ = false;
  bool after_reject_ = false;
  Eigen::MatrixXd R_;
  Eigen::MatrixXd A_;  // stage matrix buffer, factorized in place (reused across steps)
  Eigen::VectorXd rfe_, b0_, f_;
  contact::Jacobian jac_;
  double h_eq_ = 0;  // zero-load equilibrium gap of a contact (units of a)
};

}  // namespace shearagg::dem
