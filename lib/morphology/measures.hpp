// Per-aggregate morphology (docs/model.md section 6): outer radius (E1, from
// population/geometry.hpp), radius of gyration
// (E21, point masses; plus the variant with the sphere self-term), coordination, trimer
// angles (E22) and the inertia-equivalent ellipsoid (E23-E26). All lengths in units of
// the primary radius a (internal length unit, core/units.hpp). docs/morphology.md.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "population/aggregate.hpp"
#include "population/geometry.hpp"

namespace shearagg::morphology {

// Geometric validation and the bond criterion for imported geometry (docs/morphology.md,
// "Validation" and "Bond criterion").
struct GeometryOptions {
  // Two centres closer than 2a(1 - max_overlap) are an input error ("overlap beyond the
  // stated bound"). 0.05 (0.1 a of interpenetration) is far beyond any JKR contact of the
  // reference parameters (|h| < 2 nm = 0.004 a) and tolerates rounded coordinates.
  double max_overlap = 0.05;
  // Imported geometry without stored contacts: particles p, q are bonded when
  // |x_p - x_q| <= 2a(1 + bond_tol). Stored bonds longer than that are an input error.
  double bond_tol = 0.01;
};

struct AggregateMorphology {
  std::int64_t id = -1;
  int size = 0;                       // P, number of primary particles
  double outer_radius = 0.0;          // R = max |x_k - x_cm| + a (E1)
  double rg = 0.0;                    // E21: sqrt((1/P) sum |x_k - x_cm|^2), point masses
  double rg_sphere = 0.0;             // sqrt(rg^2 + (3/5) a^2): spheres' own inertia included
  int n_bonds = 0;                    // n_b, bonded pairs
  double mean_coordination = 0.0;     // <n_c> = 2 n_b / P
  std::int64_t n_chains = 0;          // bonded chains a-c-b (c bonded to a and b)
  double mean_theta_deg = 0.0;        // <theta> over the chains (E22), degrees; NaN if none
  std::array<double, 3> semi_axes{};  // a1 >= a2 >= a3 of the inertia ellipsoid (E23-E26)
  double aspect_ratio = 1.0;          // AR = 2 a1 / (a2 + a3)
  int n_components = 1;               // connected components of the bond graph
};

// Pairs found by one proximity scan of the centres (sweep along x).
struct PairScan {
  std::vector<Bond> bonds;             // pairs with distance <= 2(1 + bond_tol), sorted (p, q)
  bool has_overlap = false;            // a pair closer than 2(1 - max_overlap) exists
  int overlap_p = -1, overlap_q = -1;  // the first such pair in (p, q) order
  double overlap_distance = 0.0;
};

// Scans all pairs closer than max(2(1 + bond_tol), 2(1 - max_overlap)). O(P log P + pairs
// inside the sweep window). Coordinates must be finite.
PairScan scan_pairs(const std::vector<Vec3>& x, const GeometryOptions& opt, bool want_bonds);

// Bond detection for imported geometry (docs/morphology.md, "Bond criterion").
std::vector<Bond> detect_bonds(const std::vector<Vec3>& x, double bond_tol);

// ---- One function per measure (lengths in units of a, equal masses; docs/model.md section 6).
// The checks and measures that analyze_aggregate combines, in the order it applies them.

// Error(Input) "<context>: ..." for an empty aggregate or a non-finite coordinate.
void check_particles(const Aggregate& agg, const std::string& context);
// The stored bonds as sorted (p < q) pairs; Error(Input) for an invalid or repeated pair or
// a bond longer than 2a(1 + bond_tol).
std::vector<std::pair<int, int>> checked_bond_pairs(const Aggregate& agg, const GeometryOptions& opt,
                                                    const std::string& context);
// Error(Input) if two centres are closer than 2a(1 - max_overlap).
void check_overlap(const Aggregate& agg, const GeometryOptions& opt, const std::string& context);

// The centre of mass and the outer radius (E1) are population/geometry.hpp's
// (shearagg::centre_of_mass, shearagg::outer_radius), shared with the Monte Carlo.
double mean_square_radius(const std::vector<Vec3>& x, const Vec3& cm);  // (1/P) sum |x_k - x_cm|^2
double radius_of_gyration(double mean_square);                          // E21: point masses
double radius_of_gyration_sphere(double mean_square);                   // sqrt(Rg^2 + (3/5) a^2)

// Bond graph in CSR form: the neighbours of k are nbr[start[k] .. start[k+1]), increasing.
struct BondGraph {
  std::vector<int> start, nbr;
};
BondGraph bond_graph(int P, const std::vector<std::pair<int, int>>& pairs);

struct TrimerAngles {
  std::int64_t n_chains = 0;  // chains a-c-b
  double mean_theta_deg = 0;  // <theta> (E22), degrees; NaN without chains
};
TrimerAngles trimer_angles(const std::vector<Vec3>& x, const BondGraph& g);  // E22

int bond_components(int P, const std::vector<std::pair<int, int>>& pairs);  // connected components

Eigen::Matrix3d inertia_tensor(const std::vector<Vec3>& x, const Vec3& cm);        // E23-E24, m = 1, a = 1
std::array<double, 3> ellipsoid_semi_axes(const Eigen::Matrix3d& inertia, int P);  // E25-E26, sorted
double aspect_ratio(const std::array<double, 3>& semi_axes);                       // E26: 2 a1/(a2 + a3)

// Validates the aggregate (non-empty, finite coordinates, bond indices in range and
// unique, stored bond lengths <= 2(1 + bond_tol), no overlap beyond max_overlap) and
// computes its morphology from its stored bonds. Throws Error(Input) whose message
// starts with `context` (e.g. "file.h5: aggregate 17").
AggregateMorphology analyze_aggregate(const Aggregate& agg, const GeometryOptions& opt, const std::string& context);

// analyze_aggregate for every aggregate; context "<source>: aggregate <id>".
std::vector<AggregateMorphology> analyze_aggregates(const std::vector<Aggregate>& aggs, const GeometryOptions& opt,
                                                    const std::string& source);

}  // namespace shearagg::morphology
