#include "population/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace shearagg {

Vec3 centre_of_mass(const std::vector<Vec3>& x) {
  Vec3 c = Vec3::Zero();
  for (const auto& p : x) c += p;
  return x.empty() ? c : Vec3(c / static_cast<double>(x.size()));
}

Vec3 centre_of_mass(const Aggregate& a) { return centre_of_mass(a.x); }

double outer_radius(const std::vector<Vec3>& x, const Vec3& cm) {
  double r = 0;
  for (const auto& p : x) r = std::max(r, (p - cm).norm());
  return r + 1.0;  // E1
}

double outer_radius(const Aggregate& a) { return outer_radius(a.x, centre_of_mass(a)); }

PopulationStats population_stats(const std::vector<SizeAndRadius>& aggs) {
  PopulationStats s;
  if (aggs.empty()) return s;
  double r2 = 0, r3 = 0;
  std::int64_t mono = 0, di = 0;
  for (const auto& a : aggs) {
    s.n_particles += a.size;
    const double R = a.outer_radius;
    r2 += R * R;
    r3 += R * R * R;
    mono += a.size == 1;
    di += a.size == 2;
    s.largest = std::max(s.largest, a.size);
  }
  s.n_aggregates = static_cast<std::int64_t>(aggs.size());
  const double na = static_cast<double>(aggs.size());
  s.mean_size = static_cast<double>(s.n_particles) / na;
  s.d32 = 2.0 * r3 / r2;  // E27
  s.monomer_fraction = static_cast<double>(mono) / na;
  s.dimer_fraction = static_cast<double>(di) / na;
  return s;
}

PopulationStats population_stats(const std::vector<Aggregate>& aggs) {
  std::vector<SizeAndRadius> sr;
  sr.reserve(aggs.size());
  for (const auto& a : aggs) sr.push_back({a.size(), outer_radius(a)});
  return population_stats(sr);
}

void translate(Aggregate& a, const Vec3& d) {
  for (auto& x : a.x) x += d;
}

void rotate_about_com(Aggregate& a, const Eigen::Matrix3d& R) {
  const Vec3 c = centre_of_mass(a);
  for (auto& x : a.x) x = c + R * (x - c);
  for (auto& b : a.bonds) {
    if (!b.has_springs) continue;
    b.rod_p = R * b.rod_p;
    b.rod_q = R * b.rod_q;
  }
}

}  // namespace shearagg
