// The mass-size fit (docs/model.md E28): exact recovery without noise, the OLS formulas on a
// hand-computed case, and coverage of the bootstrap intervals on data drawn from a known
// power law with noise (seeded trials); the selection of the fitted aggregates (FitInputs).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "morphology/fit_inputs.hpp"
#include "morphology/fractal_fit.hpp"

namespace sm = shearagg::morphology;
using shearagg::Rng;
using shearagg::StreamPurpose;

// Points (0,0), (1,1), (2,3): mean x = 1, mean y = 4/3, Sxx = 2, Sxy = 3 -> slope 3/2,
// intercept -1/6; residuals 1/6, -1/3, 1/6, SSR = 1/6, residual sd = sqrt(SSR/(n-2)) =
// sqrt(1/6); se(slope) = sd/sqrt(Sxx) = sqrt(1/12); se(intercept) = sd sqrt(1/n + 1/2).
TEST(MorphologyFractalFit, LeastSquaresByHand) {
  const auto f = sm::least_squares({0, 1, 2}, {0, 1, 3});
  EXPECT_NEAR(f.slope, 1.5, 1e-14);
  EXPECT_NEAR(f.intercept, -1.0 / 6.0, 1e-14);
  EXPECT_NEAR(f.residual_sd, std::sqrt(1.0 / 6.0), 1e-14);
  EXPECT_NEAR(f.se_slope, std::sqrt(1.0 / 12.0), 1e-14);
  EXPECT_NEAR(f.se_intercept, std::sqrt(1.0 / 6.0) * std::sqrt(1.0 / 3.0 + 0.5), 1e-14);
  EXPECT_THROW(sm::least_squares({1, 2}, {1, 2}), shearagg::Error);
  EXPECT_THROW(sm::least_squares({1, 1, 1}, {1, 2, 3}), shearagg::Error);
}

// P = k_f (Rg/a)^d_f exactly: OLS in log-log returns d_f and k_f to rounding (1e-12: logs of
// O(10) numbers, ~1e-15 each), zero scatter, and every bootstrap replicate equals the fit.
TEST(MorphologyFractalFit, ExactPowerLaw) {
  std::vector<sm::FitPoint> pts;
  for (int k = 0; k < 40; ++k) {
    const double rg = 1.5 * std::pow(1.07, k);
    pts.push_back({1.3 * std::pow(rg, 1.85), rg, k % 3 == 0 ? "r0" : k % 3 == 1 ? "r1" : "r2"});
  }
  sm::FractalFitOptions o;
  o.n_bootstrap = 200;
  const auto f = sm::fit_fractal(pts, o);
  EXPECT_NEAR(f.d_f, 1.85, 1e-12);
  EXPECT_NEAR(f.k_f, 1.3, 1e-12);
  EXPECT_LT(f.residual_sd, 1e-12);
  EXPECT_EQ(f.n_points, 40u);
  ASSERT_EQ(f.realizations.size(), 3u);
  EXPECT_EQ(f.points_per_realization[0], 14u);
  ASSERT_TRUE(f.d_f_ci_aggregates.available && f.d_f_ci_realizations.available);
  EXPECT_NEAR(f.d_f_ci_aggregates.lo, 1.85, 1e-10);
  EXPECT_NEAR(f.d_f_ci_aggregates.hi, 1.85, 1e-10);
  EXPECT_NEAR(f.k_f_ci_realizations.lo, 1.3, 1e-10);
  EXPECT_NEAR(f.k_f_ci_realizations.hi, 1.3, 1e-10);
}

TEST(MorphologyFractalFit, DeterministicAndOneRealizationHasNoRealizationInterval) {
  std::vector<sm::FitPoint> pts;
  Rng rng(3, 0, StreamPurpose::Test);
  for (int k = 0; k < 50; ++k) {
    const double rg = 2.0 + 6.0 * rng.uniform();
    pts.push_back({std::exp(std::log(1.2) + 1.9 * std::log(rg) + 0.1 * rng.normal()), rg, "only"});
  }
  const auto a = sm::fit_fractal(pts), b = sm::fit_fractal(pts);
  EXPECT_EQ(a.d_f_ci_aggregates.lo, b.d_f_ci_aggregates.lo);  // same seed -> identical
  EXPECT_EQ(a.k_f_ci_aggregates.hi, b.k_f_ci_aggregates.hi);
  EXPECT_FALSE(a.d_f_ci_realizations.available);
  sm::FractalFitOptions other;
  other.seed = 2;
  EXPECT_NE(sm::fit_fractal(pts, other).d_f_ci_aggregates.lo, a.d_f_ci_aggregates.lo);
}

TEST(MorphologyFractalFit, BadPointsAreErrors) {
  std::vector<sm::FitPoint> pts = {{8, 2, ""}, {9, 2.2, ""}, {10, 0.0, ""}};
  try {
    sm::fit_fractal(pts);
    FAIL();
  } catch (const shearagg::Error& e) {
    EXPECT_EQ(e.kind(), shearagg::ErrorKind::Input);
  }
  pts[2].rg = std::nan("");
  EXPECT_THROW(sm::fit_fractal(pts), shearagg::Error);
}

