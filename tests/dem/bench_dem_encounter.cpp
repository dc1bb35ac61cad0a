// Benchmark: wall time and step count of one full encounter (E20 duration)
// with the default integrator, for N = 2, ~10 and ~50 particles, populations A and B,
// and the explicit reference (E19) timed over a measured fraction and extrapolated.
// Usage: bench_dem_encounter [max_particles=60] [tol=config default] [n_rot=8] [min_particles=0] [fraction=1] [reference=1]
// reference=0 times the explicit reference over 1e-4/gammadot only (for profiling the default).
// fraction < 1 simulates that fraction of the E20 duration with the implicit integrator and
// extrapolates its steps and wall time linearly (marked with ~ in the table).
// Prints a Markdown table (docs/performance.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../dem/dem_test_util.hpp"
#include "population/geometry.hpp"

using namespace shearagg;

int main(int argc, char** argv) {
  const int max_n = argc > 1 ? std::atoi(argv[1]) : 60;
  const double n_rot = argc > 3 ? std::atof(argv[3]) : 8.0;
  const int min_n = argc > 4 ? std::atoi(argv[4]) : 0;
  const double fraction = argc > 5 ? std::atof(argv[5]) : 1.0;
  const bool with_reference = argc > 6 ? std::atoi(argv[6]) != 0 : true;
  struct Case {
    int ni, nj;
  };
  const Case cases[] = {{1, 1}, {9, 1}, {5, 5}, {45, 5}, {90, 10}};
  std::printf(
      "| population | N (i + j) | outcome | implicit steps | implicit wall (s) | explicit steps/unit time | explicit s "
      "per unit time | explicit projected steps | explicit projected wall (s) | step ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* pop : {"A", "B"}) {
    for (const auto& c : cases) {
      if (c.ni + c.nj > max_n || c.ni + c.nj < min_n) continue;
      const RunConfig cfg = testing::dem_config(pop);
      dem::DemSettings s = dem::DemSettings::from_config(cfg);
      if (argc > 2) s.tol = std::atof(argv[2]);
      auto ci = testing::random_cluster(c.ni, 11), cj = testing::random_cluster(c.nj, 12);
      Aggregate ai, aj;
      ai.x = ci;
      aj.x = cj;
      const double R = outer_radius(ai) + outer_radius(aj);
      // E7 placement: offset inside the cross-section, 5 R_ij upstream.
      const Vec3 off = testing::bench_offset(R);
      for (auto& p : cj) p += off;
      auto base = testing::make_system(ci, cj, cfg.springs_enabled());
      Event ev;
      ev.offset = off;
      ev.radius_i = outer_radius(ai);
      ev.radius_j = outer_radius(aj);
      const double duration = dem::encounter_duration(ev, n_rot);
      auto sys = base;
      const auto rep = dem::simulate(sys, fraction * duration, cfg, s);
      std::fprintf(stderr, "%s %d+%d: %s\n", pop, c.ni, c.nj, rep.to_json().dump().c_str());
      std::string oc;
      dem::split_components(sys, &oc);
      // Explicit reference over 0.02/gammadot from the start (far approach: E19's c = 5
      // regime and dt_b), extrapolated to the whole duration at the same rate; near
      // contact E19 can only be slower, so the projection is a lower bound.
      auto ref = base;
      dem::DemSettings se = s;
      se.integrator = DemIntegrator::ExplicitPaper;
      const double frac_t = with_reference ? 0.02 : 1e-4;
      const auto t0 = std::chrono::steady_clock::now();
      const auto rr = dem::simulate(ref, frac_t, cfg, se);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double steps_per_t = rr.steps / frac_t, wall_per_t = wall / frac_t;
      const double steps = rep.steps / fraction, wall_imp = rep.wall_seconds / fraction;
      const char* mark = fraction < 1 ? "~" : "";
      std::printf("| %s | %d (%d + %d) | %s | %s%.0f | %s%.2f | %.3g | %.3g | %.3g | %.3g | %s%.0f |\n", pop,
                  c.ni + c.nj, c.ni, c.nj, fraction < 1 ? "(partial)" : oc.c_str(), mark, steps, mark, wall_imp,
                  steps_per_t, wall_per_t, steps_per_t * duration, wall_per_t * duration, mark,
                  steps_per_t * duration / steps);
      std::fflush(stdout);
    }
  }
}
