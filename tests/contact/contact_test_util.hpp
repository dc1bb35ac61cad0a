// Shared helpers of the contact tests and benchmark: the reference-run model and random
// configurations of particles with JKR contacts and bond springs.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "contact/force_field.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace shearagg::contact::testing {

// docs/model.md table 1: a = 500 nm, gammadot = 10 1/s, mu = 1e-3 Pa s.
inline Units reference_units() { return Units::from_physical(500e-9, 10.0, 1e-3); }

inline ContactModel reference_model(PopulationModel pop = PopulationModel::A, YieldRule yield = YieldRule::Reanchor) {
  ContactParams p = ContactParams::schema_defaults();  // docs/model.md table 1
  p.population = pop;
  p.yield = yield;
  return make_model(p, reference_units());
}

// Unit vector at a random direction.
inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

// A unit rod tilted from `axis` by an angle whose tangential elongation L sin(angle) is `xi`.
inline Vec3 tilted_rod(const Vec3& axis, double xi, double L, std::mt19937_64& rng) {
  Vec3 t = random_unit(rng);
  t = (t - t.dot(axis) * axis).normalized();
  const double s = xi / L;
  return std::sqrt(1.0 - s * s) * axis + s * t;
}

struct Config {
  std::vector<Vec3> x;
  ContactSet contacts;
};

// A random cluster built by attaching particles one at a time to a random existing one at a
// gap drawn in [h_lo, h_hi] (all inside the JKR branch), rejecting positions that come closer
// than min_free_gap to any other particle. With p_loop > 0 a particle is, with that
// probability, placed touching two bonded particles at once (closing a triangle, two bonds).
// Population-B bonds get rods tilted to elongations up to xi_frac * xi_max and torsions up to
// phi_frac * phi_max (random signs).
inline Config random_cluster(const ContactModel& m, int n, std::mt19937_64& rng, double min_free_gap = 0.002,
                             double p_loop = 0.0, double xi_frac = 0.8, double phi_frac = 0.8) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double h_lo = -2.0e-3, h_hi = 0.8 * m.h_po;  // compressed (F ~ 5 F_adh) .. near pull-off
  Config c;
  c.x.push_back(Vec3::Zero());
  std::vector<std::pair<int, int>> bonds;
  auto gap_draw = [&]() { return h_lo + (h_hi - h_lo) * uni(rng); };
  auto free_of_others = [&](const Vec3& y, int skip1, int skip2) {
    for (int k = 0; k < static_cast<int>(c.x.size()); ++k) {
      if (k == skip1 || k == skip2) continue;
      if ((c.x[k] - y).norm() - 2.0 < min_free_gap) return false;
    }
    return true;
  };
  int guard = 0;
  while (static_cast<int>(c.x.size()) < n) {
    SHEARAGG_CHECK(++guard < 1000000, "random_cluster: cannot place particles");
    const bool loop = !bonds.empty() && uni(rng) < p_loop;
    if (loop) {
      const auto [i, j] = bonds[std::uniform_int_distribution<int>(0, int(bonds.size()) - 1)(rng)];
      const Vec3 mid = 0.5 * (c.x[i] + c.x[j]);
      const Vec3 e = (c.x[j] - c.x[i]).normalized();
      const double half = 0.5 * (c.x[j] - c.x[i]).norm();
      // Equal distance r to both: a circle of radius sqrt(r^2 - half^2) about mid.
      const double r = 2.0 + gap_draw();
      if (r <= half) continue;
      Vec3 t = random_unit(rng);
      t = (t - t.dot(e) * e).normalized();
      const Vec3 y = mid + std::sqrt(r * r - half * half) * t;
      if (!free_of_others(y, i, j)) continue;
      c.x.push_back(y);
      const int k = int(c.x.size()) - 1;
      bonds.emplace_back(i, k);
      bonds.emplace_back(j, k);
    } else {
      const int i = std::uniform_int_distribution<int>(0, int(c.x.size()) - 1)(rng);
      const Vec3 y = c.x[i] + (2.0 + gap_draw()) * random_unit(rng);
      if (!free_of_others(y, i, -1)) continue;
      c.x.push_back(y);
      bonds.emplace_back(i, int(c.x.size()) - 1);
    }
  }
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  for (const auto& [i, j] : bonds) {
    ContactPair p;
    p.a = i;
    p.b = j;
    p.has_springs = m.springs;
    if (p.has_springs) {
      const Vec3 nab = (c.x[j] - c.x[i]).normalized();
      p.spring.rod_a = tilted_rod(nab, xi_frac * m.xi_max * uni(rng), m.rod_length, rng);
      p.spring.rod_b = tilted_rod(-nab, xi_frac * m.xi_max * uni(rng), m.rod_length, rng);
      p.spring.torsion = phi_frac * m.phi_max * sym(rng);
    }
    c.contacts.insert(p);
  }
  return c;
}

}  // namespace shearagg::contact::testing
