// Pair force laws: E9 (van der Waals), E10-E12 (JKR) and the inversion of E11.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/jkr.hpp"
#include "contact/vdw.hpp"
#include "contact_test_util.hpp"

namespace shearagg::contact {
namespace {

using testing::reference_model;
using testing::reference_units;

// Tolerance for a value printed with a given number of significant digits: half a unit in
// the last printed digit (the table cannot be matched more closely than its rounding; for
// 6 significant digits this is between 5e-7 and 5e-6 relative) plus 1e-12 relative for
// double round-off.
double half_ulp_of_print(double printed, int sig_digits) {
  const double mag = std::pow(10.0, std::floor(std::log10(std::fabs(printed))) - (sig_digits - 1));
  return 0.5 * mag + 1e-12 * std::fabs(printed);
}

// ---- docs/model.md section 4.2 reference values (default parameters of docs/model.md table 1) ----
TEST(ContactReference, DerivedJkrConstantsMatchModelMd42) {
  const Units u = reference_units();
  const ContactModel m = reference_model();
  // docs/model.md section 4.2: F_adh = 1.10741e-8 N, b0 = 15.4168 nm, b0^2/a = 0.475355 nm, h_po = 0.125763 nm.
  EXPECT_NEAR(m.f_adh * u.force, 1.10741e-8, half_ulp_of_print(1.10741e-8, 6));
  EXPECT_NEAR(m.b0 * u.length * 1e9, 15.4168, half_ulp_of_print(15.4168, 6));
  EXPECT_NEAR(m.h_scale * u.length * 1e9, 0.475355, half_ulp_of_print(0.475355, 6));
  EXPECT_NEAR(m.h_po * u.length * 1e9, 0.125763, half_ulp_of_print(0.125763, 6));
}

TEST(ContactReference, GapOfLoadTableMatchesModelMd42) {
  // docs/model.md section 4.2, table "F/F_adh -> h (nm)", computed there from E10-E12 with the
  // default parameters.
  const Units u = reference_units();
  const ContactModel m = reference_model();
  struct Row {
    double load;
    double h_nm;
  };
  const Row rows[] = {{10, -1.83268}, {2, -0.73774}, {1, -0.54707}, {0, -0.31690}, {-0.5, -0.16854}, {-1, 0.12576}};
  for (const Row& r : rows) {
    const double h_nm = jkr_gap(m, r.load * m.f_adh) * u.length * 1e9;
    // 5 decimals printed in nm: half a unit of the last decimal = 5e-6 nm.
    EXPECT_NEAR(h_nm, r.h_nm, 5e-6 + 1e-12) << "F/F_adh = " << r.load;
    // And the inverse: the JKR force at the tabulated gap (within the table's rounding,
    // propagated through dF/dh) gives back the load.
    const ForceAndSlope f = jkr_force(m, r.h_nm * 1e-9 / u.length);
    if (r.load > -1) {
      const double tol = std::fabs(f.slope) * (5e-6 * 1e-9 / u.length) / m.f_adh + 1e-9;
      EXPECT_NEAR(f.force / m.f_adh, r.load, tol) << "F/F_adh = " << r.load;
    }
  }
  // The -8/9 row of the table is h = 0 exactly.
  EXPECT_NEAR(jkr_gap(m, -8.0 / 9.0 * m.f_adh), 0.0, 1e-15);
}

TEST(ContactReference, VanDerWaalsTableMatchesModelMd42) {
  // docs/model.md section 4.2, table "h (nm) -> F_vdw (N)", computed there from E9 with the
  // default parameters. 6 significant digits printed.
  const Units u = reference_units();
  const ContactModel m = reference_model();
  struct Row {
    double h_nm;
    double f_n;
  };
  const Row rows[] = {{0, -1.48406e-8},   {0.1, -5.75059e-9}, {1, -2.93871e-10},  {5, -1.31336e-11},
                      {10, -2.81020e-12}, {20, -5.33017e-13}, {100, -5.84226e-15}};
  for (const Row& r : rows) {
    const double f = vdw_force(m, r.h_nm * 1e-9 / u.length).force * u.force;
    EXPECT_NEAR(f, r.f_n, half_ulp_of_print(r.f_n, 6)) << "h = " << r.h_nm << " nm";
  }
}

// ---- Analytic identities ----
TEST(ContactJkr, PullOffGapIsGapAtMaximumTensileLoad) {
  // E11 at F = -F_adh must equal E12 (two independent formulas).
  const ContactModel m = reference_model();
  EXPECT_NEAR(jkr_gap(m, -m.f_adh), m.h_po, 1e-14 * m.h_po);
  // And for other parameter sets (E, nu, gamma_s changed), the identity still holds.
  for (double nu : {0.0, 0.25, 0.5})
    for (double young : {1e8, 3.4e9, 2e11}) {
      ContactParams p = ContactParams::schema_defaults();
      p.poisson_ratio = nu;
      p.youngs_modulus = young;
      p.surface_energy = 0.02;
      const ContactModel q = make_model(p, reference_units());
      EXPECT_NEAR(jkr_gap(q, -q.f_adh), q.h_po, 1e-14 * q.h_po) << nu << " " << young;
    }
}

TEST(ContactJkr, ForceAtZeroGapIsMinusEightNinthsAdhesion) {
  const ContactModel m = reference_model();
  // F_JKR(0) = -(8/9) F_adh: s = 1/3 makes (1 - 3s) vanish. Newton converges to ~1 ulp of t,
  // so 1e-13 relative.
  EXPECT_NEAR(jkr_force(m, 0.0).force / m.f_adh, -8.0 / 9.0, 1e-13);
  EXPECT_NEAR(jkr_force(m, m.h_po).force / m.f_adh, -1.0, 1e-15);
  EXPECT_EQ(jkr_force(m, m.h_po).slope, 0.0);
  // h(F=0) = -(2/3) 2^(-1/3) b0^2/a (s = 1, t = 1): zero load at a compressed gap.
  const double h_zero = -2.0 / 3.0 * m.h_scale;
  EXPECT_NEAR(jkr_force(m, h_zero).force / m.f_adh, 0.0, 1e-13);
}

TEST(ContactJkr, InversionRoundTripsOverTheWholeBranch) {
  const ContactModel m = reference_model();
  // Loads from -F_adh (pull-off) to 1e6 F_adh (gap ~ -0.7 a, far beyond any physical
  // compression): h(F) then F(h) must return F. The root t is found to ~1 ulp; F = F_adh (s^2-1)
  // with s = 2t^3 - 1, so the relative error on F + F_adh is a few 1e-16 * (|F|/F_adh + 1);
  // 1e-12 gives margin.
  int max_it = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double load = -1.0 + std::pow(10.0, -8.0 + 14.0 * k / 4000.0);  // -1 + 1e-8 .. 1e6
    const double h = jkr_gap(m, load * m.f_adh);
    ASSERT_LE(h, m.h_po);
    const ForceAndSlope f = jkr_force(m, h);
    max_it = std::max(max_it, jkr_last_iterations());
    ASSERT_NEAR(f.force / m.f_adh, load, 1e-12 * (1.0 + std::fabs(load))) << "load " << load;
    // The slope is 1/(dh/dF) (analytic on both sides).
    ASSERT_NEAR(f.slope * jkr_gap_slope(m, load * m.f_adh), 1.0, 1e-9) << "load " << load;
  }
  // Quadratic convergence from the documented start: 6-8 iterations measured; 12 flags a regression.
  EXPECT_LE(max_it, 12);
  // Gaps directly: a dense sweep of h over [-1 a, h_po] and the points next to h_po never fail
  // and are monotone (F decreases with h).
  double prev = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 20000; ++k) {
    const double h = -1.0 + (m.h_po + 1.0) * k / 20000.0;
    const double f = jkr_force(m, h).force;
    ASSERT_TRUE(std::isfinite(f));
    ASSERT_LE(f, prev) << h;
    ASSERT_GE(f, -m.f_adh) << h;
    prev = f;
  }
  for (double eps : {1e-16, 1e-14, 1e-12, 1e-10}) {
    const double f = jkr_force(m, m.h_po * (1.0 - eps)).force;
    EXPECT_GE(f, -m.f_adh);
    EXPECT_LT(f, -m.f_adh * (1.0 - 1e-3));
  }
}

