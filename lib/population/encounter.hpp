// The event (JSON, written by mc-schedule) and the encounter result (HDF5, written
// by dem-encounter). docs/formats.md describes both. Internal units in memory.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "population/aggregate.hpp"

namespace shearagg {

struct Event {
  std::int64_t event_index = 0;
  double waiting_time = 0;  // dt of E4 (internal time)
  double time_after = 0;    // population time after the event
  double f_tot = 0;         // E3 (internal frequency)
  std::int64_t id_i = -1;   // the pair: i is put at the origin (E7)
  std::int64_t id_j = -1;
  int size_i = 0, size_j = 0;         // primary particles of each
  double radius_i = 0, radius_j = 0;  // outer radii E1 (internal)
  double eps = 0;                     // cross-section factor
  Vec3 offset = Vec3::Zero();         // (x0, y0, z0) of j's centre of mass relative to i's (E7, internal)
  std::uint64_t seed = 0;
  std::string rng;     // generator name and derivation
  std::string kernel;  // "encounter" or a verification kernel
  std::string config_digest;
  std::string snapshot_digest;  // ties the event to the snapshot it was drawn from
  Units units;
  std::string digest;  // event_digest of the file it was read from (not in the file)
};

// Digest of an event document: FNV-1a 64 of its canonical dump (keys sorted), so the
// same file always gives the same digest whoever reads it.
std::string event_digest(const nlohmann::json& j);

nlohmann::json event_to_json(const Event& e);
Event event_from_json(const nlohmann::json& j, const std::string& source);
Event read_event(const std::string& path);
void write_event(const std::string& path, const Event& e);

struct EncounterResult {
  std::int64_t event_index = 0;
  std::int64_t input_i = -1, input_j = -1;  // ids of the two aggregates of the event
  std::vector<Aggregate> aggregates;        // what the encounter returns; id = -1 for new ones
  std::string outcome;                      // "aggregation" | "miss" | "exchange" | "split"
  double simulated_time = 0;                // DEM time (internal); not population time
  std::int64_t n_steps = 0;
  std::string model, integrator, population;
  std::string snapshot_digest;  // population_digest of the snapshot the event was drawn from
  std::string event_digest;     // event_digest of the event file
  std::string config_digest;    // digest of the run configuration
  nlohmann::json diagnostics = nlohmann::json::object();
  Units units;
  double viscosity = 0;
  double wall_seconds = -1;  // wall-clock time of the simulation (< 0: none): reported, never written
};

EncounterResult read_encounter(const std::string& path);
void write_encounter(const std::string& path, const EncounterResult& r);

// The outcome of an encounter (docs/model.md section 5) from the returned aggregates:
// origin_per_aggregate[k] lists, for each particle of aggregate k, where it came from
// (0 = input i, 1 = input j); n_i, n_j are the sizes of the inputs. One aggregate:
// "aggregation"; two that are exactly the inputs: "miss"; two others: "exchange";
// more than two: "split".
std::string classify_outcome(const std::vector<std::vector<int>>& origin_per_aggregate, int n_i, int n_j);

}  // namespace shearagg
