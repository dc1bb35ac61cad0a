// Mass-size law P = k_f (Rg/a)^d_f (E28), fitted by ordinary least squares of
// ln P = ln k_f + d_f ln(Rg/a), with percentile-bootstrap confidence intervals over
// aggregates and over realizations (deterministic: seeded counter-based streams).
// docs/morphology.md, "fit-fractal".
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace shearagg::morphology {

struct FitPoint {
  double size = 0.0;        // P
  double rg = 0.0;          // Rg/a (> 0)
  std::string realization;  // group label for the realization bootstrap
};

struct LineFit {
  std::size_t n = 0;
  double slope = 0.0, intercept = 0.0;
  double residual_sd = 0.0;  // sqrt(SSR / (n - 2))
  double r_squared = 0.0;
  double se_slope = 0.0, se_intercept = 0.0;  // classical OLS standard errors
};

// OLS of y on x (centred sums). Error(Numerical) if n < 3 or all x are equal.
LineFit least_squares(const std::vector<double>& x, const std::vector<double>& y);

struct FractalFitOptions {
  int n_bootstrap = 2000;    // replicates per bootstrap
  std::uint64_t seed = 1;    // bootstrap seed
  double confidence = 0.95;  // central percentile interval
};

struct Interval {
  double lo = 0.0, hi = 0.0;
  bool available = false;  // false: not computable (e.g. one realization)
  std::int64_t replicates_used = 0;
  std::int64_t replicates_skipped = 0;  // degenerate resamples (all Rg equal)
};

struct FractalFit {
  std::size_t n_points = 0;
  std::vector<std::string> realizations;  // sorted labels
  std::vector<std::size_t> points_per_realization;
  double d_f = 0.0, k_f = 0.0, ln_k_f = 0.0;
  double residual_sd = 0.0;  // scatter of ln P about the fit, sqrt(SSR/(n-2))
  double r_squared = 0.0;
  double se_d_f = 0.0, se_ln_k_f = 0.0;               // OLS standard errors (assume independent points)
  Interval d_f_ci_aggregates, k_f_ci_aggregates;      // resampling aggregates
  Interval d_f_ci_realizations, k_f_ci_realizations;  // resampling whole realizations
  FractalFitOptions options;
};

// Error(Input) for non-positive or non-finite P or Rg, Error(Config) for bad options,
// Error(Numerical) for fewer than 3 points or all Rg equal.
FractalFit fit_fractal(const std::vector<FitPoint>& pts, const FractalFitOptions& opt = {});

// Percentile (linear interpolation between order statistics, "type 7") of sorted values.
double quantile_sorted(const std::vector<double>& sorted, double q);

}  // namespace shearagg::morphology
