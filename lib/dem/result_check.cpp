#include "dem/result_check.hpp"

#include <cmath>
#include <numeric>

#include "contact/params.hpp"
#include "core/error.hpp"
#include "dem/stokesian_dem.hpp"

namespace shearagg::dem {

namespace {

// Scales are written as float64 and read back; the configuration computes the same
// doubles, so they agree exactly up to the 1/x of the shear rate (one rounding).
bool same_scale(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

bool connected(const Aggregate& a) {
  const int n = a.size();
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int p) {
    while (parent[static_cast<size_t>(p)] != p) p = parent[static_cast<size_t>(p)];
    return p;
  };
  int components = n;
  for (const auto& b : a.bonds) {
    const int rp = root(b.p), rq = root(b.q);
    if (rp != rq) {
      parent[static_cast<size_t>(rp)] = rq;
      --components;
    }
  }
  return components == 1;
}

}  // namespace

ResultBounds ResultBounds::from_config(const RunConfig& cfg) {
  ResultBounds b;
  b.min_gap = DemSettings::from_config(cfg).min_gap;
  const contact::ContactModel m = contact::make_model(contact::params_from_config(cfg), cfg.units());
  b.max_bond_gap = m.h_po + 0.05;
  return b;
}

void check_event_belongs(const Population& pop, const Event& ev, const RunConfig& cfg, const std::string& snapshot_path,
                         const std::string& event_path) {
  auto mismatch = [&](const std::string& item, const std::string& what) {
    fail(ErrorKind::Mismatch, event_path + ": " + item + ": " + what);
  };
  if (ev.config_digest != cfg.digest)
    mismatch("config_digest",
             "drawn with another configuration (" + ev.config_digest + ", the configuration is " + cfg.digest + ")");
  if (ev.event_index != pop.next_event)
    mismatch("event_index", "event " + std::to_string(ev.event_index) + " is not the next event " +
                                std::to_string(pop.next_event) + " of " + snapshot_path);
  const std::string sd = population_digest(pop);
  if (ev.snapshot_digest != sd)
    mismatch("snapshot_digest",
             "not drawn from " + snapshot_path + " (" + ev.snapshot_digest + ", the snapshot is " + sd + ")");
}

void check_result_belongs(const Population& pop, const Event& ev, const EncounterResult& res, const RunConfig& cfg,
                          const std::string& path) {
  auto mismatch = [&](const std::string& item, const std::string& what) {
    fail(ErrorKind::Mismatch, path + ": " + item + ": " + what);
  };
  // Belonging: the digests of the three inputs it was made from.
  if (res.config_digest != cfg.digest)
    mismatch("@config_digest",
             "made with another configuration (" + res.config_digest + ", the configuration is " + cfg.digest + ")");
  if (res.event_digest != ev.digest)
    mismatch("@event_digest",
             "made from another event file (" + res.event_digest + ", the event is " + ev.digest + ")");
  const std::string sd = population_digest(pop);
  if (res.snapshot_digest != sd || res.snapshot_digest != ev.snapshot_digest)
    mismatch("@snapshot_digest",
             "made from another snapshot (" + res.snapshot_digest + ", the snapshot is " + sd + ")");
  const Units u = cfg.units();
  if (!same_scale(res.units.length, u.length))
    mismatch("@radius", num(res.units.length) + " m, the configuration has " + num(u.length) + " m");
  if (!same_scale(res.units.time, u.time))
    mismatch("@shear_rate", num(1 / res.units.time) + " 1/s, the configuration has " + num(1 / u.time) + " 1/s");
  if (!same_scale(res.viscosity, cfg.system.viscosity))
    mismatch("@viscosity", num(res.viscosity) + " Pa s, the configuration has " + num(cfg.system.viscosity) + " Pa s");
  if (res.population != setting_name(cfg.population))
    mismatch("@population", "'" + res.population + "', the configuration has '" + setting_name(cfg.population) + "'");
  if (res.event_index != ev.event_index)
    mismatch("@event_index", std::to_string(res.event_index) + ", the event is " + std::to_string(ev.event_index));
  if (res.input_i != ev.id_i || res.input_j != ev.id_j)
    mismatch("@input_i/@input_j", "(" + std::to_string(res.input_i) + ", " + std::to_string(res.input_j) +
                                      "), the event's pair is (" + std::to_string(ev.id_i) + ", " +
                                      std::to_string(ev.id_j) + ")");
  // Ids and conservation.
  if (res.aggregates.empty()) mismatch("/aggregates/id", "no aggregates");
  bool kept_i = false, kept_j = false;
  std::int64_t n_out = 0;
  for (size_t k = 0; k < res.aggregates.size(); ++k) {
    const Aggregate& a = res.aggregates[k];
    n_out += a.size();
    if (a.id == -1) continue;
    if (a.id != ev.id_i && a.id != ev.id_j)
      mismatch("/aggregates/id", "aggregate " + std::to_string(k) + " has id " + std::to_string(a.id) +
                                     ", which is neither new (-1) nor one of the pair");
    bool& kept = a.id == ev.id_i ? kept_i : kept_j;
    if (kept) mismatch("/aggregates/id", "id " + std::to_string(a.id) + " returned twice");
    kept = true;
    const int want = a.id == ev.id_i ? ev.size_i : ev.size_j;
    if (a.size() != want)
      mismatch("/aggregates/id", "aggregate " + std::to_string(k) + " keeps id " + std::to_string(a.id) + " but has " +
                                     std::to_string(a.size()) + " particles, the input had " + std::to_string(want));
  }
  if (n_out != static_cast<std::int64_t>(ev.size_i) + ev.size_j)
    mismatch("/aggregates/particle_offset", "primary particles not conserved: the pair has " +
                                                std::to_string(ev.size_i + ev.size_j) + ", the result " +
                                                std::to_string(n_out));
  // Geometry: overlaps over every pair (the aggregates are in the encounter's frame).
  const ResultBounds bounds = ResultBounds::from_config(cfg);
  std::vector<std::pair<size_t, int>> where;  // (aggregate, local index) of each particle
  std::vector<Vec3> x;
  for (size_t k = 0; k < res.aggregates.size(); ++k)
    for (int p = 0; p < res.aggregates[k].size(); ++p) {
      where.emplace_back(k, p);
      x.push_back(res.aggregates[k].x[static_cast<size_t>(p)]);
    }
  for (size_t p = 0; p < x.size(); ++p)
    for (size_t q = p + 1; q < x.size(); ++q) {
      const double gap = (x[q] - x[p]).norm() - 2.0;
      if (gap < bounds.min_gap)
        mismatch("/aggregates/position",
                 "particles " + std::to_string(where[p].second) + " of aggregate " + std::to_string(where[p].first) +
                     " and " + std::to_string(where[q].second) + " of aggregate " + std::to_string(where[q].first) +
                     " overlap (gap " + num(gap) + " a, the DEM's bound is " + num(bounds.min_gap) + " a)");
    }
  for (size_t k = 0; k < res.aggregates.size(); ++k) {
    const Aggregate& a = res.aggregates[k];
    for (const auto& b : a.bonds) {
      const double gap = (a.x[static_cast<size_t>(b.q)] - a.x[static_cast<size_t>(b.p)]).norm() - 2.0;
      if (gap > bounds.max_bond_gap)
        mismatch("/aggregates/bond_pairs", "bond (" + std::to_string(b.p) + ", " + std::to_string(b.q) +
                                               ") of aggregate " + std::to_string(k) + " has gap " + num(gap) +
                                               " a: not a contact (at most " + num(bounds.max_bond_gap) + " a)");
    }
    if (!connected(a))
      mismatch("/aggregates/bond_pairs", "aggregate " + std::to_string(k) +
                                             " is not connected by its bonds (an aggregate is one contact cluster)");
  }
  // The outcome the aggregates imply.
  std::string implied;
  if (res.aggregates.size() == 1)
    implied = "aggregation";
  else if (res.aggregates.size() == 2)
    implied = (kept_i && kept_j) ? "miss" : "exchange";
  else
    implied = "split";
  if (implied == "exchange" && (kept_i || kept_j))
    mismatch("/aggregates/id", "of two returned aggregates one keeps an input's id and the other does not");
  if (res.outcome != implied)
    mismatch("@outcome", "'" + res.outcome + "', but the " + std::to_string(res.aggregates.size()) +
                             " aggregates it returns make it '" + implied + "'");
  if (implied == "aggregation" && res.aggregates[0].id != -1)
    mismatch("/aggregates/id",
             "the aggregate of an aggregation is new (id -1), got " + std::to_string(res.aggregates[0].id));
}

}  // namespace shearagg::dem
