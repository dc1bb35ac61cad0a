// The default (implicit ROS2) integrator against the published explicit scheme
// (explicit Euler, dt = min(dt_b, dt_opt), E19) on the same encounters (issue 5).
// The reference needs ~1e6 steps per 1/gammadot, so the encounters are shortened:
// the partner starts 0.2-0.5 a from contact instead of 5 R_ij upstream, and the
// encounter lasts 0.6/gammadot instead of E20 (approach, contact, JKR relaxation, the
// start of the tumble). Measured (2026-12-12): max |dx| 5e-5 .. 1.1e-3 a, identical
// bonded graphs, 1500-5500x fewer steps (docs/dem.md has the full table).
// Also: time-step (tolerance) convergence of the default integrator.
#include <gtest/gtest.h>

#include <cstdio>

#include "dem_test_util.hpp"

using namespace shearagg;
using namespace shearagg::testing;

namespace {

struct Case {
  const char* name;
  std::vector<Vec3> xi, xj;
};

// Population B's springs act only between bonded particles, so B adds to A only where
// a bond forms; the grazing pass (no contact) is run for A alone.
std::vector<Case> cases(bool springs) {
  std::vector<Case> c = {
      {"monomer-monomer head-on", {Vec3::Zero()}, {Vec3(0.0, 0.6, -2.0)}},
      {"monomer-dimer", {Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.4, 0.8, -3.1)}},
  };
  if (!springs) c.push_back({"monomer-monomer grazing", {Vec3::Zero()}, {Vec3(1.3, 0.9, -1.9)}});
  return c;
}

std::vector<std::pair<int, int>> graph(const dem::EncounterSystem& s) {
  std::vector<std::pair<int, int>> g;
  for (const auto& b : s.bonds) g.emplace_back(b.p, b.q);
  std::sort(g.begin(), g.end());
  return g;
}

double max_distance(const dem::EncounterSystem& a, const dem::EncounterSystem& b) {
  double d = 0;
  for (int k = 0; k < a.size(); ++k) d = std::max(d, (a.x[k] - b.x[k]).norm());
  return d;
}

}  // namespace

TEST(DemAgreement, ImplicitMatchesTheExplicitReferenceOnShortenedEncounters) {
  const double duration = 0.6;
  for (const char* pop : {"A", "B"}) {
    const RunConfig cfg = dem_config(pop);
    for (const auto& c : cases(cfg.springs_enabled())) {
      auto ref = make_system(c.xi, c.xj, cfg.springs_enabled());
      auto imp = ref;
      dem::DemSettings se = dem::DemSettings::from_config(cfg);
      se.integrator = "explicit-paper";
      const auto rr = dem::simulate(ref, duration, cfg, se);
      const auto ri = dem::simulate(imp, duration, cfg, dem::DemSettings::from_config(cfg));
      const double d = max_distance(ref, imp);
      std::printf("%s %-26s explicit %9lld steps, implicit %6lld steps (%.0fx fewer), bonds %zu/%zu, max |dx| %.2e a\n",
                  pop, c.name, static_cast<long long>(rr.steps), static_cast<long long>(ri.steps),
                  static_cast<double>(rr.steps) / ri.steps, ref.bonds.size(), imp.bonds.size(), d);
      EXPECT_EQ(graph(ref), graph(imp)) << pop << " " << c.name << ": bonded graphs differ";
      // Aim of issue 5: final positions within 1e-2 a.
      EXPECT_LT(d, 1e-2) << pop << " " << c.name;
      EXPECT_GT(static_cast<double>(rr.steps) / ri.steps, 1000.0) << "at least 1000x fewer steps";
    }
  }
}

TEST(DemAgreement, DefaultIntegratorConvergesWithTheTolerance) {
  // Monomer onto a dimer, 1/gammadot after release 1.1 a from contact; the solution at
  // tol = 1e-7 is the yardstick. The deviation must shrink with the tolerance
  // (measured: 0.42, 0.076, 0.010, 0.0013 a at 1e-3 .. 1e-6: about first order).
  const RunConfig cfg = dem_config("B");
  auto base = make_system({Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.4, 0.8, -3.8)}, true);
  auto run = [&](double tol) {
    auto s = base;
    dem::DemSettings st = dem::DemSettings::from_config(cfg);
    st.tol = tol;
    dem::simulate(s, 6.0, cfg, st);
    return s;
  };
  const auto best = run(1e-7);
  double prev = 1e9;
  for (double tol : {1e-3, 1e-4, 1e-5, 1e-6}) {
    const auto s = run(tol);
    const double d = max_distance(s, best);
    std::printf("tol %.0e: max |dx| vs tol 1e-7: %.3e a, bonds %zu\n", tol, d, s.bonds.size());
    EXPECT_EQ(graph(s), graph(best)) << "tol " << tol;
    EXPECT_LT(d, prev) << "no convergence at tol " << tol;
    prev = d;
    // At the default tolerance: 1.0e-2 a measured; 2e-2 a allows for platform round-off
    // in the step-size sequence (the deviation is the phase of the tumble).
    if (tol == cfg.dem.rel_tol) {
      EXPECT_LT(d, 2e-2);
    }
  }
}
