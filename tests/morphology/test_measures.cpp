// Per-aggregate measures (docs/model.md E1, E21-E26) against values computed by hand, exact
// invariances, and validation errors. Units of a throughout (a = 1, contact spacing 2).
//
// Tolerances: the measures are sums of O(P) terms of size O(P^2) followed by sqrt/asin and
// a 3x3 symmetric eigen-solve; double rounding gives relative errors of order 1e-15 * P,
// the iterative 3x3 eigen-solver about 1e-15 of the largest moment. 1e-12 (relative)
// leaves a margin of 100x for P <= 20 and fails on any formula error.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "morphology/geometries.hpp"
#include "morphology/measures.hpp"

namespace sm = shearagg::morphology;
using shearagg::Aggregate;
using shearagg::ErrorKind;
using shearagg::Vec3;
namespace tg = shearagg::morphology::testgeo;

namespace {

constexpr double kRel = 1e-12;
#define EXPECT_REL(a, b) EXPECT_NEAR((a), double(b), kRel* std::max(1.0, std::abs(double(b))))

sm::AggregateMorphology run(const Aggregate& a) { return sm::analyze_aggregate(a, {}, "test"); }

ErrorKind error_kind(const Aggregate& a, std::string* msg = nullptr, sm::GeometryOptions o = {}) {
  try {
    sm::analyze_aggregate(a, o, "file.h5: aggregate 7");
  } catch (const shearagg::Error& e) {
    if (msg) *msg = e.what();
    return e.kind();
  }
  return ErrorKind::Internal;  // "no error" marker
}

void expect_same(const sm::AggregateMorphology& a, const sm::AggregateMorphology& b, double tol) {
  auto near = [tol](double x, double y) { return std::abs(x - y) <= tol * std::max(1.0, std::abs(y)); };
  EXPECT_EQ(a.size, b.size);
  EXPECT_EQ(a.n_bonds, b.n_bonds);
  EXPECT_EQ(a.n_chains, b.n_chains);
  EXPECT_EQ(a.n_components, b.n_components);
  EXPECT_TRUE(near(a.outer_radius, b.outer_radius)) << a.outer_radius << " vs " << b.outer_radius;
  EXPECT_TRUE(near(a.rg, b.rg));
  EXPECT_TRUE(near(a.rg_sphere, b.rg_sphere));
  EXPECT_TRUE(near(a.mean_coordination, b.mean_coordination));
  EXPECT_TRUE(near(a.mean_theta_deg, b.mean_theta_deg)) << a.mean_theta_deg << " vs " << b.mean_theta_deg;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(near(a.semi_axes[k], b.semi_axes[k])) << k;
  EXPECT_TRUE(near(a.aspect_ratio, b.aspect_ratio));
}

}  // namespace

// Straight chain of P touching spheres along x, spacing 2a. By hand:
//   R = (P-1) a + a = P a (end particle at (P-1) a from the centre, E1);
//   Rg^2 = (1/P) sum_k (2k - (P-1))^2 = (P^2 - 1)/3 (E21);
//   n_b = P-1, <n_c> = 2(P-1)/P; chains a-c-b: P-2, all with d_ab = 4a -> theta = 180 deg;
//   inertia (m = 1): I_xx = (2/5) P, I_yy = I_zz = (2/5) P + P (P^2-1)/3, so
//   s_x = sqrt(5/2 (I_yy + I_zz - I_xx)/P) = sqrt(1 + 5 (P^2-1)/3), s_y = s_z = sqrt(5/2 * 2/5) = 1;
//   AR = 2 s_x / 2 = s_x.
TEST(MorphologyMeasures, StraightChain) {
  for (int P : {2, 3, 5, 10, 20}) {
    SCOPED_TRACE(P);
    const auto m = run(tg::chain(P));
    EXPECT_EQ(m.size, P);
    EXPECT_REL(m.outer_radius, P);
    EXPECT_REL(m.rg, std::sqrt((P * P - 1) / 3.0));
    EXPECT_REL(m.rg_sphere, std::sqrt((P * P - 1) / 3.0 + 0.6));
    EXPECT_EQ(m.n_bonds, P - 1);
    EXPECT_REL(m.mean_coordination, 2.0 * (P - 1) / P);
    EXPECT_EQ(m.n_chains, P - 2);
    if (P >= 3)
      EXPECT_REL(m.mean_theta_deg, 180.0);
    else
      EXPECT_TRUE(std::isnan(m.mean_theta_deg));
    const double a1 = std::sqrt(1.0 + 5.0 * (P * P - 1) / 3.0);
    EXPECT_REL(m.semi_axes[0], a1);
    EXPECT_REL(m.semi_axes[1], 1.0);
    EXPECT_REL(m.semi_axes[2], 1.0);
    EXPECT_REL(m.aspect_ratio, a1);
    EXPECT_EQ(m.n_components, 1);
  }
}

