// The two aggregates of one encounter as one particle system (docs/model.md section 5):
// placement from the event (E7, orientation per section 2), and the split of the
// final contact graph into the aggregates that the encounter returns.
#pragma once
#include <vector>

#include "core/config.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg::dem {

struct EncounterSystem {
  std::vector<Vec3> x;      // particle centres (internal units)
  std::vector<int> origin;  // 0: from aggregate i, 1: from aggregate j
  std::vector<Bond> bonds;  // contacts, global particle indices (p < q)
  std::int64_t id_i = -1, id_j = -1;
  int n_i = 0, n_j = 0;
  int size() const { return static_cast<int>(x.size()); }
};

// Finds the event's pair in the snapshot (Error(Mismatch) if absent or sizes
// differ), puts i's centre of mass at the origin and j's at the event offset,
// applying a uniform random rotation to each when cfg.mc.orientation is Orientation::Random
// (stream (seed, event, Orientation)).
EncounterSystem place_pair(const Population& pop, const Event& ev, const RunConfig& cfg);

// Connected components of the contact graph: one aggregate each, with local
// indices. Aggregates whose members are exactly one input keep its id (a miss);
// others get id -1 (new). Fills `outcome` by classify_outcome.
std::vector<Aggregate> split_components(const EncounterSystem& sys, std::string* outcome);

// The result of an encounter, filled here for every resolver: the components of `sys`
// after it (split_components), the event's identity (index, pair, snapshot and event
// digests), the run's (configuration digest, population, scales, viscosity), the model
// and integrator names, the simulated time (internal) and the step count.
EncounterResult make_encounter_result(const EncounterSystem& sys, const Event& ev, const RunConfig& cfg,
                                      const std::string& model, const std::string& integrator, double simulated_time,
                                      std::int64_t steps);

// A fresh bond between global particles p and q (population B: rods pointing at
// the partner, torsion 0; docs/model.md 4.3).
Bond new_bond(const std::vector<Vec3>& x, int p, int q, bool springs);

}  // namespace shearagg::dem
