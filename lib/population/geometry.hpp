// Geometry of one aggregate and the population statistics (docs/model.md E1 and E27),
// the one home of both: the Monte Carlo (pair frequencies, history table) and the
// morphology analysis (lib/morphology) use these. Internal units (lengths in units of a).
#pragma once
#include <cstdint>
#include <vector>

#include "population/aggregate.hpp"

namespace shearagg {

// Equal masses; the origin for no particles.
Vec3 centre_of_mass(const std::vector<Vec3>& x);
Vec3 centre_of_mass(const Aggregate& a);
// E1: R = max_k |x_k - x_cm| + a (a = 1 internally). A monomer has R = 1.
double outer_radius(const std::vector<Vec3>& x, const Vec3& cm);
double outer_radius(const Aggregate& a);

struct PopulationStats {
  std::int64_t n_aggregates = 0;
  std::int64_t n_particles = 0;
  double mean_size = 0;         // <P>: number average of primary particles per aggregate
  double d32 = 0;               // E27: 2 sum R^3 / sum R^2 (units of a)
  double monomer_fraction = 0;  // number fraction of aggregates with P = 1
  double dimer_fraction = 0;    // number fraction with P = 2
  int largest = 0;              // largest P
};
// E27 and the number statistics of aggregates given by their size P and outer radius R
// (E1); all zero for none.
struct SizeAndRadius {
  int size = 0;
  double outer_radius = 0;
};
PopulationStats population_stats(const std::vector<SizeAndRadius>& aggs);
PopulationStats population_stats(const std::vector<Aggregate>& aggs);

// Rigid motions of an aggregate (positions and, for bonds with springs, the rods).
void translate(Aggregate& a, const Vec3& d);
void rotate_about_com(Aggregate& a, const Eigen::Matrix3d& R);

}  // namespace shearagg