// Equilateral triangle, edge 2a. Centroid distance 2/sqrt(3): R = 1 + 2/sqrt(3), Rg = 2/sqrt(3).
// Three chains, each with d_ab = 2a -> theta = 2 asin(1/2) = 60 deg. In-plane second moments
// (1/P) sum x x^T = (Rg^2/2) = 2/3 on both in-plane axes, 0 normal to the plane; with
// I/M = (2/5 + tr C) Id - C the E25 semi-axes are s_k^2 = 1 + 5 c_k: sqrt(13/3), sqrt(13/3), 1.
TEST(MorphologyMeasures, EquilateralTriangle) {
  const auto m = run(tg::triangle());
  EXPECT_REL(m.outer_radius, 1.0 + 2.0 / std::sqrt(3.0));
  EXPECT_REL(m.rg, 2.0 / std::sqrt(3.0));
  EXPECT_EQ(m.n_bonds, 3);
  EXPECT_REL(m.mean_coordination, 2.0);
  EXPECT_EQ(m.n_chains, 3);
  EXPECT_REL(m.mean_theta_deg, 60.0);
  const double s = std::sqrt(13.0 / 3.0);
  EXPECT_REL(m.semi_axes[0], s);
  EXPECT_REL(m.semi_axes[1], s);
  EXPECT_REL(m.semi_axes[2], 1.0);
  EXPECT_REL(m.aspect_ratio, 2.0 * s / (s + 1.0));
}

// Regular tetrahedron, edge 2a. Circumradius sqrt(3/8) * 2 = sqrt(3/2): R = 1 + sqrt(3/2),
// Rg = sqrt(3/2). 6 bonds, <n_c> = 3; every particle has 3 neighbours -> 3 chains each, 12
// in all, every one an equilateral triangle (60 deg). Second moments isotropic, c = 1/2 on
// each axis -> s = sqrt(1 + 5/2) = sqrt(7/2), AR = 1.
TEST(MorphologyMeasures, RegularTetrahedron) {
  const auto m = run(tg::tetrahedron());
  EXPECT_REL(m.outer_radius, 1.0 + std::sqrt(1.5));
  EXPECT_REL(m.rg, std::sqrt(1.5));
  EXPECT_EQ(m.n_bonds, 6);
  EXPECT_REL(m.mean_coordination, 3.0);
  EXPECT_EQ(m.n_chains, 12);
  EXPECT_REL(m.mean_theta_deg, 60.0);
  for (int k = 0; k < 3; ++k) EXPECT_REL(m.semi_axes[k], std::sqrt(3.5));
  EXPECT_REL(m.aspect_ratio, 1.0);
}

// 13-particle FCC cluster (centre + cuboctahedron of radius 2a). By hand:
//   bonds: centre-outer 12, outer-outer 12 * 4 / 2 = 24 (each outer particle touches 4 outer
//   ones), n_b = 36, <n_c> = 72/13. Bond detection must find exactly these 36.
//   chains at the centre: C(12,2) = 66 pairs of outer particles, angles 60 deg (24 pairs),
//   90 (12), 120 (24), 180 (6). At an outer particle (5 neighbours, C(5,2) = 10 chains):
//   4 with the centre (equilateral, 60), and among its 4 outer neighbours 2 at 60, 2 at 90,
//   2 at 120. Total 66 + 12*10 = 186 chains, angle sum 6480 + 12*780 = 15840 deg,
//   <theta> = 15840/186 deg.
//   R = 2 + 1 = 3, Rg^2 = 12 * 4 / 13 = 48/13; second moments isotropic (cubic symmetry),
//   c = 16/13 -> s = sqrt(1 + 80/13) = sqrt(93/13), AR = 1.
TEST(MorphologyMeasures, Fcc13) {
  Aggregate a = tg::fcc13();
  a.bonds = sm::detect_bonds(a.x, 0.01);
  ASSERT_EQ(a.bonds.size(), 36u);
  int centre_bonds = 0;
  for (const auto& b : a.bonds) centre_bonds += b.p == 0;
  EXPECT_EQ(centre_bonds, 12);
  const auto m = run(a);
  EXPECT_EQ(m.n_bonds, 36);
  EXPECT_REL(m.mean_coordination, 72.0 / 13.0);
  EXPECT_EQ(m.n_chains, 186);
  EXPECT_REL(m.mean_theta_deg, 15840.0 / 186.0);
  EXPECT_REL(m.outer_radius, 3.0);
  EXPECT_REL(m.rg, std::sqrt(48.0 / 13.0));
  for (int k = 0; k < 3; ++k) EXPECT_REL(m.semi_axes[k], std::sqrt(93.0 / 13.0));
  EXPECT_REL(m.aspect_ratio, 1.0);
}

