#include "population/population.hpp"

#include "core/config.hpp"  // fnv1a_hex

namespace shearagg {

std::string population_digest(const Population& pop) {
  // Every field of the state the following steps read: scales, time, counters, seed,
  // labels, and each aggregate's id, lineage, geometry and bonds (with the springs'
  // rods and torsion), the doublings and the history. Two snapshots with the same ids,
  // sizes and time but another geometry have different digests.
  std::string bytes;
  auto put = [&](const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); };
  auto put_d = [&](double v) { put(&v, sizeof v); };
  auto put_i = [&](std::int64_t v) { put(&v, sizeof v); };
  auto put_s = [&](const std::string& v) {
    put_i(static_cast<std::int64_t>(v.size()));
    bytes += v;
  };
  put_d(pop.units.length);
  put_d(pop.units.time);
  put_d(pop.units.force);
  put_d(pop.viscosity);
  put_i(pop.next_event);
  put_d(pop.time);
  put_d(pop.delta_v);
  put_i(pop.n0);
  put_i(pop.next_id);
  put_i(static_cast<std::int64_t>(pop.seed));
  put_s(pop.population_label);
  put_s(pop.config_digest);
  put_i(static_cast<std::int64_t>(pop.aggregates.size()));
  for (const auto& a : pop.aggregates) {
    put_i(a.id);
    put_i(a.parent_a);
    put_i(a.parent_b);
    put_i(a.born_event);
    put_i(a.clone_of);
    put_i(a.size());
    for (const auto& x : a.x)
      for (int k = 0; k < 3; ++k) put_d(x[k]);
    put_i(static_cast<std::int64_t>(a.bonds.size()));
    for (const auto& b : a.bonds) {
      put_i(b.p);
      put_i(b.q);
      put_i(b.has_springs ? 1 : 0);
      for (int k = 0; k < 3; ++k) put_d(b.rod_p[k]);
      for (int k = 0; k < 3; ++k) put_d(b.rod_q[k]);
      put_d(b.torsion);
    }
  }
  put_i(static_cast<std::int64_t>(pop.doubling_events.size()));
  for (auto e : pop.doubling_events) put_i(e);
  put_i(static_cast<std::int64_t>(pop.history.size()));
  for (const auto& r : pop.history) {
    put_i(r.event_index);
    put_d(r.time);
    put_i(r.n_aggregates);
    put_d(r.delta_v);
    put_d(r.mean_size);
    put_d(r.d32);
    put_d(r.monomer_fraction);
    put_d(r.dimer_fraction);
    put_s(r.outcome);
    put_i(r.n_doublings);
  }
  return fnv1a_hex(bytes);
}

}  // namespace shearagg
