// Exact checks of the Monte Carlo (docs/model.md section 2): first waiting time,
// offset distribution E7, pair choice E5-E6. Goodness-of-fit tests with fixed seeds;
// each states its significance level. With fixed seeds the tests are
// deterministic; the significance says how unlikely a failure of a correct
// sampler would be for an arbitrary seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/config.hpp"
#include "core/rng.hpp"
#include "mc/monte_carlo.hpp"
#include "population/geometry.hpp"

using namespace shearagg;

namespace {

RunConfig config_with(nlohmann::json extra) {
  nlohmann::json d = {{"config_version", 1}, {"dem", {{"model", "ballistic"}}}};
  if (extra.is_object()) d.merge_patch(extra);
  return parse_config(d, "test");
}

// One-sample Kolmogorov-Smirnov statistic against a CDF.
template <class Cdf>
double ks_statistic(std::vector<double> v, Cdf cdf) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const double f = cdf(v[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}
// Asymptotic KS critical value at significance 0.001: 1.95/sqrt(n).
double ks_critical(size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

}  // namespace

TEST(MonteCarlo, TotalFrequencyOfMonodisperseStartIsExact) {
  const RunConfig cfg = config_with({{"system", {{"n0", 50}}}});
  const Population pop = mc::initial_population(cfg);
  const mc::PairRates rates(pop.aggregates, mc::Kernel::from_config(cfg), pop.delta_v);
  // docs/model.md section 2: f_tot = N0(N0-1)/2 (4/3) gammadot (2a)^3 / DeltaV, eps = 1.
  const double n0 = 50;
  const double expected = n0 * (n0 - 1) / 2 * (4.0 / 3.0) * 8.0 / pop.delta_v;
  EXPECT_NEAR(rates.total(), expected, 1e-12 * expected);
  // DeltaV = N0 (4/3) pi a^3 / phi.
  EXPECT_NEAR(pop.delta_v, n0 * 4.0 / 3.0 * M_PI / 1e-4, 1e-9 * pop.delta_v);
}

TEST(MonteCarlo, MeanFirstWaitingTimeIsPiOver4N0Minus1GammadotPhi) {
  // docs/model.md section 2: <dt_1> = pi / (4 (N0 - 1) gammadot phi), internal gammadot = 1.
  const int n0 = 100;
  const double phi = 1e-4;
  const int runs = 20000;
  double sum = 0, sum2 = 0;
  const RunConfig cfg = config_with({{"system", {{"n0", n0}, {"volume_fraction", phi}}}});
  Population pop = mc::initial_population(cfg);
  for (int s = 0; s < runs; ++s) {
    pop.seed = static_cast<std::uint64_t>(s);  // independent realizations: one stream per seed
    const Event e = mc::schedule_event(pop, cfg);
    sum += e.waiting_time;
    sum2 += e.waiting_time * e.waiting_time;
  }
  const double mean = sum / runs;
  const double sd = std::sqrt(sum2 / runs - mean * mean);
  const double expected = M_PI / (4.0 * (n0 - 1) * phi);
  // Exponential: sd = mean; 4 standard errors (two-sided significance 6e-5).
  EXPECT_NEAR(mean, expected, 4.0 * expected / std::sqrt(runs));
  EXPECT_NEAR(sd / mean, 1.0, 0.05);  // exponential law: coefficient of variation 1 (3.5 sigma at n=20000)
}

TEST(MonteCarlo, WaitingTimesAreExponentialKS) {
  Rng rng(11, 0, StreamPurpose::Test);
  std::vector<double> v;
  const double f = 2.5;
  for (int k = 0; k < 20000; ++k) v.push_back(mc::waiting_time(f, rng.uniform()));
  EXPECT_LT(ks_statistic(v, [&](double t) { return 1 - std::exp(-f * t); }), ks_critical(v.size()));
}

TEST(MonteCarlo, OffsetFollowsTheShearFluxThroughTheDisc) {
  // E7: accepted (x, y) have density proportional to |y| on the disc of radius rho.
  // In polar coordinates (x = r cos t, y = r sin t) the density is r^2 |sin t| dr dt,
  // so (r/rho)^3 and cos t are independent and uniform on [0,1] and [-1,1]
  // (derived by hand from the E7 construction). KS tests at significance 0.001.
  Rng rng(5, 0, StreamPurpose::Test);
  const double rho = 1.7, Rij = 3.4;
  std::vector<double> r3, ct, x_over_rho;
  int up = 0, n = 40000;
  for (int k = 0; k < n; ++k) {
    const Vec3 o = mc::sample_offset(rho, Rij, 5.0, rng);
    const double r = std::hypot(o.x(), o.y());
    ASSERT_LE(r, rho * (1 + 1e-15));
    // Upstream: z0 = -sign(y) 5 R_ij, so the flow u = y e_z carries j towards i.
    ASSERT_DOUBLE_EQ(o.z(), (o.y() >= 0 ? -1.0 : 1.0) * 5.0 * Rij);
    r3.push_back(std::pow(r / rho, 3));
    ct.push_back(o.x() / r);
    x_over_rho.push_back(o.x() / rho);
    up += o.y() > 0;
  }
  EXPECT_LT(ks_statistic(r3, [](double u) { return u; }), ks_critical(r3.size()));
  EXPECT_LT(ks_statistic(ct, [](double c) { return (c + 1) / 2; }), ks_critical(ct.size()));
  // Marginal of x: density (3/4)(1 - s^2) on s = x/rho in [-1, 1] -> CDF (2 + 3s - s^3)/4.
  EXPECT_LT(ks_statistic(x_over_rho, [](double s) { return (2 + 3 * s - s * s * s) / 4; }),
            ks_critical(x_over_rho.size()));
  // Sign of y: binomial(n, 1/2); 4 sigma.
  EXPECT_NEAR(up, n / 2.0, 4 * std::sqrt(n / 4.0));
}

TEST(MonteCarlo, PairChoiceIsProportionalToFrequencyChiSquare) {
  // A polydisperse population: monomers, dimers, trimers (E2 with both eps values).
  std::vector<Aggregate> aggs;
  for (int k = 0; k < 6; ++k) {
    Aggregate a;
    a.id = k;
    const int p = 1 + k % 3;
    for (int m = 0; m < p; ++m) a.x.emplace_back(2.0 * m, 0.0, 0.0);
    aggs.push_back(a);
  }
  const RunConfig cfg = config_with({});
  const mc::PairRates rates(aggs, mc::Kernel::from_config(cfg), 1e4);
  const int n = static_cast<int>(aggs.size());
  std::vector<double> expected;
  std::vector<int> count(static_cast<size_t>(n * n), 0);
  Rng rng(3, 0, StreamPurpose::Test);
  const int draws = 200000;
  for (int k = 0; k < draws; ++k) {
    auto [i, j] = rates.choose(rng.uniform());
    ASSERT_LT(i, j);
    ++count[static_cast<size_t>(i * n + j)];
  }
  double chi2 = 0;
  int cells = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double e = draws * rates.rate(i, j) / rates.total();
      chi2 += std::pow(count[static_cast<size_t>(i * n + j)] - e, 2) / e;
      ++cells;
    }
  // 15 cells -> 14 degrees of freedom; chi-square critical value at 0.001 is 36.12.
  EXPECT_EQ(cells, 15);
  EXPECT_LT(chi2, 36.12);
  // E2 by hand for one pair: monomer (R=1) with dimer (R=2): eps = 0.5.
  EXPECT_NEAR(rates.rate(0, 1), 4.0 / 3.0 * 0.125 * 27.0 / 1e4, 1e-15);
  // Two monomers (ids 0 and 3): eps = 1, R_ij = 2.
  EXPECT_NEAR(rates.rate(0, 3), 4.0 / 3.0 * 8.0 / 1e4, 1e-15);
}

TEST(MonteCarlo, EventIsAPureFunctionOfSeedAndIndex) {
  const RunConfig cfg = config_with({{"seed", 42}, {"system", {{"n0", 30}}}});
  Population pop = mc::initial_population(cfg);
  const Event a = mc::schedule_event(pop, cfg), b = mc::schedule_event(pop, cfg);
  EXPECT_EQ(a.id_i, b.id_i);
  EXPECT_EQ(a.id_j, b.id_j);
  EXPECT_EQ(a.waiting_time, b.waiting_time);
  EXPECT_EQ(a.offset, b.offset);
  pop.next_event = 1;
  const Event c = mc::schedule_event(pop, cfg);
  EXPECT_NE(a.waiting_time, c.waiting_time);
}

TEST(MonteCarlo, DoublingBelowThreeQuartersClonesEverything) {
  const RunConfig cfg = config_with({{"system", {{"n0", 8}}}});
  Population pop = mc::initial_population(cfg);
  // Build 5 aggregates from 8 monomers (5 < 0.75*8 = 6): sizes 4,1,1,1,1.
  pop.aggregates.resize(5);
  pop.aggregates[0].x = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(4, 0, 0), Vec3(6, 0, 0)};
  pop.aggregates[0].bonds = {{0, 1}, {1, 2}, {2, 3}};
  pop.next_event = 4;
  const double dv = pop.delta_v;
  const double conc_before = pop.aggregates.size() / dv;
  Population before = pop;
  ASSERT_TRUE(mc::maybe_double(pop, 0.75));
  EXPECT_DOUBLE_EQ(pop.delta_v, 2 * dv);
  ASSERT_EQ(pop.aggregates.size(), 10u);
  EXPECT_DOUBLE_EQ(pop.aggregates.size() / pop.delta_v, conc_before);  // concentrations unchanged
  for (size_t k = 0; k < 5; ++k) {
    const Aggregate& o = pop.aggregates[k];
    const Aggregate& c = pop.aggregates[k + 5];
    EXPECT_EQ(c.x, o.x);
    EXPECT_EQ(c.bonds.size(), o.bonds.size());
    EXPECT_EQ(c.clone_of, o.id);
    EXPECT_NE(c.id, o.id);
    EXPECT_EQ(o.id, before.aggregates[k].id);
  }
  EXPECT_EQ(pop.doubling_events, std::vector<std::int64_t>{3});
  // Not below the threshold: nothing happens (10 >= 6).
  EXPECT_FALSE(mc::maybe_double(pop, 0.75));
}