// Coverage, bootstrap over aggregates. 200 seeded trials; each: n = 150 aggregates with
// ln(Rg/a) uniform on [ln 2, ln 10] and ln P = ln 1.3 + 1.8 ln(Rg/a) + N(0, 0.15^2)
// (independent points, the situation the aggregate bootstrap assumes). The nominal coverage
// is 0.95 (percentile bootstrap of OLS: about 0.94 at this n). Bound 0.88: 3.6 binomial
// standard deviations (sqrt(0.94*0.06/200) = 0.017) below 0.94, so a correct interval fails
// this with probability < 1e-3, while an interval of half the right width (coverage ~0.68)
// fails it certainly. The mean width must also be within 25 % of the normal-theory width
// 2 * 1.96 * se (an interval that is simply too wide would pass the coverage check).
TEST(MorphologyFractalFit, AggregateBootstrapCoversTrueValues) {
  const double df0 = 1.8, kf0 = 1.3, sigma = 0.15;
  int cover_df = 0, cover_kf = 0;
  const int trials = 200;
  double width_ratio = 0.0;
  for (int t = 0; t < trials; ++t) {
    Rng rng(2024, static_cast<std::uint64_t>(t), StreamPurpose::Test);
    std::vector<sm::FitPoint> pts;
    for (int i = 0; i < 150; ++i) {
      const double rg = std::exp(std::log(2.0) + (std::log(10.0) - std::log(2.0)) * rng.uniform());
      pts.push_back({std::exp(std::log(kf0) + df0 * std::log(rg) + sigma * rng.normal()), rg, "r"});
    }
    sm::FractalFitOptions o;
    o.n_bootstrap = 400;
    o.seed = 77 + t;
    const auto f = sm::fit_fractal(pts, o);
    cover_df += f.d_f_ci_aggregates.lo <= df0 && df0 <= f.d_f_ci_aggregates.hi;
    cover_kf += f.k_f_ci_aggregates.lo <= kf0 && kf0 <= f.k_f_ci_aggregates.hi;
    width_ratio += (f.d_f_ci_aggregates.hi - f.d_f_ci_aggregates.lo) / (2 * 1.96 * f.se_d_f);
  }
  EXPECT_GE(cover_df, 0.88 * trials) << cover_df;
  EXPECT_GE(cover_kf, 0.88 * trials) << cover_kf;
  EXPECT_NEAR(width_ratio / trials, 1.0, 0.25);
}

// Coverage, bootstrap over realizations. 100 trials of G = 12 realizations x 40 aggregates;
// each realization has its own offsets, N(0, 0.15^2) in ln k_f and N(0, 0.1^2) in d_f, on top
// of N(0, 0.1^2) per aggregate, so points are correlated within a realization and only the
// realization bootstrap accounts for it. The true values are the centres of the offset
// distributions. A percentile cluster bootstrap with 12 clusters under-covers somewhat
// (observed 0.90 here); bound 0.78 is about 3.5 binomial sd (0.03 for 100 trials) below.
TEST(MorphologyFractalFit, RealizationBootstrapCoversTrueValues) {
  const double df0 = 2.1, kf0 = 1.1;
  int cover_df = 0, cover_kf = 0, cover_agg = 0;
  double wr = 0.0, wa = 0.0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    Rng rng(99, static_cast<std::uint64_t>(t), StreamPurpose::Test);
    std::vector<sm::FitPoint> pts;
    for (int g = 0; g < 12; ++g) {
      const double off = 0.15 * rng.normal();
      const double slope_off = 0.1 * rng.normal();
      for (int i = 0; i < 40; ++i) {
        const double lrg = std::log(2.0) + 1.5 * rng.uniform();
        pts.push_back({std::exp(std::log(kf0) + off + (df0 + slope_off) * lrg + 0.1 * rng.normal()), std::exp(lrg),
                       "g" + std::to_string(g)});
      }
    }
    sm::FractalFitOptions o;
    o.n_bootstrap = 300;
    o.seed = 5 + t;
    const auto f = sm::fit_fractal(pts, o);
    ASSERT_TRUE(f.d_f_ci_realizations.available);
    cover_df += f.d_f_ci_realizations.lo <= df0 && df0 <= f.d_f_ci_realizations.hi;
    cover_kf += f.k_f_ci_realizations.lo <= kf0 && kf0 <= f.k_f_ci_realizations.hi;
    wr += f.d_f_ci_realizations.hi - f.d_f_ci_realizations.lo;
    wa += f.d_f_ci_aggregates.hi - f.d_f_ci_aggregates.lo;
    cover_agg += f.d_f_ci_aggregates.lo <= df0 && df0 <= f.d_f_ci_aggregates.hi;
  }
  EXPECT_GE(cover_df, 0.78 * trials) << cover_df;
  EXPECT_GE(cover_kf, 0.78 * trials) << cover_kf;
  // Correlated points: the realization interval must be clearly wider than the aggregate one
  // (observed ratio about 1.4 at these settings) and cover at least as often.
  EXPECT_GT(wr, 1.2 * wa) << wr / trials << " vs " << wa / trials;
  EXPECT_GE(cover_df, cover_agg);
}

