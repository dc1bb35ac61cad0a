// Two-sphere resistance functions against independent values: the tables of
// A. J. K. Townsend (2023; Lamb's method + near-field asymptotics), copied to
// tests/data/hydro/two_sphere_resistance_*_lambda1.txt, and the near-field
// asymptotic forms and cut-off values quoted in docs/model.md section 3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"
#include "hydro/far_field.hpp"
#include "hydro/resistance_functions.hpp"
#include "hydro/resistance_functions_series.hpp"
#include "hydro_test_util.hpp"

using namespace shearagg::hydro;
using shearagg::hydro::testing::read_rows;

namespace {
bool is_family(int f, std::initializer_list<Family> fs) {
  for (Family x : fs)
    if (static_cast<int>(x) == f) return true;
  return false;
}
// Rows 2.005 <= s <= 2.02 of the reference are the truncated near-field asymptotic
// forms (test ReferenceRowsNearContactAreTheAsymptoticForms), accurate only to O(xi).
bool asymptotic_row(double s) { return s > 2.004 && s < 2.021; }
}  // namespace

// docs/model.md requirement: relative error <= 1e-4 for s >= 2.5, every function.
TEST(ResistanceFunctions, ExactTableFarRange) {
  const auto rows = read_rows("two_sphere_resistance_exact_lambda1.txt");
  ASSERT_GT(rows.size(), 70u);
  int n = 0;
  for (const auto& r : rows) {
    const double s = r.v[0];
    if (s < 2.5) continue;
    const int w = r.v[2] > 0.5 ? 1 : 0;
    for (int f = 0; f < kFamilies; ++f) {
      const double ref = r.v[3 + f], v = exact_resistance(static_cast<Family>(f), w, s);
      EXPECT_LE(std::abs(v - ref), 1e-4 * std::abs(ref))
          << family_name(static_cast<Family>(f)) << (w ? "12" : "11") << " s=" << s;
      ++n;
    }
  }
  EXPECT_GT(n, 400);  // 21 rows x 22 functions
}

// docs/model.md requirement: A, B, C functions to 1e-3 relative over 2.0001 <= s < 2.5
// (rows where the reference is itself exact to better than that).
TEST(ResistanceFunctions, ExactTableNearRangeABC) {
  const auto rows = read_rows("two_sphere_resistance_exact_lambda1.txt");
  int n = 0;
  for (const auto& r : rows) {
    const double s = r.v[0];
    if (s < 2.0001 - 1e-12 || s >= 2.5 || asymptotic_row(s)) continue;
    const int w = r.v[2] > 0.5 ? 1 : 0;
    for (int f = 0; f < kFamilies; ++f) {
      if (!is_family(f, {Family::XA, Family::YA, Family::YB, Family::XC, Family::YC})) continue;
      const double ref = r.v[3 + f], v = exact_resistance(static_cast<Family>(f), w, s);
      EXPECT_LE(std::abs(v - ref), 1e-3 * std::abs(ref))
          << family_name(static_cast<Family>(f)) << (w ? "12" : "11") << " s=" << s;
      ++n;
    }
  }
  EXPECT_GT(n, 100);
}

// G, H, M over 2.0001 <= s < 2.5: the aim is 1e-2. The error is measured relative to
// max(|f|, 0.1) because Y12M crosses zero at s ~ 2.001 (all other G, H, M magnitudes
// there are >= 0.1 or their 11-partner is O(1)); the measured worst case is 6e-3
// (docs/hydro.md), the tolerance is the aim.
TEST(ResistanceFunctions, ExactTableNearRangeGHM) {
  const auto rows = read_rows("two_sphere_resistance_exact_lambda1.txt");
  for (const auto& r : rows) {
    const double s = r.v[0];
    if (s < 2.0001 - 1e-12 || s >= 2.5 || asymptotic_row(s)) continue;
    const int w = r.v[2] > 0.5 ? 1 : 0;
    for (int f = 0; f < kFamilies; ++f) {
      if (!is_family(f, {Family::XG, Family::YG, Family::YH, Family::XM, Family::YM, Family::ZM})) continue;
      const double ref = r.v[3 + f], v = exact_resistance(static_cast<Family>(f), w, s);
      EXPECT_LE(std::abs(v - ref), 1e-2 * std::max(std::abs(ref), 0.1))
          << family_name(static_cast<Family>(f)) << (w ? "12" : "11") << " s=" << s;
    }
  }
}

