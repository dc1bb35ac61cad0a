// An ensemble of Monte Carlo runs with the verification kernels (constant, sum,
// product; mc.kernel, with the 'merge' stand-in outcome) against the analytic
// solutions of Smoluchowski's equation quoted in docs/model.md section 2.
// Concentrations are compared as c/c0 with c0 = N0/DeltaV_0, so sub-volume
// doublings (which keep concentrations) are part of what is tested.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "core/config.hpp"
#include "dem/ballistic.hpp"
#include "dem/encounter_system.hpp"
#include "mc/monte_carlo.hpp"

using namespace shearagg;

namespace {

struct Observed {
  double n_total;             // c/c0 of all aggregates
  std::map<int, double> n_k;  // c_k/c0 by size
};

// Runs one MC realization to dimensionless time tau = K0 c0 t and returns c/c0.
Observed run_to(const std::string& kernel, double tau, int n0, std::uint64_t seed) {
  nlohmann::json d = {{"config_version", 1},
                      {"seed", seed},
                      {"system", {{"n0", n0}}},
                      {"mc", {{"kernel", kernel}, {"kernel_coefficient", 1e-15}}},
                      {"dem", {{"model", "merge"}}}};
  const RunConfig cfg = parse_config(d, "test");
  Population pop = mc::initial_population(cfg);
  const double c0 = n0 / pop.delta_v;
  const double k0 = mc::Kernel::from_config(cfg).k0;
  const double t_end = tau / (k0 * c0);
  for (;;) {
    const Event ev = mc::schedule_event(pop, cfg);
    if (ev.time_after > t_end) break;  // the state just before this event is the state at t_end
    EncounterResult r = dem::resolve_merge(dem::place_pair(pop, ev, cfg), ev, cfg);
    mc::apply_encounter(pop, ev, r, cfg);
  }
  Observed o{0, {}};
  for (const auto& a : pop.aggregates) {
    o.n_total += 1.0 / pop.delta_v / c0;
    o.n_k[a.size()] += 1.0 / pop.delta_v / c0;
  }
  return o;
}

struct Stat {
  double mean = 0, sem = 0;
};

template <class F>
Stat ensemble(int runs, F f) {
  double s = 0, s2 = 0;
  for (int r = 0; r < runs; ++r) {
    const double v = f(r);
    s += v;
    s2 += v * v;
  }
  Stat st;
  st.mean = s / runs;
  st.sem = std::sqrt(std::max(0.0, s2 / runs - st.mean * st.mean) / (runs - 1));
  return st;
}

// Tolerance: 4 standard errors of the ensemble mean (two-sided 6e-5 for a
// Gaussian) plus the finite-population bias of the MC, which draws from N(N-1)/2
// pairs where the mean-field equation has N^2/2: relative O(1/N_a) with
// N_a >= 0.75 N0 / 2 between doublings, bounded here by 2/N0 of the value.
void expect_match(const Stat& s, double exact, int n0, const std::string& what) {
  const double tol = 4 * s.sem + 2.0 / n0 * exact;
  if (std::getenv("SHEARAGG_VERBOSE"))
    std::printf("%s: %.5f +- %.5f exact %.5f tol %.5f\n", what.c_str(), s.mean, s.sem, exact, tol);
  EXPECT_NEAR(s.mean, exact, tol) << what << ": mean " << s.mean << " +- " << s.sem;
}

constexpr int kN0 = 200;
constexpr int kRuns = 30;

}  // namespace

TEST(Smoluchowski, ConstantKernel) {
  for (double tau : {1.0, 3.0}) {
    std::vector<Observed> obs;
    for (int r = 0; r < kRuns; ++r) obs.push_back(run_to("constant", tau, kN0, 100 + r));
    // N/N0 = 2/(2 + tau); n_k/N0 = 4 tau^(k-1) / (tau + 2)^(k+1).
    expect_match(ensemble(kRuns, [&](int r) { return obs[r].n_total; }), 2 / (2 + tau), kN0, "N/N0");
    for (int k = 1; k <= 3; ++k)
      expect_match(ensemble(kRuns, [&](int r) { return obs[r].n_k[k]; }),
                   4 * std::pow(tau, k - 1) / std::pow(tau + 2, k + 1), kN0, "n_" + std::to_string(k));
  }
}

TEST(Smoluchowski, SumKernel) {
  const double tau = 1.0;
  std::vector<Observed> obs;
  for (int r = 0; r < kRuns; ++r) obs.push_back(run_to("sum", tau, kN0, 200 + r));
  // N/N0 = exp(-tau); n_k/N0 = (1-T)(kT)^(k-1) exp(-kT)/k!, T = 1 - exp(-tau).
  expect_match(ensemble(kRuns, [&](int r) { return obs[r].n_total; }), std::exp(-tau), kN0, "N/N0");
  const double T = 1 - std::exp(-tau);
  for (int k = 1; k <= 3; ++k)
    expect_match(ensemble(kRuns, [&](int r) { return obs[r].n_k[k]; }),
                 (1 - T) * std::pow(k * T, k - 1) * std::exp(-k * T) / std::tgamma(k + 1.0), kN0,
                 "n_" + std::to_string(k));
}

TEST(Smoluchowski, ProductKernelBeforeGelation) {
  const double tau = 0.5;  // gelation at tau = 1
  std::vector<Observed> obs;
  for (int r = 0; r < kRuns; ++r) obs.push_back(run_to("product", tau, kN0, 300 + r));
  // n_k/N0 = k^(k-3) tau^(k-1) exp(-k tau) / (k-1)!.
  for (int k = 1; k <= 3; ++k)
    expect_match(ensemble(kRuns, [&](int r) { return obs[r].n_k[k]; }),
                 std::pow(k, k - 3) * std::pow(tau, k - 1) * std::exp(-k * tau) / std::tgamma(k), kN0,
                 "n_" + std::to_string(k));
  // Before gelation the number of clusters is N/N0 = 1 - tau/2.
  expect_match(ensemble(kRuns, [&](int r) { return obs[r].n_total; }), 1 - tau / 2, kN0, "N/N0");
}
