// The coefficient tables of the Rosenbrock W-methods (lib/dem/rosenbrock_w.hpp) against
// exact properties: the classical-to-transformed conversion reproduces Verwer et al.'s
// ROS2 form; each table has its stated order of convergence for ANY Jacobian
// approximation W (the W-method property the DEM relies on: its W leaves out the shear
// advection and the hydrodynamic derivatives), its embedded estimate the stated order,
// and it is L-stable (stiff components are damped in one step).
// The stepper below is this test's own, written from the transformed form's definition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "dem/rosenbrock_w.hpp"

namespace shearagg::dem {
namespace {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Rhs = std::function<VecX(const VecX&)>;

struct StepOut {
  VecX y, err;
};

// One step of the transformed form: (I - gamma h W) v_i = f(Y_i) + sum_j c_ij v_j,
// Y_i = y + h sum_j a_ij v_j, y1 = y + h sum m_i v_i, err = h sum e_i v_i.
StepOut rosw_step(const RosenbrockTableau& t, const Rhs& f, const MatX& W, const VecX& y, double h) {
  const Eigen::PartialPivLU<MatX> lu(MatX::Identity(y.size(), y.size()) - t.gamma * h * W);
  std::vector<VecX> v;
  for (int i = 0; i < t.stages; ++i) {
    VecX Y = y, r = VecX::Zero(y.size());
    for (int j = 0; j < i; ++j) {
      Y += h * t.a[i][j] * v[j];
      r += t.c[i][j] * v[j];
    }
    v.push_back(lu.solve(f(Y) + r));
  }
  StepOut o{y, VecX::Zero(y.size())};
  for (int i = 0; i < t.stages; ++i) {
    o.y += h * t.m[i] * v[i];
    o.err += h * t.e[i] * v[i];
  }
  return o;
}

// A rotation whose rate depends on the amplitude, y' = (1 + |y|^2/2) J y in the plane
// (|y| is conserved: exact solution a rotation at the initial rate), with a third,
// decaying component coupled to it: z' = -z + y_1 y_2 (not exact; checked by order).
VecX rhs(const VecX& y) {
  const double r = 1.0 + 0.5 * (y[0] * y[0] + y[1] * y[1]);
  VecX d(3);
  d << -r * y[1], r * y[0], -y[2] + y[0] * y[1];
  return d;
}

MatX exact_jacobian(const VecX& y) {
  const double r = 1.0 + 0.5 * (y[0] * y[0] + y[1] * y[1]);
  MatX J(3, 3);
  J << -y[0] * y[1], -r - y[1] * y[1], 0, r + y[0] * y[0], y[0] * y[1], 0, y[1], y[0], -1;
  return J;
}

VecX integrate(const RosenbrockTableau& t, int n, const std::function<MatX(const VecX&)>& W) {
  VecX y(3);
  y << 0.8, 0.3, 0.1;
  const double h = 1.0 / n;
  for (int k = 0; k < n; ++k) y = rosw_step(t, rhs, W(y), y, h).y;
  return y;
}

// Observed order from the global errors at T = 1 with n, 2n, 4n steps (Richardson: no
// reference solution needed for the coupled component).
double observed_order(const RosenbrockTableau& t, const std::function<MatX(const VecX&)>& W) {
  const VecX y1 = integrate(t, 40, W), y2 = integrate(t, 80, W), y4 = integrate(t, 160, W);
  return std::log2((y1 - y2).norm() / (y2 - y4).norm());
}

const std::function<MatX(const VecX&)> kExact = exact_jacobian;
const std::function<MatX(const VecX&)> kZero = [](const VecX&) { return MatX::Zero(3, 3); };
// A crude, wrong approximation: the "stiff part" only, as the DEM keeps only part of its Jacobian.
const std::function<MatX(const VecX&)> kPartial = [](const VecX&) {
  MatX W = MatX::Zero(3, 3);
  W(2, 2) = -1;
  W(0, 1) = 0.3;
  return W;
};

TEST(RosenbrockTableau, ClassicalRos2ConvertsToVerwersForm) {
  // ROS2 in classical form (Verwer et al. 1999): alpha_21 = 1, gamma_21 = -2 gamma,
  // b = (1/2, 1/2), embedded bhat = (1, 0).
  const RosenbrockTableau& v = ros2_tableau();
  MatX alpha = MatX::Zero(2, 2), G = MatX::Zero(2, 2);
  alpha(1, 0) = 1;
  G.diagonal().setConstant(v.gamma);
  G(1, 0) = -2 * v.gamma;
  VecX b(2), bh(2);
  b << 0.5, 0.5;
  bh << 1, 0;
  const auto t = RosenbrockTableau::from_classical("ROS2", alpha, G, b, bh, 1);
  // Exact arithmetic gives the table; 1e-15 allows the rounding of one triangular solve.
  EXPECT_NEAR(t.a[1][0], v.a[1][0], 1e-15);
  EXPECT_NEAR(t.c[1][0], v.c[1][0], 1e-15);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(t.m[i], v.m[i], 1e-15);
    EXPECT_NEAR(t.e[i], v.e[i], 1e-15);
  }
}

TEST(RosenbrockTableau, WeightsAreConsistent) {
  // Order 1 in the transformed form: with u = (Gamma/gamma) k, sum_i b_i k_i = sum m_i v_i
  // reproduces y' = f for f constant: a step of y' = 1 (W = 0) is exact, and so is
  // the embedded solution (its error estimate vanishes).
  for (const RosenbrockTableau* t : {&ros2_tableau(), &ros34pw2_tableau()}) {
    const Rhs one = [](const VecX& y) { return VecX::Ones(y.size()); };
    const StepOut o = rosw_step(*t, one, MatX::Zero(1, 1), VecX::Zero(1), 0.7);
    EXPECT_NEAR(o.y[0], 0.7, 1e-14) << t->name;
    EXPECT_NEAR(o.err[0], 0.0, 1e-14) << t->name;
  }
}

TEST(RosenbrockTableau, OrderHoldsForAnyJacobianApproximation) {
  // Observed orders from halving the step three times; the asymptotic range is
  // reached at these steps (h = 1/40..1/160 on rates ~1.4): 0.3 allows the
  // next-order term.
  struct Case {
    const RosenbrockTableau* t;
    int order;
  };
  for (const Case& c : {Case{&ros2_tableau(), 2}, Case{&ros34pw2_tableau(), 3}})
    for (const auto* W : {&kExact, &kZero, &kPartial}) {
      const double p = observed_order(*c.t, *W);
      EXPECT_NEAR(p, c.order, 0.3) << c.t->name;
    }
}

TEST(RosenbrockTableau, OrderCheckDetectsAWrongCoefficient) {
  // The check above can fail: one stage coefficient of ROS34PW2 off by 1 % keeps the
  // method consistent (sum m_i unchanged) but breaks a third-order condition, and the
  // observed order drops to about 2.
  RosenbrockTableau t = ros34pw2_tableau();
  t.a[2][0] *= 1.01;
  EXPECT_LT(observed_order(t, kExact), 2.5);
  EXPECT_LT(observed_order(t, kPartial), 2.5);
}

TEST(RosenbrockTableau, EmbeddedEstimateHasItsOrder) {
  // The local error estimate of one step behaves as h^(q+1), q the embedded order:
  // halving h divides it by 2^(q+1) (within 15 %: the next term).
  VecX y(3);
  y << 0.8, 0.3, 0.1;
  for (const RosenbrockTableau* t : {&ros2_tableau(), &ros34pw2_tableau()})
    for (const auto* W : {&kExact, &kPartial}) {
      const double e1 = rosw_step(*t, rhs, (*W)(y), y, 0.02).err.norm();
      const double e2 = rosw_step(*t, rhs, (*W)(y), y, 0.01).err.norm();
      EXPECT_NEAR(e1 / e2 / std::pow(2.0, t->embedded_order + 1), 1.0, 0.15) << t->name;
    }
}

TEST(RosenbrockTableau, StiffComponentsAreDampedInOneStep) {
  // L-stability: for y' = lambda y with W = lambda, the step's amplification R(h lambda)
  // tends to 0 as h lambda -> -infinity (R = O(1/(h lambda)): below 1e-5 at -1e6).
  for (const RosenbrockTableau* t : {&ros2_tableau(), &ros34pw2_tableau()}) {
    const double lambda = -1e6;
    const Rhs lin = [&](const VecX& y) { return VecX(lambda * y); };
    const StepOut o = rosw_step(*t, lin, MatX::Constant(1, 1, lambda), VecX::Ones(1), 1.0);
    EXPECT_LT(std::abs(o.y[0]), 1e-5) << t->name;
  }
}

}  // namespace
}  // namespace shearagg::dem