// The reference rows 2.005 <= s <= 2.02 reproduce the docs/model.md near-field asymptotic
// forms (to their printed 6 digits), i.e. they are the O(xi)-truncated forms, not
// exact values. There our series (which keeps the O(xi) terms) may differ by the
// neglected term, O(xi) = O(0.02); we require agreement to 1e-2 for A, B, C.
TEST(ResistanceFunctions, ReferenceRowsNearContactAreTheAsymptoticForms) {
  const auto rows = read_rows("two_sphere_resistance_exact_lambda1.txt");
  int checked = 0;
  for (const auto& r : rows) {
    const double s = r.v[0];
    if (!asymptotic_row(s)) continue;
    const double xi = s - 2, L = std::log(1 / xi);
    const bool b = r.v[2] > 0.5;
    const double ya = b ? -0.273652 - L / 6 : 0.998317 + L / 6;
    const double yb = b ? -0.00162268 + L / 4 + xi * L / 8 : 0.23892 - L / 4 - xi * L / 8;
    EXPECT_NEAR(r.v[4], ya, 2e-6) << "s=" << s;
    EXPECT_NEAR(r.v[5], yb, 2e-6) << "s=" << s;
    for (int f = 0; f < 5; ++f) {
      const double ref = r.v[3 + f], v = exact_resistance(static_cast<Family>(f), b ? 1 : 0, s);
      EXPECT_LE(std::abs(v - ref), 1e-2 * std::abs(ref)) << family_name(static_cast<Family>(f)) << " s=" << s;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// Near-field asymptotic forms of docs/model.md section 3 (Kim & Karrila scaling) at
// xi = 1e-5 and 1e-4, where their neglected O(xi) terms are below 1e-4 relative.
TEST(ResistanceFunctions, NearFieldAsymptoticForms) {
  for (double xi : {1e-5, 1e-4}) {
    const double s = 2 + xi, L = std::log(1 / xi);
    const PairScalars v = exact_resistance(s);
    auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
    const double tol = 2e-4;  // O(xi) neglected terms + 6-digit constants
    EXPECT_LT(rel(v(Family::XA, 0), 0.995419 + 1 / (4 * xi) + 0.225 * L + 0.0267857 * xi * L), tol);
    EXPECT_LT(rel(v(Family::XA, 1), -0.350153 - (1 / (4 * xi) + 0.225 * L + 0.0267857 * xi * L)), tol);
    EXPECT_LT(rel(v(Family::YA, 0), 0.998317 + L / 6), tol);
    EXPECT_LT(rel(v(Family::YA, 1), -0.273652 - L / 6), tol);
    EXPECT_LT(rel(v(Family::YB, 0), 0.23892 - L / 4 - xi * L / 8), tol);
    EXPECT_LT(rel(v(Family::YB, 1), -0.00162268 + L / 4 + xi * L / 8), tol);
    EXPECT_LT(rel(v(Family::XC, 0), 1.0518 - xi * L / 8), tol);
    EXPECT_LT(rel(v(Family::XC, 1), -0.150257 + xi * L / 8), tol);
    EXPECT_LT(rel(v(Family::YC, 0), 0.702834 + L / 5 + 0.188 * xi * L), tol);
    EXPECT_LT(rel(v(Family::YC, 1), -0.027464 + L / 20 + 0.062 * xi * L), tol);
  }
}

// The remainder series really decays: the singular parts were removed with the right
// coefficients (otherwise r_K ~ c_K, i.e. O(1)).
TEST(ResistanceFunctions, RemainderTailIsSmall) {
  for (int f = 0; f < kFamilies; ++f)
    for (int w = 0; w < 2; ++w)
      EXPECT_LT(remainder_tail(static_cast<Family>(f), w), 5e-4) << family_name(static_cast<Family>(f));
}

// Lubrication (d-form) = exact - two-body far field, against the reference d-table.
// Errors measured relative to the exact function (the d-form is a difference).
TEST(ResistanceFunctions, LubricationTable) {
  const auto rows = read_rows("two_sphere_resistance_lubrication_lambda1.txt");
  const auto ex = read_rows("two_sphere_resistance_exact_lambda1.txt");
  ASSERT_EQ(rows.size(), ex.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const double s = rows[i].v[0];
    ASSERT_EQ(s, ex[i].v[0]);
    if (s < 2.001 - 1e-12 || asymptotic_row(s)) continue;  // s < 2.001: next test
    const int w = rows[i].v[2] > 0.5 ? 1 : 0;
    const PairScalars L = lubrication_scalars(s);
    for (int f = 0; f < kFamilies; ++f) {
      const bool abc = f <= static_cast<int>(Family::YC);
      const double tol = s >= 2.5 ? 1e-4 : (abc ? 1e-3 : 1e-2);
      const double scale = s >= 2.5 || abc ? std::abs(ex[i].v[3 + f]) : std::max(std::abs(ex[i].v[3 + f]), 0.1);
      EXPECT_LE(std::abs(L(static_cast<Family>(f), w) - rows[i].v[3 + f]), tol * scale)
          << family_name(static_cast<Family>(f)) << (w ? "12" : "11") << " s=" << s;
    }
  }
}

// For its rows s < 2.001 the reference d-table subtracts the two-body far field taken at
// s = 2.001 (exact - d there equals our two-body far field at 2.001 to 1e-7), a
// property of how the table was generated. We check that reading (so the comparison
// above is not weakened silently) instead of comparing our d-form, which subtracts the
// far field at the true s (that is what makes nothing count twice in the N-body sum).
TEST(ResistanceFunctions, LubricationTableBelow2001UsesFarFieldAt2001) {
  const auto rows = read_rows("two_sphere_resistance_lubrication_lambda1.txt");
  const auto ex = read_rows("two_sphere_resistance_exact_lambda1.txt");
  const PairScalars ff = two_body_far_field_resistance(2.001);
  int n = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].v[0] >= 2.001 - 1e-12) continue;
    const int w = rows[i].v[2] > 0.5 ? 1 : 0;
    for (int f = 0; f < kFamilies; ++f) {
      const double ref_ff = ex[i].v[3 + f] - rows[i].v[3 + f];
      // 8 printed digits of two numbers up to 4e4 (X^A at s = 2.00001): 1e-8 * |exact|.
      EXPECT_NEAR(ref_ff, ff(static_cast<Family>(f), w), 1e-7 * std::max(1.0, std::abs(ex[i].v[3 + f])))
          << family_name(static_cast<Family>(f)) << " s=" << rows[i].v[0];
      ++n;
    }
  }
  EXPECT_EQ(n, 12 * 11);  // 6 separations x (11, 12) x 11 families
}