// ---- FitInputs: the selection of the fitted aggregates (docs/morphology.md section 5).

namespace {
std::vector<sm::FitAggregate> sizes(std::initializer_list<int> ps, std::int64_t first_id = 0) {
  std::vector<sm::FitAggregate> v;
  for (int P : ps) v.push_back({first_id++, P, 0.8 * std::sqrt(P), std::sqrt(0.64 * P + 0.6)});
  return v;
}
}  // namespace

// By hand: sets at events 100, 150, 200 of two realizations; --every 100 keeps 100 and 200,
// --min-size 8 keeps P >= 8: 2 + 1 + 1 = 4 points, in (realization, event, id) order
// whatever the order of the calls; n_used counts them per set; --rg sphere takes Rg_sphere.
TEST(MorphologyFitInputs, SelectsBySizeAndEventInCanonicalOrder) {
  auto fill = [](sm::FitInputs& in, bool reversed) {
    std::vector<std::function<void()>> calls = {
        [&] {
          in.add("a.csv", "B", "r1", 100, sizes({3, 8, 12}));
        },
        [&] {
          in.add("b.csv", "B", "r1", 150, sizes({20, 30}));
        },
        [&] {
          in.add("c.csv", "B", "r2", 200, sizes({9, 2}, 5));
        },
        [&] {
          in.add("d.csv", "", "r1", 200, sizes({1, 40}));
        },
    };
    if (reversed) std::reverse(calls.begin(), calls.end());
    for (auto& c : calls) c();
  };
  sm::FitSelectionOptions o;  // min_size 8, every 100, point Rg
  sm::FitInputs fwd(o), rev(o);
  fill(fwd, false);
  fill(rev, true);
  const auto a = fwd.points(), b = rev.points();
  ASSERT_EQ(a.points.size(), 4u);
  const std::vector<double> P = {8, 12, 40, 9};  // r1/100 (ids 1, 2), r1/200, r2/200
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(a.points[k].size, P[k]);
    EXPECT_EQ(a.points[k].size, b.points[k].size);
    EXPECT_EQ(a.points[k].rg, 0.8 * std::sqrt(P[k]));
  }
  ASSERT_EQ(a.inputs.size(), 4u);  // every set is listed, used or not
  EXPECT_EQ(a.inputs[0].path, "a.csv");
  EXPECT_EQ(a.inputs[0].n_used, 2u);
  EXPECT_EQ(a.inputs[1].path, "b.csv");
  EXPECT_EQ(a.inputs[1].n_used, 0u);
  EXPECT_EQ(a.inputs[2].path, "d.csv");
  EXPECT_EQ(a.inputs[3].path, "c.csv");
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(a.inputs[k].path, b.inputs[k].path);
  o.rg_definition = "sphere";
  sm::FitInputs sph(o);
  fill(sph, false);
  EXPECT_EQ(sph.points().points[0].rg, std::sqrt(0.64 * 8 + 0.6));
}

TEST(MorphologyFitInputs, DuplicatesMixedPopulationsAndTooFewAreErrors) {
  auto kind = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const shearagg::Error& e) {
      return e.kind();
    }
    return shearagg::ErrorKind::Internal;  // no error
  };
  using shearagg::ErrorKind;
  sm::FitSelectionOptions o;
  {
    sm::FitInputs in(o);  // one (realization, event) from two files
    in.add("a.csv", "A", "r", 100, sizes({8, 9, 10}));
    EXPECT_EQ(kind([&] { in.add("b.h5", "A", "r", 100, sizes({8})); }), ErrorKind::Mismatch);
  }
  {
    sm::FitInputs in(o);  // unknown event while every > 0
    EXPECT_EQ(kind([&] { in.add("t.txt", "", "r", -1, sizes({8})); }), ErrorKind::Mismatch);
  }
  {
    sm::FitInputs in(o);
    in.add("a.csv", "A", "r", 100, sizes({8, 9, 10}));
    in.add("b.csv", "B", "r", 200, sizes({8, 9, 10}));
    EXPECT_EQ(kind([&] { in.points(); }), ErrorKind::Mismatch);
  }
  {
    sm::FitInputs in(o);  // two aggregates with P >= 8 only
    in.add("a.csv", "A", "r", 100, sizes({8, 9, 3}));
    EXPECT_EQ(kind([&] { in.points(); }), ErrorKind::Input);
  }
  {
    sm::FitInputs in(o);  // P >= 2 with Rg = 0
    auto v = sizes({8, 9, 10});
    v[1].rg = 0.0;
    in.add("a.csv", "A", "r", 100, v);
    EXPECT_EQ(kind([&] { in.points(); }), ErrorKind::Input);
  }
}
