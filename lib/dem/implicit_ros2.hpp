// "implicit" (the default): the two-stage Rosenbrock W-method ROS2 (Verwer, Spee, Blom &
// Hundsdorfer 1999; gamma = 1 + 1/sqrt 2, L-stable, second order for any Jacobian
// approximation) for the overdamped motion of docs/model.md E16-E18, with the stage matrix
// A = R - gamma h sym(J_c): J_c the analytic Jacobian of the colloidal forces, normal
// stiffness only for pairs in contact. The hydrodynamics is re-evaluated at the stage
// point. Embedded first-order error estimate (filtered through A) with step-size
// control; event location (event_location.hpp) shortens a step that would carry a pair
// past a contact switch. Choices and measurements: docs/dem.md "The implicit integrator".
#pragma once
#include <Eigen/Dense>

#include "dem/flexible.hpp"

namespace shearagg::dem {

class ImplicitRos2 final : public FlexibleIntegrator {
 public:
  explicit ImplicitRos2(FlexibleState& st);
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

  // Per-step cache at the current state (valid until a step is accepted).
  bool hydro_current_ = false;
  bool after_reject_ = false;
  Eigen::MatrixXd R_;
  Eigen::VectorXd rfe_, b0_, f_;
  contact::Jacobian jac_;
  double h_eq_ = 0;  // zero-load equilibrium gap of a contact (units of a)
};

}  // namespace shearagg::dem
