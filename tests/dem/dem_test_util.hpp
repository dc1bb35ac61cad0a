// Helpers for the DEM tests: configurations and hand-built encounter systems.
#pragma once
#include <cmath>
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"
#include "dem/encounter_system.hpp"
#include "dem/stokesian_dem.hpp"

namespace shearagg::testing {

inline RunConfig dem_config(const std::string& population, nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json d = {{"config_version", 1}, {"population", population}};
  d.merge_patch(extra);
  return parse_config(d, "test");
}

// Two aggregates given as particle lists (internal units); bonds within each from a
// distance criterion (centre distance <= 2 + 1e-9: touching, as built here).
inline dem::EncounterSystem make_system(const std::vector<Vec3>& xi, const std::vector<Vec3>& xj, bool springs) {
  dem::EncounterSystem s;
  s.id_i = 0;
  s.id_j = 1;
  s.n_i = static_cast<int>(xi.size());
  s.n_j = static_cast<int>(xj.size());
  for (const auto& x : xi) {
    s.x.push_back(x);
    s.origin.push_back(0);
  }
  for (const auto& x : xj) {
    s.x.push_back(x);
    s.origin.push_back(1);
  }
  for (int p = 0; p < s.size(); ++p)
    for (int q = p + 1; q < s.size(); ++q)
      if (s.origin[p] == s.origin[q] && (s.x[q] - s.x[p]).norm() <= 2.0 + 1e-9)
        s.bonds.push_back(dem::new_bond(s.x, p, q, springs));
  return s;
}

// The benches' and the reference cases' placement of j relative to i (E7): inside the
// cross-section at (0.2, 0.35) R_ij, 5 R_ij upstream.
// A bench's integrator argument: a configuration name or a development one
// (core/settings.hpp); Error(Usage) naming them otherwise.
inline DemIntegrator integrator_from_name(const std::string& name) {
  if (const auto v = setting_from_name_or_development<DemIntegrator>(name)) return *v;
  std::string all;
  for (const auto& [v, n] : SettingNames<DemIntegrator>::names) all += std::string(all.empty() ? "" : ", ") + n;
  for (const auto& [v, n] : SettingNames<DemIntegrator>::development) all += std::string(", ") + n;
  fail(ErrorKind::Usage, "unknown integrator '" + name + "' (" + all + ")");
}

inline Vec3 bench_offset(double R_ij) { return Vec3(0.2 * R_ij, 0.35 * R_ij, -5 * R_ij); }

inline double gap(const dem::EncounterSystem& s, int a, int b) { return (s.x[b] - s.x[a]).norm() - 2.0; }

// Monomer j released upstream at (x0, y0, -sign(y0) L) of monomer i at the origin;
// simulated for the time to travel L - 2 at speed |y0| plus n_rot rotations.
inline dem::EncounterSystem monomer_pair(double x0, double y0, double L, bool springs) {
  return make_system({Vec3::Zero()}, {Vec3(x0, y0, (y0 >= 0 ? -1.0 : 1.0) * L)}, springs);
}
inline double pair_duration(double y0, double L, double n_rot) { return (L - 2.0) / std::abs(y0) + 4 * M_PI * n_rot; }

}  // namespace shearagg::testing

#include "core/rng.hpp"

namespace shearagg::testing {
// A random connected cluster of n touching spheres (centre distance exactly 2),
// grown by sticking each new sphere to a random member in a random direction
// without overlaps; centre of mass at the origin. Deterministic in `seed`.
inline std::vector<Vec3> random_cluster(int n, std::uint64_t seed) {
  Rng rng(seed, 0, StreamPurpose::Test);
  std::vector<Vec3> x{Vec3::Zero()};
  while (static_cast<int>(x.size()) < n) {
    const Vec3& base = x[static_cast<size_t>(rng.uniform() * x.size())];
    const double cz = 2 * rng.uniform() - 1, ph = 2 * M_PI * rng.uniform();
    const double sz = std::sqrt(1 - cz * cz);
    const Vec3 c = base + 2.0 * Vec3(sz * std::cos(ph), sz * std::sin(ph), cz);
    bool ok = true;
    for (const auto& y : x) ok = ok && (y - c).norm() >= 2.0 - 1e-12;
    if (ok) x.push_back(c);
  }
  Vec3 m = Vec3::Zero();
  for (const auto& y : x) m += y;
  m /= n;
  for (auto& y : x) y -= m;
  return x;
}
}  // namespace shearagg::testing
