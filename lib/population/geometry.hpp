// Geometry of one aggregate and the population statistics that the history table
// records (docs/model.md E1 and E27). Internal units (lengths in units of a).
#pragma once
#include <vector>

#include "population/aggregate.hpp"

namespace shearagg {

Vec3 centre_of_mass(const Aggregate& a);
// E1: R = max_k |x_k - x_cm| + a (a = 1 internally). A monomer has R = 1.
double outer_radius(const Aggregate& a);

struct PopulationStats {
  double mean_size = 0;         // <P>: number average of primary particles per aggregate
  double d32 = 0;               // E27: 2 sum R^3 / sum R^2 (units of a)
  double monomer_fraction = 0;  // number fraction of aggregates with P = 1
  double dimer_fraction = 0;    // number fraction with P = 2
  int largest = 0;              // largest P
};
PopulationStats population_stats(const std::vector<Aggregate>& aggs);

// Rigid motions of an aggregate (positions and, for bonds with springs, the rods).
void translate(Aggregate& a, const Vec3& d);
void rotate_about_com(Aggregate& a, const Eigen::Matrix3d& R);

}  // namespace shearagg
