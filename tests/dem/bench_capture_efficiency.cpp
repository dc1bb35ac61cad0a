// Study: monomer-monomer capture in shear with the Stokesian DEM. For
// directions phi in the quarter disc (x = r cos phi, y = r sin phi; the other quarters
// follow from the symmetries x -> -x and (y, z) -> (-y, -z) of the flow), the critical
// offset r_c(phi) is found by bisection; the capture efficiency is the captured shear
// flux over the flux through the disc of radius eps R_ij = 2a (eps = 1):
//   E = int sin(phi) r_c^3 dphi / int sin(phi) (2a)^3 dphi   (over 0..pi/2).
// j starts 5 R_ij = 10 a upstream (E7) and every trial lasts the whole E20 duration
// (n_rot of the configuration): a shortened trial (a quarter turn after the straight-line
// arrival time, as in the first version) misses the slow captures at small phi, whose
// partner arrives late, and biased r_c low there (1.867 a against 1.98 a at 5.6 degrees).
// Usage: bench_capture_efficiency [n_phi=8] [bisections=8]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../dem/dem_test_util.hpp"

using namespace shearagg;

int main(int argc, char** argv) {
  const int n_phi = argc > 1 ? std::atoi(argv[1]) : 8;
  const int n_bis = argc > 2 ? std::atoi(argv[2]) : 8;
  const double L = 10.0;
  for (const char* pop : {"A", "B"}) {
    const RunConfig cfg = testing::dem_config(pop);
    auto captured = [&](double r, double phi) {
      const double x0 = r * std::cos(phi), y0 = r * std::sin(phi);
      auto sys = testing::monomer_pair(x0, y0, L, cfg.springs_enabled());
      dem::simulate(sys, testing::pair_duration(y0, L, cfg.dem.n_rot), cfg, dem::DemSettings::from_config(cfg));
      return !sys.bonds.empty();
    };
    double num = 0, den = 0;
    std::printf("population %s\n  phi (rad)  r_c/a\n", pop);
    for (int k = 0; k < n_phi; ++k) {
      const double phi = (k + 0.5) * (M_PI / 2) / n_phi;  // midpoint rule
      double lo = 0.0, hi = 2.0;
      if (captured(hi, phi))
        lo = hi;  // the whole segment is captured
      else
        for (int it = 0; it < n_bis; ++it) {
          const double mid = 0.5 * (lo + hi);
          (captured(mid, phi) ? lo : hi) = mid;
        }
      const double rc = 0.5 * (lo + hi);
      std::printf("  %.4f     %.4f\n", phi, rc);
      num += std::sin(phi) * rc * rc * rc;
      den += std::sin(phi) * 8.0;
    }
    std::printf("  capture efficiency E = %.3f (midpoint rule, %d directions, r_c to 2^-%d of 2a)\n", num / den, n_phi,
                n_bis);
  }
}