// Single sphere: R = a (E1), Rg = 0, Rg_sphere = sqrt(3/5) a, I = (2/5) m a^2 Id -> every
// semi-axis sqrt(5/2 (2/5)) = a, AR = 1; no bonds, no chains (<theta> undefined: NaN).
TEST(MorphologyMeasures, SingleSphere) {
  const auto m = run(tg::sphere());
  EXPECT_EQ(m.size, 1);
  EXPECT_REL(m.outer_radius, 1.0);
  EXPECT_EQ(m.rg, 0.0);
  EXPECT_REL(m.rg_sphere, std::sqrt(0.6));
  for (int k = 0; k < 3; ++k) EXPECT_REL(m.semi_axes[k], 1.0);
  EXPECT_REL(m.aspect_ratio, 1.0);
  EXPECT_EQ(m.n_bonds, 0);
  EXPECT_EQ(m.mean_coordination, 0.0);
  EXPECT_EQ(m.n_chains, 0);
  EXPECT_TRUE(std::isnan(m.mean_theta_deg));
}

// A square of four touching spheres (bonds along the edges only): chains at each corner have
// the diagonal 2 sqrt(2) a apart -> theta = 2 asin(sqrt(2)/2) = 90 deg. Two separate dimers
// far apart: 2 components.
TEST(MorphologyMeasures, SquareAndComponents) {
  Aggregate sq;
  sq.x = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(0, 2, 0)};
  tg::add_bond(sq, 0, 1);
  tg::add_bond(sq, 1, 2);
  tg::add_bond(sq, 2, 3);
  tg::add_bond(sq, 0, 3);
  const auto m = run(sq);
  EXPECT_EQ(m.n_chains, 4);
  EXPECT_REL(m.mean_theta_deg, 90.0);
  Aggregate two;
  two.x = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(10, 0, 0), Vec3(12, 0, 0)};
  tg::add_bond(two, 0, 1);
  tg::add_bond(two, 2, 3);
  EXPECT_EQ(run(two).n_components, 2);
}

// A random tree has n_b = P - 1 exactly, so <n_c> = 2(P-1)/P (isostatic line, figure 5);
// the sorted semi-axes are ordered and AR >= 1.
TEST(MorphologyMeasures, RandomTreeIsIsostatic) {
  for (int P : {7, 50, 120}) {
    const auto m = run(tg::random_tree(P, 11));
    EXPECT_EQ(m.n_bonds, P - 1);
    EXPECT_REL(m.mean_coordination, 2.0 * (P - 1) / P);
    EXPECT_GE(m.semi_axes[0], m.semi_axes[1]);
    EXPECT_GE(m.semi_axes[1], m.semi_axes[2]);
    EXPECT_GE(m.aspect_ratio, 1.0);
  }
}

// Exact identities: rotation, translation and particle permutation change nothing. Coordinates
// up to ~100 a after translation: rounding of the differences x_k - x_cm is ~1e-14 a, so 1e-11
// relative is a safe bound on the recomputed measures.
TEST(MorphologyMeasures, InvariantUnderRotationTranslationPermutation) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    Aggregate a = tg::random_tree(60, seed);
    // Add every contact within 2.02 as in imported geometry, so that chains are not only tree paths.
    a.bonds = sm::detect_bonds(a.x, 0.01);
    const auto ref = run(a);

    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7 + seed, Vec3(1, 2, -0.5 * seed).normalized())).toRotationMatrix();
    const Vec3 t(123.4, -56.7, 89.01);
    Aggregate b = a;
    for (auto& x : b.x) x = R * x + t;
    expect_same(run(b), ref, 1e-11);
    // Bond detection is itself invariant: same bond count after the rigid motion.
    EXPECT_EQ(sm::detect_bonds(b.x, 0.01).size(), a.bonds.size());

    // Permutation: particle k of a goes to perm[k] of c; bonds relabelled.
    std::vector<int> perm(a.size());
    std::iota(perm.begin(), perm.end(), 0);
    for (int k = a.size() - 1; k > 0; --k) std::swap(perm[k], perm[(k * 7919 + seed) % (k + 1)]);
    Aggregate c = a;
    for (int k = 0; k < a.size(); ++k) c.x[perm[k]] = a.x[k];
    for (auto& bd : c.bonds) {
      const int p = perm[bd.p], q = perm[bd.q];
      bd.p = std::min(p, q);
      bd.q = std::max(p, q);
    }
    std::reverse(c.bonds.begin(), c.bonds.end());  // bond order is irrelevant too
    expect_same(run(c), ref, 1e-12);
    // Detected bonds of the permuted geometry are the relabelled bonds of the original.
    auto det = sm::detect_bonds(c.x, 0.01);
    std::vector<std::pair<int, int>> got, want;
    for (const auto& bd : det) got.emplace_back(bd.p, bd.q);
    for (const auto& bd : c.bonds) want.emplace_back(bd.p, bd.q);
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
  }
}

