#include "morphology/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "population/geometry.hpp"

namespace shearagg::morphology {

namespace {
struct Acc {  // Welford's running mean and variance
  std::int64_t n = 0;
  double m = 0.0, m2 = 0.0;
  void add(double v) {
    ++n;
    const double d = v - m;
    m += d / n;
    m2 += d * (v - m);
  }
  double mean() const { return n > 0 ? m : std::nan(""); }
  double sd() const {
    if (n < 2) return n == 1 ? 0.0 : std::nan("");
    return std::sqrt(std::max(0.0, m2 / (n - 1)));
  }
};
}  // namespace

SnapshotStatistics compute_statistics(const std::vector<AggregateMorphology>& m, const StatisticsOptions& opt) {
  if (opt.ar_min_size < 1) fail(ErrorKind::Config, "ar_min_size must be >= 1");
  if (!(opt.ar_bin_width > 0.0) || !std::isfinite(opt.ar_bin_width))
    fail(ErrorKind::Config, "ar_bin_width must be finite and > 0");
  if (m.empty()) fail(ErrorKind::Input, "no aggregates to summarise");
  SnapshotStatistics st;
  st.options = opt;
  // <P>, the monomer and dimer fractions and E27: population/geometry.hpp, as the history has them.
  std::vector<SizeAndRadius> sizes;
  sizes.reserve(m.size());
  for (const auto& a : m) sizes.push_back({a.size, a.outer_radius});
  const PopulationStats ps = population_stats(sizes);
  st.n_aggregates = ps.n_aggregates;
  st.n_particles = ps.n_particles;
  st.max_size = ps.largest;
  st.mean_size = ps.mean_size;
  st.monomer_fraction = ps.monomer_fraction;
  st.dimer_fraction = ps.dimer_fraction;
  st.d32 = ps.d32;
  struct Cls {
    Acc nc, th, ar, rg;
  };
  std::map<int, Cls> cls;
  for (const auto& a : m) {
    Cls& c = cls[a.size];
    c.nc.add(a.mean_coordination);
    if (a.n_chains > 0) c.th.add(a.mean_theta_deg);
    c.ar.add(a.aspect_ratio);
    c.rg.add(a.rg);
    if (a.size >= opt.ar_min_size) st.ar_values.push_back(a.aspect_ratio);
  }
  std::sort(st.ar_values.begin(), st.ar_values.end());
  for (double ar : st.ar_values) {
    // AR >= 1 up to rounding (AR = 2 a1/(a2+a3), a1 largest); clamp the bin index at 0.
    const auto k = static_cast<std::size_t>(std::max(0.0, std::floor((ar - 1.0) / opt.ar_bin_width)));
    if (st.ar_histogram.size() <= k) st.ar_histogram.resize(k + 1, 0);
    ++st.ar_histogram[k];
  }
  for (const auto& [P, c] : cls) {
    SizeClass s;
    s.size = P;
    s.count = c.nc.n;
    s.mean_coordination = c.nc.mean();
    s.sd_coordination = c.nc.sd();
    s.isostatic_coordination = 2.0 * (P - 1) / P;
    s.theta_count = c.th.n;
    s.mean_theta_deg = c.th.mean();
    s.sd_theta_deg = c.th.sd();
    s.mean_aspect_ratio = c.ar.mean();
    s.mean_rg = c.rg.mean();
    st.by_size.push_back(s);
  }
  return st;
}

}  // namespace shearagg::morphology