// docs/model.md section 3: at the cut-off s = 2.0002 the lubrication part has
// X11A = 1250.69, X12A = -1250.68 (quoted to 6 digits: tolerance 1e-5 relative).
TEST(ResistanceFunctions, LubricationAtCutoff) {
  const PairScalars L = lubrication_scalars(2.0002);
  EXPECT_NEAR(L(Family::XA, 0), 1250.69, 1250.69 * 1e-5);
  EXPECT_NEAR(L(Family::XA, 1), -1250.68, 1250.68 * 1e-5);
}

// Two-body far field at large separation: the inverted mobility reproduces the
// method-of-reflections leading terms X12A = -3/(2s), Y12A = -3/(4s) (Kim & Karrila
// 11.3; the O(s^-3) corrections are below 1e-3 relative at s = 50).
TEST(ResistanceFunctions, TwoBodyFarFieldLeadingOrder) {
  const double s = 50;
  const PairScalars R = two_body_far_field_resistance(s);
  EXPECT_NEAR(R(Family::XA, 1), -1.5 / s, 1e-3 * 1.5 / s);
  EXPECT_NEAR(R(Family::YA, 1), -0.75 / s, 1e-3 * 0.75 / s);
  EXPECT_NEAR(R(Family::XA, 0), 1.0, 1e-3);
  // and the exact functions agree with it there (lubrication part negligible)
  const PairScalars E = exact_resistance(s);
  EXPECT_NEAR(E(Family::XA, 1), R(Family::XA, 1), 1e-6);
}

