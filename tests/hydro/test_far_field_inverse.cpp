// The far-field R_FU of StokesianSystem (Cholesky of the permuted grand mobility, then
// the Schur complement's inverse L_s^-T L_s^-1 formed by panels that use the triangular
// shape of L_s^-1, docs/hydro.md "Cost per step") against an independent route: the
// FT x FT block of the inverse of the grand mobility in the per-particle layout, by LU.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "hydro/far_field.hpp"
#include "hydro/stokesian_system.hpp"

using namespace shearagg::hydro;

namespace {
// n spheres at random sites of a cubic lattice of spacing 5.5 a: every gap >= 3.5 a is
// beyond the default lubrication range (3 a), so R_FU is the far field alone.
std::vector<Eigen::Vector3d> dilute_cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> site(0, 5);
  std::vector<Eigen::Vector3d> x;
  std::vector<Eigen::Vector3i> used;
  while (static_cast<int>(x.size()) < n) {
    const Eigen::Vector3i s(site(rng), site(rng), site(rng));
    if (std::find(used.begin(), used.end(), s) != used.end()) continue;
    used.push_back(s);
    x.push_back(5.5 * s.cast<double>());
  }
  return x;
}
}  // namespace

// N = 40: 6N = 240 columns, three panels of the inverse (96, 96, 48), so the panel
// bookkeeping (the shortened last panel included) is exercised; N = 10 is one panel.
TEST(FarFieldInverse, EqualsFTBlockOfInverseGrandMobility) {
  for (int n : {10, 40}) {
    HydroParams p;
    p.stresslets = false;
    StokesianSystem sys(p);
    const auto x = dilute_cloud(n, 11u + static_cast<unsigned>(n));
    sys.set_positions(x);
    ASSERT_EQ(sys.lubrication_pairs(), 0);
    const Eigen::MatrixXd Minv = grand_mobility(x, p.radius, p.viscosity).partialPivLu().inverse();
    Eigen::MatrixXd ref(6 * n, 6 * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) ref.block<6, 6>(6 * i, 6 * j) = Minv.block<6, 6>(11 * i, 11 * j);
    const Eigen::MatrixXd& R = sys.R_FU();
    // Two O(n^3) factorizations of a well-conditioned matrix (dilute: M is close to its
    // diagonal) agree to n eps cond ~ 1e-13; 1e-11 leaves a margin and still catches a
    // wrong or missing panel (an O(1) relative error).
    EXPECT_LT((R - ref).norm(), 1e-11 * ref.norm()) << "N = " << n;
    EXPECT_EQ((R - R.transpose()).norm(), 0.0) << "N = " << n;  // mirrored exactly
    // The in-place factor of the (lazily assembled) R_FU solves with it.
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(6 * n, -1.0, 2.0);
    EXPECT_LT((R * sys.solve_resistance(b) - b).norm(), 1e-12 * b.norm()) << "N = " << n;
  }
}
