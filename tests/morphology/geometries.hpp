// Analytic test geometries (units of a, contact spacing 2a) and a random-sticking
// generator for invariance tests and the benchmark.
#pragma once
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "population/aggregate.hpp"

namespace shearagg::morphology::testgeo {

inline void add_bond(Aggregate& a, int p, int q) {
  Bond b;
  b.p = std::min(p, q);
  b.q = std::max(p, q);
  a.bonds.push_back(b);
}

// Straight chain along x: x_k = 2k, bonds (k, k+1).
inline Aggregate chain(int P) {
  Aggregate a;
  a.id = 100 + P;
  for (int k = 0; k < P; ++k) a.x.emplace_back(2.0 * k, 0.0, 0.0);
  for (int k = 0; k + 1 < P; ++k) add_bond(a, k, k + 1);
  return a;
}

// Equilateral triangle of edge 2 in the x-y plane, all three bonds.
inline Aggregate triangle() {
  Aggregate a;
  a.id = 3;
  a.x = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, std::sqrt(3.0), 0)};
  add_bond(a, 0, 1);
  add_bond(a, 1, 2);
  add_bond(a, 0, 2);
  return a;
}

// Regular tetrahedron of edge 2: (+-1,+-1,+-1) with an even number of minus signs,
// scaled by 1/sqrt(2) (edge 2 sqrt(2) -> 2); all six bonds.
inline Aggregate tetrahedron() {
  Aggregate a;
  a.id = 4;
  const double s = 1.0 / std::sqrt(2.0);
  a.x = {Vec3(s, s, s), Vec3(s, -s, -s), Vec3(-s, s, -s), Vec3(-s, -s, s)};
  for (int p = 0; p < 4; ++p)
    for (int q = p + 1; q < 4; ++q) add_bond(a, p, q);
  return a;
}

// 13-particle FCC cluster: a centre and its 12 nearest neighbours (cuboctahedron) at
// (+-sqrt2, +-sqrt2, 0) and permutations, all at distance 2 from the centre. Bonds are
// NOT filled in (tests list them or detect them).
inline Aggregate fcc13() {
  Aggregate a;
  a.id = 13;
  const double r = std::sqrt(2.0);
  a.x.emplace_back(0, 0, 0);
  for (int s1 : {-1, 1})
    for (int s2 : {-1, 1}) {
      a.x.emplace_back(s1 * r, s2 * r, 0);
      a.x.emplace_back(s1 * r, 0, s2 * r);
      a.x.emplace_back(0, s1 * r, s2 * r);
    }
  return a;
}

inline Aggregate sphere() {
  Aggregate a;
  a.id = 1;
  a.x = {Vec3(0.3, -0.2, 5.0)};
  return a;
}

// Random sticking: each new particle touches (distance exactly 2) a uniformly chosen
// existing particle, in a uniformly random direction, and is rejected if closer than
// 2 to any other. Bonds: the (parent, child) pairs, so the bond graph is a tree.
inline Aggregate random_tree(int P, std::uint64_t seed, std::int64_t id = 0) {
  Rng rng(seed, static_cast<std::uint64_t>(P), StreamPurpose::Test);
  Aggregate a;
  a.id = id;
  a.x.emplace_back(0, 0, 0);
  while (a.size() < P) {
    const int k = static_cast<int>(rng.uniform() * a.size());
    const double z = 2.0 * rng.uniform() - 1.0, phi = 2.0 * M_PI * rng.uniform();
    const double s = std::sqrt(1.0 - z * z);
    const Vec3 c = a.x[k] + 2.0 * Vec3(s * std::cos(phi), s * std::sin(phi), z);
    bool ok = true;
    for (int j = 0; j < a.size() && ok; ++j)
      if (j != k && (a.x[j] - c).squaredNorm() < 4.0 * (1.0 + 1e-9)) ok = false;
    if (!ok) continue;
    a.x.push_back(c);
    add_bond(a, k, a.size() - 1);
  }
  return a;
}

}  // namespace shearagg::morphology::testgeo