// Bond criterion d <= 2a(1 + bond_tol): with bond_tol = 0.01 a pair at 2.0199 a is bonded,
// at 2.0201 a it is not (margins 1e-4, far above rounding).
TEST(MorphologyMeasures, BondCriterionBoundary) {
  EXPECT_EQ(sm::detect_bonds({Vec3(0, 0, 0), Vec3(2.0199, 0, 0)}, 0.01).size(), 1u);
  EXPECT_EQ(sm::detect_bonds({Vec3(0, 0, 0), Vec3(0, 2.0201, 0)}, 0.01).size(), 0u);
  EXPECT_EQ(sm::detect_bonds({Vec3(0, 0, 0), Vec3(0, 0, 2.0201)}, 0.02).size(), 1u);
}

TEST(MorphologyMeasures, BadInputIsAnInputErrorNamingTheAggregate) {
  std::string msg;
  Aggregate empty;
  EXPECT_EQ(error_kind(empty, &msg), ErrorKind::Input);
  EXPECT_NE(msg.find("file.h5: aggregate 7"), std::string::npos) << msg;
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;

  Aggregate nan = tg::chain(3);
  nan.x[1].y() = std::nan("");
  EXPECT_EQ(error_kind(nan, &msg), ErrorKind::Input);
  EXPECT_NE(msg.find("particle 1"), std::string::npos) << msg;
  Aggregate inf = tg::chain(3);
  inf.x[2].z() = INFINITY;
  EXPECT_EQ(error_kind(inf), ErrorKind::Input);

  // Overlap bound: centres closer than 2a(1 - max_overlap) = 1.9 a (default 0.05).
  Aggregate ov;
  ov.x = {Vec3(0, 0, 0), Vec3(1.8999, 0, 0)};
  EXPECT_EQ(error_kind(ov, &msg), ErrorKind::Input);
  EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particles 0 and 1"), std::string::npos) << msg;
  Aggregate ok;
  ok.x = {Vec3(0, 0, 0), Vec3(1.9001, 0, 0)};
  tg::add_bond(ok, 0, 1);
  EXPECT_EQ(error_kind(ok), ErrorKind::Internal);  // accepted
  sm::GeometryOptions strict;
  strict.max_overlap = 0.01;  // bound 1.98 a
  EXPECT_EQ(error_kind(ok, nullptr, strict), ErrorKind::Input);
  Aggregate same;  // two particles at the same place
  same.x = {Vec3(1, 1, 1), Vec3(5, 5, 5), Vec3(1, 1, 1)};
  EXPECT_EQ(error_kind(same, &msg), ErrorKind::Input);
  EXPECT_NE(msg.find("particles 0 and 2"), std::string::npos) << msg;

  Aggregate badbond = tg::chain(3);
  tg::add_bond(badbond, 1, 3);  // index 3 out of range
  EXPECT_EQ(error_kind(badbond), ErrorKind::Input);
  Aggregate dup = tg::chain(3);
  tg::add_bond(dup, 1, 0);  // same as (0, 1)
  EXPECT_EQ(error_kind(dup, &msg), ErrorKind::Input);
  EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
  Aggregate longbond = tg::chain(3);
  tg::add_bond(longbond, 0, 2);  // distance 4a > 2.02a
  EXPECT_EQ(error_kind(longbond, &msg), ErrorKind::Input);
  EXPECT_NE(msg.find("bond (0, 2)"), std::string::npos) << msg;
}
