// A population snapshot (docs/model.md section 2): the state of the Monte Carlo between
// two encounters. In memory everything is in internal units (core/units.hpp); the
// HDF5 file (docs/formats.md, "population snapshot") stores SI values.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "population/aggregate.hpp"

namespace shearagg {

// One row of the history table, written after every event (docs/formats.md).
struct HistoryRow {
  std::int64_t event_index = 0;  // index of the event that produced this state
  double time = 0.0;             // population time after the event (internal)
  std::int64_t n_aggregates = 0;
  double delta_v = 0.0;           // simulated sub-volume (internal, a^3)
  double mean_size = 0.0;         // <P>, primary particles per aggregate
  double d32 = 0.0;               // Sauter diameter E27 (internal, a)
  double monomer_fraction = 0.0;  // number fractions
  double dimer_fraction = 0.0;
  std::string outcome;  // "initial", "aggregation", "miss", "exchange", "split"
  std::int64_t n_doublings = 0;
};

struct Population {
  Units units;             // SI scale of the internal units (a, 1/gammadot, 6 pi mu a^2 gammadot)
  double viscosity = 0.0;  // mu (Pa s), kept so that the file can be re-read to the same units
  std::vector<Aggregate> aggregates;
  double time = 0.0;                          // population time t (internal units of 1/gammadot)
  std::int64_t next_event = 0;                // index of the next event to draw
  double delta_v = 0.0;                       // sub-volume DeltaV (internal, a^3)
  std::int64_t n0 = 0;                        // initial number of primary particles N0
  std::int64_t next_id = 0;                   // next free aggregate id
  std::vector<std::int64_t> doubling_events;  // event index after which each doubling happened
  std::uint64_t seed = 0;                     // run seed; event k's random stream derives from (seed, k)
  std::string population_label;               // "A" (central forces) or "B" (with bond springs)
  std::string config_digest;                  // digest of the canonical run config (see core/config)
  std::vector<HistoryRow> history;

  std::int64_t total_particles() const {
    std::int64_t n = 0;
    for (const auto& a : aggregates) n += a.size();
    return n;
  }
};

// A digest of the whole state an event is drawn from (scales, time, counters, seed,
// every aggregate's id, lineage, positions and bonds, doublings, history), so an event
// or encounter cannot be applied to another snapshot by mistake (mc-schedule puts it
// into the event, dem-encounter and population-update check it).
std::string population_digest(const Population& pop);

}  // namespace shearagg