TEST(ContactJkr, SlopeMatchesFiniteDifferences) {
  const ContactModel m = reference_model();
  // Central differences with step 1e-4 h_scale: the force varies on the scale h_scale, so
  // the truncation error is ~(1e-4)^2 relative; 1e-6 relative to |slope| is safe. Points
  // are kept 1e-2 h_scale away from h_po where the slope has a square-root singularity.
  for (double h : {-2e-3, -1e-3, -6e-4, -3e-4, 0.0, 1e-4, 2.3e-4}) {
    ASSERT_LT(h, m.h_po - 1e-2 * m.h_scale);
    const double e = 1e-4 * m.h_scale;
    const double fd = (jkr_force(m, h + e).force - jkr_force(m, h - e).force) / (2 * e);
    EXPECT_NEAR(jkr_force(m, h).slope, fd, 1e-6 * std::fabs(fd)) << h;
  }
}

TEST(ContactVdw, ForceIsMinusEnergyGradientOnFirstBranch) {
  // Branch 1 of g is the derivative of the classical energy -A a/(12 u (1 + 1.77 p)) (docs/model.md
  // 4.1): F = -dW/dh. Central differences with step 1e-5 u: truncation ~1e-10 relative.
  const ContactModel m = reference_model();
  const double p_to_h = m.lambda / (2 * M_PI);
  for (double p : {1e-4, 0.01, 0.1, 0.5, 0.99}) {
    const double h = p * p_to_h - m.z0;
    const double e = 1e-5 * (h + m.z0);
    const double fd = -(vdw_energy_branch1(m, h + e) - vdw_energy_branch1(m, h - e)) / (2 * e);
    EXPECT_NEAR(vdw_force(m, h).force, fd, 1e-8 * std::fabs(fd)) << p;
  }
}

