// The default (implicit ROS2) integrator against the published explicit scheme
// (explicit Euler, dt = min(dt_b, dt_opt), E19) on the same encounters:
// monomer-monomer head-on and grazing, monomer-dimer, dimer-dimer, a nine-particle
// cluster with a monomer, populations A and B. The reference needs ~1e6 steps per
// 1/gammadot, so the encounters are shortened: the partner starts 0.2-0.5 a from
// contact instead of 5 R_ij upstream, and the encounter lasts 0.6/gammadot instead of
// E20 (approach, contact, JKR relaxation, the start of the tumble). Measured
// (2026-12-12): max |dx| 1.5e-5 .. 3.6e-4 a, identical bonded graphs, 708-9677x fewer
// steps (docs/dem.md has the table).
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
  bool forms_contact = true;  // i and j bond within the shortened encounter (checked)
};

// Population B's springs act only between bonded particles, so B adds to A only where
// a bond forms; the grazing pass (no contact) is run for A alone.
// A monomer released at (x0, y0, z) upstream of `xi`, z the first position (scanning
// downstream from far away) where its gap to some particle of xi falls below `gap`.
std::vector<Vec3> monomer_near(const std::vector<Vec3>& xi, double x0, double y0, double gap) {
  for (double z = -30.0; z < 30.0; z += 1e-3) {
    const Vec3 p(x0, y0, z);
    for (const auto& q : xi)
      if ((p - q).norm() - 2.0 < gap) return {p};
  }
  return {};
}

std::vector<Case> cases(bool springs) {
  const std::vector<Vec3> cluster = random_cluster(9, 11);
  std::vector<Case> c = {
      {"monomer-monomer head-on", {Vec3::Zero()}, {Vec3(0.0, 0.6, -2.0)}},
      {"monomer-dimer", {Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.4, 0.8, -3.1)}},
      {"dimer-dimer", {Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(-0.6, 0.9, -3.0), Vec3(1.4, 0.9, -3.0)}},
      {"cluster9-monomer", cluster, monomer_near(cluster, 1.0, 1.0, 0.3)},
  };
  if (!springs) c.push_back({"monomer-monomer grazing", {Vec3::Zero()}, {Vec3(1.3, 0.9, -1.9)}, false});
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
      se.integrator = DemIntegrator::ExplicitPaper;
      const auto rr = dem::simulate(ref, duration, cfg, se);
      const auto ri = dem::simulate(imp, duration, cfg, dem::DemSettings::from_config(cfg));
      const double d = max_distance(ref, imp);
      std::printf("%s %-26s explicit %9lld steps, implicit %6lld steps (%.0fx fewer), bonds %zu/%zu, max |dx| %.2e a\n",
                  pop, c.name, static_cast<long long>(rr.steps), static_cast<long long>(ri.steps),
                  static_cast<double>(rr.steps) / ri.steps, ref.bonds.size(), imp.bonds.size(), d);
      EXPECT_EQ(graph(ref), graph(imp)) << pop << " " << c.name << ": bonded graphs differ";
      int cross = 0;  // bonds between i and j in the reference
      for (const auto& b : ref.bonds) cross += (b.p < ref.n_i) != (b.q < ref.n_i) ? 1 : 0;
      EXPECT_EQ(cross > 0, c.forms_contact) << pop << " " << c.name << ": the case does not test what it names";
      // The aim: final positions within 1e-2 a (docs/dem.md).
      EXPECT_LT(d, 1e-2) << pop << " " << c.name;
      // The aim of >= 1000x fewer steps is for whole encounters (bench_dem_encounter: 1868-11806x,
      // docs/performance.md). These 0.6/gammadot windows are all transient (the JKR
      // relaxation of contacts built at gap 0, capture, a new bond), where the implicit
      // steps are shortest: measured 708-9677x; required 500x.
      EXPECT_GT(static_cast<double>(rr.steps) / ri.steps, 500.0) << "at least 500x fewer steps";
    }
  }
}

TEST(DemAgreement, DefaultIntegratorConvergesWithTheTolerance) {
  // Monomer onto a dimer, 1/gammadot after release 1.1 a from contact; the solution at
  // tol = 1e-7 is the yardstick. The deviation must shrink with the tolerance
  // (measured 2026-12-21, spring lag correction and f 0.005: 0.072, 0.014, 1.5e-3,
  // 9.4e-5 a at 1e-3 .. 1e-6; before them 0.085, 0.0092, 9.4e-4, 1.5e-4 a).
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
    // At the default tolerance: 1.5e-3 a measured (9.4e-4 before the lag correction);
    // 5e-3 a allows for platform round-off in the step-size sequence (the deviation is
    // the phase of the tumble).
    if (tol == cfg.dem.abs_tol) {
      EXPECT_LT(d, 5e-3);
    }
  }
}

