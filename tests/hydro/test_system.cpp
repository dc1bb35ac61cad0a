// StokesianSystem against analytic single-sphere results, the Lamb's-method two-sphere
// mobility table (tests/data/hydro/two_sphere_mobility_lamb_equal.txt), and the
// HYDROLIB rigid-chain and doublet friction coefficients quoted in docs/model.md section 3.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "hydro/stokesian_system.hpp"
#include "hydro/tensors.hpp"
#include "hydro_test_util.hpp"

using namespace shearagg::hydro;
using shearagg::hydro::testing::read_rows;
using V3 = Eigen::Vector3d;

namespace {
HydroParams unit_params() {  // radius 1, viscosity 1 (the units of the Lamb file)
  HydroParams p;
  p.viscosity = 1.0;
  return p;
}
}  // namespace

// Single sphere (Stokes): drag 6 pi mu a, torque 8 pi mu a^3, stresslet (20/3) pi mu a^3 E,
// free sphere in u = gdot y e_z spins at gdot/2 about +x, S_yz = (10/3) pi mu a^3 gdot.
TEST(SingleSphere, DragTorqueStressletRotation) {
  HydroParams p;
  p.radius = 1.3;
  p.viscosity = 0.7;
  StokesianSystem sys(p);
  const V3 x0(0.4, -2.0, 1.0);
  sys.set_positions({x0});
  const double mu = p.viscosity, a = p.radius, gd = 1.7;
  const Eigen::MatrixXd R = sys.R_FU();
  Eigen::MatrixXd expect = Eigen::MatrixXd::Zero(6, 6);
  expect.topLeftCorner(3, 3).diagonal().setConstant(6 * M_PI * mu * a);
  expect.bottomRightCorner(3, 3).diagonal().setConstant(8 * M_PI * mu * a * a * a);
  EXPECT_LT((R - expect).norm(), 1e-12 * expect.norm());
  EXPECT_LT(sys.R_FE_E(gd).norm(), 1e-12);  // no force or torque from pure strain on one sphere
  // free sphere: follows the flow, spins at gdot/2 about +x
  const Motion m = sys.solve_free(Eigen::VectorXd::Zero(6), gd);
  EXPECT_NEAR(m.U_Omega(0), 0, 1e-12);
  EXPECT_NEAR(m.U_Omega(1), 0, 1e-12);
  EXPECT_NEAR(m.U_Omega(2), gd * x0.y(), 1e-12);
  EXPECT_NEAR(m.U_Omega(3), gd / 2, 1e-12);
  EXPECT_NEAR(m.U_Omega(4), 0, 1e-12);
  EXPECT_NEAR(m.U_Omega(5), 0, 1e-12);
  const Eigen::Matrix3d S = from_basis(m.stresslet.head<5>());
  Eigen::Matrix3d Sexp = Eigen::Matrix3d::Zero();
  Sexp(1, 2) = Sexp(2, 1) = (10.0 / 3.0) * M_PI * mu * a * a * a * gd;
  EXPECT_LT((S - Sexp).norm(), 1e-12 * Sexp.norm());
  // an applied force F moves it at F / (6 pi mu a) relative to the flow
  Eigen::VectorXd F = Eigen::VectorXd::Zero(6);
  F << 1.0, -2.0, 0.5, 0.3, 0.0, -0.2;
  const Motion mf = sys.solve_free(F, gd);
  EXPECT_NEAR(mf.U_Omega(1), -2.0 / (6 * M_PI * mu * a), 1e-12);
  EXPECT_NEAR(mf.U_Omega(2) - gd * x0.y(), 0.5 / (6 * M_PI * mu * a), 1e-12);
  EXPECT_NEAR(mf.U_Omega(3) - gd / 2, 0.3 / (8 * M_PI * mu * a * a * a), 1e-12);
}

