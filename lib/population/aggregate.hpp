// The population's data model (docs/model.md section 2 and 4.3), in internal units
// (lengths in units of the primary radius a; see core/units.hpp).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace shearagg {

using Vec3 = Eigen::Vector3d;

// A pair of primary particles in JKR contact (docs/model.md 4.2). For population B it also
// carries the Becker-Briesen spring state (docs/model.md 4.3) so that pre-stress survives
// between encounters.
struct Bond {
  int p = 0;  // local particle index within the aggregate, p < q
  int q = 0;
  bool has_springs = false;
  Vec3 rod_p = Vec3::Zero();  // body-fixed unit rod on p (points at q when created)
  Vec3 rod_q = Vec3::Zero();  // body-fixed unit rod on q (points at p when created)
  double torsion = 0.0;       // accumulated relative twist phi_pq about n_pq (rad)
};

// A rigid list of primary particles (frozen between encounters) with its contacts.
struct Aggregate {
  std::int64_t id = -1;        // stable id, unique within a run
  std::vector<Vec3> x;         // particle centres (units of a)
  std::vector<Bond> bonds;     // pairs in JKR contact
  std::int64_t parent_a = -1;  // lineage: ids of the aggregates it came from (-1: none)
  std::int64_t parent_b = -1;
  std::int64_t born_event = -1;  // event index that made it (-1: initial population)
  std::int64_t clone_of = -1;    // id of the original if this is a doubling clone

  int size() const { return static_cast<int>(x.size()); }
};

}  // namespace shearagg