TEST(ResistanceFunctions, BadSeparationIsAnError) {
  EXPECT_THROW(exact_resistance(2.0), shearagg::Error);
  EXPECT_THROW(exact_resistance(std::nan("")), shearagg::Error);
  EXPECT_THROW(exact_resistance(1.5), shearagg::Error);
}

// The tabulated near-field scalars used by StokesianSystem against the direct
// evaluation (an identity up to the interpolation error): 4001 log-spaced gaps
// 1e-6 <= s - 2 <= 20, so node midpoints (where cubic Hermite error peaks) are covered.
// Measured worst: 1.0e-7 of max(|value|, 1e-3), near s = 4.4 where the scalars are
// ~1e-3 while exact and two-body far field are O(1) each, so the direct difference
// itself carries ~1e-10 of round-off. Bound 2e-7 of max(|value|, 1e-3) (the floor is
// 1e-3 of the isolated-sphere value): 500x below the 1e-4 accuracy docs/model.md asks of the
// functions.
TEST(ResistanceFunctions, LubricationTableInterpolation) {
  double worst = 0;
  for (int i = 0; i <= 4000; ++i) {
    const double u = std::log(1e-6) + (std::log(20.0) - std::log(1e-6)) * i / 4000.0;
    const double s = 2.0 + std::exp(u);
    const PairScalars d = lubrication_scalars(s), t = lubrication_scalars_tabulated(s);
    for (size_t k = 0; k < d.v.size(); ++k) {
      const double err = std::abs(t.v[k] - d.v[k]) / std::max(std::abs(d.v[k]), 1e-3);
      worst = std::max(worst, err);
      EXPECT_LE(err, 2e-7) << "scalar " << k << " at s = " << s;
    }
  }
  std::printf("worst relative interpolation error %.2e\n", worst);
  // Outside the table the direct function is used.
  EXPECT_EQ(lubrication_scalars_tabulated(30.0).v, lubrication_scalars(30.0).v);
  EXPECT_THROW(lubrication_scalars_tabulated(2.0), shearagg::Error);
}

namespace {
std::uint64_t bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}
}  // namespace

TEST(ResistanceFunctions, CompiledSeriesAreTheRecurrencesToTheBit) {
  // The library evaluates the coefficient series written out at build time
  // (gen_resistance_table, hexadecimal literals); recomputed here from the recurrences,
  // every number must be the same double, bit for bit (so every resistance value, and
  // every result, is what the library computed when it built the table at run time).
  const SeriesTable fresh = compute_series_table();
  const SeriesTable& built = compiled_series_table();
  std::size_t compared = 0;
  for (int f = 0; f < kFamilies; ++f)
    for (int w = 0; w < 2; ++w) {
      SCOPED_TRACE(std::string(family_name(static_cast<Family>(f))) + (w ? "12" : "11"));
      const FunctionSeries &a = fresh.f[f][w], &b = built.f[f][w];
      EXPECT_EQ(a.parity, b.parity);
      EXPECT_EQ(bits(a.pref), bits(b.pref));
      EXPECT_EQ(bits(a.g1), bits(b.g1));
      EXPECT_EQ(bits(a.g2), bits(b.g2));
      EXPECT_EQ(bits(a.g3), bits(b.g3));
      ASSERT_EQ(a.c.size(), b.c.size());
      ASSERT_EQ(a.r.size(), b.r.size());
      for (std::size_t m = 0; m < a.c.size(); ++m) {
        EXPECT_EQ(bits(a.c[m]), bits(b.c[m])) << "c_" << m << ": " << a.c[m] << " vs " << b.c[m];
        EXPECT_EQ(bits(a.r[m]), bits(b.r[m])) << "r_" << m << ": " << a.r[m] << " vs " << b.r[m];
        ++compared;
      }
    }
  // 20 functions to order K = 100 and the two X^C series to order 200 (c and r each):
  // nothing skipped.
  EXPECT_EQ(compared, 20u * (kSeriesOrder + 1) + 2u * 201);
}