// Two spheres, every entry of the Lamb's-method mobility cases (s = 2.1, 3.9) to 1e-3
// relative. The file is the grand mobility relation (U - u_inf, Omega - omega_inf,
// -E_inf) <- (F, T, S_fluid) with S_fluid = -S(particle); E cases: E_inf = -E(file),
// E1 = diag(1, -1/2, -1/2), E3 = (yz + zy), E4 = (xy + yx) (the line of centres along
// +x, sphere 2 at +x; basis of tensors.hpp). Default parameters: both separations are
// inside the full near-field range (gap <= 2 a), so SD for two spheres is exactly the
// two-sphere resistance, which is what the file tabulates.
TEST(TwoSpheres, LambMobilityTable) {
  const auto rows = read_rows("two_sphere_mobility_lamb_equal.txt");
  ASSERT_EQ(rows.size(), 22u);
  const HydroParams p = unit_params();
  ASSERT_GE(p.lubrication_full_gap, 3.9 - 2.0);
  int checked = 0;
  for (const auto& r : rows) {
    const double s = r.v[2];
    StokesianSystem sys(p);
    sys.set_positions({V3(0, 0, 0), V3(s, 0, 0)});
    Eigen::VectorXd FT = Eigen::VectorXd::Zero(12);
    Eigen::Matrix3d Efile = Eigen::Matrix3d::Zero();
    const std::string& c = r.label;
    if (c[0] == 'F' || c[0] == 'T') {
      const int sphere = c[1] - '1', dir = c[2] - '1';
      FT(6 * sphere + (c[0] == 'T' ? 3 : 0) + dir) = 1.0;
    } else if (c == "E1") {
      Efile.diagonal() << 1.0, -0.5, -0.5;
    } else if (c == "E3") {
      Efile(1, 2) = Efile(2, 1) = 1.0;
    } else if (c == "E4") {
      Efile(0, 1) = Efile(1, 0) = 1.0;
    } else {
      FAIL() << "unknown case " << c;
    }
    const Eigen::Matrix3d G = -Efile;  // pure strain E_inf = -E(file)
    const Motion m = sys.solve_free(FT, G);
    const Eigen::VectorXd du = m.U_Omega - sys.undisturbed(G);
    Eigen::VectorXd mine(22);
    mine << du.segment<3>(0), du.segment<3>(6), du.segment<3>(3), du.segment<3>(9), -m.stresslet;
    for (int k = 0; k < 22; ++k) {
      const double ref = r.v[3 + k];
      if (ref == 0.0) {
        EXPECT_LT(std::abs(mine(k)), 1e-9) << c << " s=" << s << " entry " << k;
      } else {
        EXPECT_LE(std::abs(mine(k) - ref), 1e-3 * std::abs(ref))
            << c << " s=" << s << " entry " << k << " mine " << mine(k) << " ref " << ref;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 22 * 22);
}

namespace {
// Friction of a rigid cluster for a unit rigid-body motion (translation or rotation
// about the centroid): the hydrodynamic force/torque, in units of 6 pi mu a (force)
// and 8 pi mu a^3 (torque), from Sigma^T R_FU Sigma.
Eigen::MatrixXd rigid_friction(const StokesianSystem& sys) {
  const int n = sys.size();
  V3 X = V3::Zero();
  for (const auto& x : sys.positions()) X += x;
  X /= n;
  Eigen::MatrixXd Sig = Eigen::MatrixXd::Zero(6 * n, 6);
  for (int k = 0; k < n; ++k) {
    const V3 r = sys.positions()[k] - X;
    Sig.block<3, 3>(6 * k, 0).setIdentity();
    Eigen::Matrix3d rx;
    rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    Sig.block<3, 3>(6 * k, 3) = -rx;
    Sig.block<3, 3>(6 * k + 3, 3).setIdentity();
  }
  return Sig.transpose() * sys.R_FU() * Sig;
}
}  // namespace

// Rigid chain of 6 touching spheres along x (HYDROLIB values of docs/model.md section 3, in
// units of 6 pi mu a and 8 pi mu a^3 about the chain centre): along 2.1925, across
// 2.8646, spin about the axis 4.956, rotation across 47.36; FTS SD within 1 percent.
// "Touching" = gap at the lubrication cut-off delta (the contact state of the DEM).
TEST(RigidClusters, ChainOfSixFriction) {
  StokesianSystem sys;  // internal units, defaults
  const double dx = 2.0 + sys.params().lubrication_cutoff;
  std::vector<V3> x;
  for (int k = 0; k < 6; ++k) x.emplace_back(k * dx, 0, 0);
  sys.set_positions(x);
  const Eigen::MatrixXd Z = rigid_friction(sys);
  const double fF = 1.0, fT = 8 * M_PI * sys.params().viscosity;  // 6 pi mu a = 1 internally
  EXPECT_NEAR(Z(0, 0) / fF, 2.1925, 0.01 * 2.1925);
  EXPECT_NEAR(Z(1, 1) / fF, 2.8646, 0.01 * 2.8646);
  EXPECT_NEAR(Z(3, 3) / fT, 4.956, 0.01 * 4.956);
  EXPECT_NEAR(Z(4, 4) / fT, 47.36, 0.01 * 47.36);
  // cross-check through solve_rigid: a unit force along the axis on the group moves it
  // at 1 / Z_xx (no flow)
  Eigen::VectorXd F = Eigen::VectorXd::Zero(36);
  for (int k = 0; k < 6; ++k) F(6 * k) = 1.0 / 6;
  std::vector<int> all = {0, 1, 2, 3, 4, 5};
  const RigidMotion rm = sys.solve_rigid({all}, F, 0.0);
  EXPECT_NEAR(rm.velocity[0].x(), 1.0 / Z(0, 0), 1e-10);
  std::printf("chain: along %.5f across %.5f spin %.5f rot %.4f\n", Z(0, 0), Z(1, 1), Z(3, 3) / fT, Z(4, 4) / fT);
}

// Rigid touching doublet: drag 0.6453 x 6 pi mu a per sphere along the axis, 0.7247
// across (docs/model.md section 3); 1 percent as for the chain.
TEST(RigidClusters, DoubletDrag) {
  StokesianSystem sys;
  sys.set_positions({V3(0, 0, 0), V3(2.0 + sys.params().lubrication_cutoff, 0, 0)});
  const Eigen::MatrixXd Z = rigid_friction(sys);
  EXPECT_NEAR(Z(0, 0) / 2, 0.6453, 0.01 * 0.6453);
  EXPECT_NEAR(Z(1, 1) / 2, 0.7247, 0.01 * 0.7247);
  std::printf("doublet: along %.5f across %.5f\n", Z(0, 0) / 2, Z(1, 1) / 2);
}
