#include "morphology/fractal_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace shearagg::morphology {

namespace {

// Stream purposes of the bootstrap (distinct from the simulation's, core/rng.hpp).
constexpr auto kBootAggregates = StreamPurpose::BootstrapAggregates;
constexpr auto kBootRealizations = StreamPurpose::BootstrapRealizations;

// Unbiased integer in [0, n) by rejection (platform independent, unlike std:: distributions).
std::size_t bounded(Rng& r, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t v;
  do v = r.next();
  while (v >= limit);
  return static_cast<std::size_t>(v % n);
}

std::optional<LineFit> try_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 3) return std::nullopt;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  // Degenerate: all x equal (relative to their magnitude).
  if (!(sxx > 1e-24 * std::max(1.0, mx * mx) * n)) return std::nullopt;
  LineFit f;
  f.n = n;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  // Residuals summed directly (syy - slope sxy cancels badly when the fit is nearly exact).
  double ssr = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = y[i] - f.intercept - f.slope * x[i];
    ssr += e * e;
  }
  f.residual_sd = std::sqrt(ssr / (n - 2));
  f.r_squared = syy > 0.0 ? 1.0 - ssr / syy : 1.0;
  f.se_slope = f.residual_sd / std::sqrt(sxx);
  f.se_intercept = f.residual_sd * std::sqrt(1.0 / n + mx * mx / sxx);
  return f;
}

void percentile_interval(std::vector<double> v, double conf, Interval& out) {
  std::sort(v.begin(), v.end());
  out.available = !v.empty();
  if (!out.available) return;
  out.lo = quantile_sorted(v, 0.5 * (1.0 - conf));
  out.hi = quantile_sorted(v, 1.0 - 0.5 * (1.0 - conf));
}

}  // namespace

double quantile_sorted(const std::vector<double>& s, double q) {
  SHEARAGG_CHECK(!s.empty(), "quantile of an empty sample");
  const double h = (s.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - lo) * (s[hi] - s[lo]);
}

LineFit least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  SHEARAGG_CHECK(x.size() == y.size(), "x and y differ in length");
  if (x.size() < 3)
    fail(ErrorKind::Numerical, "least squares needs at least 3 points, got " + std::to_string(x.size()));
  auto f = try_fit(x, y);
  if (!f) fail(ErrorKind::Numerical, "least squares is degenerate: all abscissae are equal");
  return *f;
}

FractalFit fit_fractal(const std::vector<FitPoint>& pts, const FractalFitOptions& opt) {
  if (opt.n_bootstrap < 1) fail(ErrorKind::Config, "n_bootstrap must be >= 1");
  if (!(opt.confidence > 0.0 && opt.confidence < 1.0)) fail(ErrorKind::Config, "confidence must be in (0, 1)");
  const std::size_t n = pts.size();
  std::vector<double> x(n), y(n);
  std::map<std::string, std::vector<std::size_t>> groups;  // sorted labels: deterministic
  for (std::size_t i = 0; i < n; ++i) {
    const FitPoint& p = pts[i];
    if (!(std::isfinite(p.size) && p.size > 0.0 && std::isfinite(p.rg) && p.rg > 0.0))
      fail(ErrorKind::Input, "fit point " + std::to_string(i) + " (realization '" + p.realization +
                                 "') needs finite P > 0 and Rg > 0 (P = 1 has Rg = 0: raise the minimum size)");
    x[i] = std::log(p.rg);  // E28 in log form: ln P = ln k_f + d_f ln(Rg/a)
    y[i] = std::log(p.size);
    groups[p.realization].push_back(i);
  }
  const LineFit f = least_squares(x, y);
  FractalFit out;
  out.options = opt;
  out.n_points = n;
  for (const auto& [label, idx] : groups) {
    out.realizations.push_back(label);
    out.points_per_realization.push_back(idx.size());
  }
  out.d_f = f.slope;
  out.ln_k_f = f.intercept;
  out.k_f = std::exp(f.intercept);
  out.residual_sd = f.residual_sd;
  out.r_squared = f.r_squared;
  out.se_d_f = f.se_slope;
  out.se_ln_k_f = f.se_intercept;

  std::vector<double> bx, by;
  // One percentile bootstrap: `resample(r)` fills bx, by from replicate b's stream.
  auto bootstrap = [&](StreamPurpose purpose, Interval& d_f_ci, Interval& k_f_ci, auto resample) {
    std::vector<double> df, lk;
    std::int64_t skipped = 0;
    for (int b = 0; b < opt.n_bootstrap; ++b) {
      Rng r(opt.seed, static_cast<std::uint64_t>(b), purpose);
      resample(r);
      if (auto g = try_fit(bx, by)) {
        df.push_back(g->slope);
        lk.push_back(g->intercept);
      } else {
        ++skipped;
      }
    }
    percentile_interval(df, opt.confidence, d_f_ci);
    percentile_interval(lk, opt.confidence, k_f_ci);
    d_f_ci.replicates_used = k_f_ci.replicates_used = static_cast<std::int64_t>(df.size());
    d_f_ci.replicates_skipped = k_f_ci.replicates_skipped = skipped;
  };
  // Bootstrap over aggregates: n points drawn with replacement from all points.
  bootstrap(kBootAggregates, out.d_f_ci_aggregates, out.k_f_ci_aggregates, [&](Rng& r) {
    bx.resize(n);
    by.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = bounded(r, n);
      bx[i] = x[k];
      by[i] = y[k];
    }
  });
  // Bootstrap over realizations: G whole realizations drawn with replacement, pooled.
  const std::size_t G = groups.size();
  if (G >= 2) {
    std::vector<const std::vector<std::size_t>*> gi;
    for (const auto& kv : groups) gi.push_back(&kv.second);
    bootstrap(kBootRealizations, out.d_f_ci_realizations, out.k_f_ci_realizations, [&](Rng& r) {
      bx.clear();
      by.clear();
      for (std::size_t g = 0; g < G; ++g)
        for (std::size_t k : *gi[bounded(r, G)]) {
          bx.push_back(x[k]);
          by.push_back(y[k]);
        }
    });
  }
  // k_f = exp(ln k_f) is monotonic, so its percentile interval is exp of ln k_f's.
  for (Interval* iv : {&out.k_f_ci_aggregates, &out.k_f_ci_realizations})
    if (iv->available) {
      iv->lo = std::exp(iv->lo);
      iv->hi = std::exp(iv->hi);
    }
  return out;
}

}  // namespace shearagg::morphology