// The lag correction of ROS2's embedded solution (DemSettings::spring_lag_correction,
// docs/dem.md "The embedded solution on spring modes"): a population-B random tree of
// 20 particles tumbling alone for 2/gammadot, far field exact at every evaluation so
// that only the error control differs. Yardstick: the uncorrected estimate at tol 1e-7.
// The correction must take fewer steps for an error of the same order: it removes a
// term of the estimate, not of the solution. Measured 2026-12-21: 674 steps and 2.3e-4 a
// corrected, 903 steps and 8.4e-5 a uncorrected. Bounds: at most 0.8x the steps
// (a correction with the wrong sign or switched off gives 1x or more), and at most 4x
// the deviation (the steps are 1.34x longer and the deviation is the phase of the
// tumble, which grows faster than the step: 2.7x measured; a correction much too large
// makes the estimate lose the spring modes and the steps run away). 2.3e-4 a over
// 2/gammadot is far inside the default's band (1e-2 a at N = 50, docs/dem.md).
TEST(DemAgreement, SpringLagCorrectionTakesFewerStepsForTheSameError) {
  const RunConfig cfg = dem_config("B", {{"hydrodynamics", {{"far_field_refresh", 0.0}}}});
  auto base = make_system(random_cluster(20, 5), {Vec3(0, 0, -40)}, true);
  auto run = [&](bool lag, double tol, std::int64_t* steps) {
    auto s = base;
    dem::DemSettings st = dem::DemSettings::from_config(cfg);
    st.tol = tol;
    st.spring_lag_correction = lag;
    st.yield_tol_factor = st.run_in_tol_factor = 1;
    const dem::DemReport rep = dem::simulate(s, 2.0, cfg, st);
    if (steps) *steps = rep.steps;
    return s;
  };
  const auto best = run(false, 1e-7, nullptr);
  std::int64_t n_lag = 0, n_plain = 0;
  const auto with = run(true, 1e-5, &n_lag);
  const auto without = run(false, 1e-5, &n_plain);
  const double d_lag = max_distance(with, best), d_plain = max_distance(without, best);
  std::printf("tol 1e-5: corrected %lld steps, %.3e a; uncorrected %lld steps, %.3e a\n",
              static_cast<long long>(n_lag), d_lag, static_cast<long long>(n_plain), d_plain);
  EXPECT_EQ(graph(with), graph(best));
  EXPECT_LT(static_cast<double>(n_lag), 0.8 * static_cast<double>(n_plain));
  EXPECT_LT(d_lag, 4.0 * d_plain + 1e-5);
}

// The third-order W-method (ROS34PW2, in development: DemSettings only) converges to the
// solution of the default method, an independent integrator: monomer onto a dimer as
// above, far field exact at every evaluation (far_field_refresh 0) so that only the
// integrators differ, one tolerance throughout. Yardstick: ROS2 at tol 1e-8. The
// deviation must shrink with the tolerance (measured 2026-12-18 with the stage points
// projected on the bond lengths). The stage treatment is what this checks: with the
// ROS2 linearization at straight stage points instead (project_stage_chords false)
// the same runs end 0.196, 2.5e-2 and 4.2e-3 a away, and the last bound fails.
TEST(DemAgreement, ThirdOrderMethodConvergesToTheDefaultMethodsSolution) {
  const RunConfig cfg = dem_config("B", {{"hydrodynamics", {{"far_field_refresh", 0.0}}}});
  auto base = make_system({Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.4, 0.8, -3.8)}, true);
  auto run = [&](DemIntegrator integrator, double tol) {
    auto s = base;
    dem::DemSettings st = dem::DemSettings::from_config(cfg);
    st.integrator = integrator;
    st.tol = tol;
    st.yield_tol_factor = st.run_in_tol_factor = 1;
    dem::simulate(s, 6.0, cfg, st);
    return s;
  };
  const auto best = run(DemIntegrator::Implicit, 1e-8);
  double prev = 1e9;
  for (double tol : {1e-4, 1e-5, 1e-6}) {
    const auto s = run(DemIntegrator::ImplicitRos34pw2, tol);
    const double d = max_distance(s, best);
    std::printf("ROS34PW2 tol %.0e: max |dx| vs ROS2 at tol 1e-8: %.3e a, bonds %zu\n", tol, d, s.bonds.size());
    EXPECT_EQ(graph(s), graph(best)) << "tol " << tol;
    // Measured 1.09e-2, 1.61e-3, 2.46e-4 a: 6.6-6.8x per decade of tol (the default
    // method: 9-10x, docs/dem.md). At least 4x per decade, and 1e-3 a at tol 1e-6.
    EXPECT_LT(4 * d, prev) << "too slow a convergence at tol " << tol;
    prev = d;
  }
  EXPECT_LT(prev, 1e-3);
}