TEST(ContactVdw, SlopeMatchesFiniteDifferencesOnBothBranches) {
  const ContactModel m = reference_model();
  const double p_to_h = m.lambda / (2 * M_PI);
  // Step 1e-5 u (u = h + z0, the scale of variation): truncation ~1e-10; 1e-7 relative. Points
  // away from p = 1, where g jumps.
  for (double p : {1e-4, 0.01, 0.3, 0.9, 1.1, 3.0, 30.0, 300.0}) {
    const double h = p * p_to_h - m.z0;
    const double e = 1e-5 * (h + m.z0);
    const double fd = (vdw_force(m, h + e).force - vdw_force(m, h - e).force) / (2 * e);
    EXPECT_NEAR(vdw_force(m, h).slope, fd, 1e-7 * std::fabs(fd)) << p;
  }
}

TEST(ContactVdw, BranchesAndJumpAtPEqualsOne) {
  // The force jumps by ~3.6 percent at p = 1 (docs/model.md 4.1): g(1-) = 4.54/2.77^2 = 0.591705,
  // g(1+) = 0.98 - 0.434 + 0.0674 = 0.6134.
  EXPECT_NEAR(vdw_retardation(1.0), 4.54 / (2.77 * 2.77), 1e-15);
  EXPECT_NEAR(vdw_retardation(std::nextafter(1.0, 2.0)), 0.6134, 1e-12);
  EXPECT_NEAR(vdw_retardation(std::nextafter(1.0, 2.0)) / vdw_retardation(1.0) - 1.0, 0.0367, 5e-4);
  EXPECT_DOUBLE_EQ(vdw_retardation(0.0), 1.0);  // non-retarded limit
}

TEST(ContactVdw, VdwAtContactIsAboutMinus134Adhesion) {
  // docs/model.md 4.2: vdW at h = 0 is about -1.34 F_adh (the discontinuity at formation).
  const ContactModel m = reference_model();
  EXPECT_NEAR(vdw_force(m, 0.0).force / m.f_adh, -1.34, 0.005);
}

TEST(ContactVdw, CutOffDropsTheTailOnly) {
  const Units u = reference_units();
  ContactParams p = ContactParams::schema_defaults();
  p.vdw_cutoff = 300e-9;
  const ContactModel m = make_model(p, u);
  const double hc = 300e-9 / u.length;
  EXPECT_EQ(vdw_force_cut(m, hc * 1.0001).force, 0.0);
  EXPECT_EQ(vdw_force_cut(m, hc * 0.9999).force, vdw_force(m, hc * 0.9999).force);
  EXPECT_LT(vdw_force_cut(m, hc * 0.9999).force, 0.0);
  const ContactModel none = reference_model();
  EXPECT_TRUE(std::isinf(none.vdw_cutoff));
  EXPECT_LT(vdw_force_cut(none, 1000.0).force, 0.0);  // no cut-off: still attractive at 1000 a
}

TEST(ContactVdw, OverlapWithoutContactIsANumericalError) {
  const ContactModel m = reference_model();
  try {
    vdw_force(m, -2.0 * m.z0);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Numerical);
  }
}

}  // namespace
}  // namespace shearagg::contact
