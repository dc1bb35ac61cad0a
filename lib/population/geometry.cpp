#include "population/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace shearagg {

Vec3 centre_of_mass(const Aggregate& a) {
  Vec3 c = Vec3::Zero();
  for (const auto& x : a.x) c += x;
  return a.x.empty() ? c : Vec3(c / static_cast<double>(a.x.size()));
}

double outer_radius(const Aggregate& a) {
  const Vec3 c = centre_of_mass(a);
  double r = 0;
  for (const auto& x : a.x) r = std::max(r, (x - c).norm());
  return r + 1.0;
}

PopulationStats population_stats(const std::vector<Aggregate>& aggs) {
  PopulationStats s;
  if (aggs.empty()) return s;
  double n = 0, r2 = 0, r3 = 0;
  int mono = 0, di = 0;
  for (const auto& a : aggs) {
    n += a.size();
    const double R = outer_radius(a);
    r2 += R * R;
    r3 += R * R * R;
    mono += a.size() == 1;
    di += a.size() == 2;
    s.largest = std::max(s.largest, a.size());
  }
  const double na = static_cast<double>(aggs.size());
  s.mean_size = n / na;
  s.d32 = 2.0 * r3 / r2;
  s.monomer_fraction = mono / na;
  s.dimer_fraction = di / na;
  return s;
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
