#include "mc/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "core/error.hpp"
#include "population/geometry.hpp"

namespace shearagg::mc {

Kernel Kernel::from_config(const RunConfig& cfg) {
  Kernel k;
  k.kind = cfg.mc.kernel;
  k.eps_monomer = cfg.mc.eps_monomer;
  k.eps_other = cfg.mc.eps_other;
  const Units u = cfg.units();
  k.k0 = cfg.mc.kernel_coefficient / (u.volume() / u.time);  // m^3/s -> a^3 gammadot
  return k;
}

double Kernel::frequency(double R_i, double R_j, int n_i, int n_j, double delta_v) const {
  switch (kind) {
    case KernelKind::Encounter: {
      // E2: f_ij = (4/3) gammadot eps^3 R_ij^3 / DeltaV, gammadot = 1 internally.
      const double e = eps(n_i, n_j);
      const double R = R_i + R_j;
      return (4.0 / 3.0) * e * e * e * R * R * R / delta_v;
    }
    case KernelKind::Constant:
      return k0 / delta_v;
    case KernelKind::Sum:
      return k0 * (n_i + n_j) / delta_v;
    case KernelKind::Product:
      return k0 * n_i * n_j / delta_v;
  }
  fail(ErrorKind::Internal, "mc.kernel: a kernel without a frequency");
}

PairRates::PairRates(const std::vector<Aggregate>& aggs, const Kernel& k, double delta_v)
    : aggs_(aggs), kernel_(k), delta_v_(delta_v) {
  const size_t n = aggs.size();
  radius_.resize(n);
  size_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    radius_[i] = outer_radius(aggs[i]);
    size_[i] = aggs[i].size();
  }
  row_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    double s = 0;
    for (size_t j = i + 1; j < n; ++j) s += kernel_.frequency(radius_[i], radius_[j], size_[i], size_[j], delta_v_);
    row_[i] = s;
    total_ += s;
  }
}

double PairRates::rate(int i, int j) const {
  return kernel_.frequency(radius_[static_cast<size_t>(i)], radius_[static_cast<size_t>(j)],
                           size_[static_cast<size_t>(i)], size_[static_cast<size_t>(j)], delta_v_);
}

std::pair<int, int> PairRates::choose(double u) const {
  const int n = static_cast<int>(row_.size());
  SHEARAGG_CHECK(n >= 2 && total_ > 0, "pair choice needs two aggregates and a positive total rate");
  double target = u * total_;
  int i = 0;
  // Walk the row sums; floating-point round-off can leave target slightly above the
  // last partial sum, so the last row with a positive sum absorbs it.
  int last_positive = 0;
  for (i = 0; i < n - 1; ++i) {
    if (row_[static_cast<size_t>(i)] > 0) last_positive = i;
    if (target < row_[static_cast<size_t>(i)]) break;
    target -= row_[static_cast<size_t>(i)];
  }
  if (i >= n - 1) {
    i = last_positive;
    target = row_[static_cast<size_t>(i)] * (1.0 - 1e-15);
  }
  int j = i + 1;
  for (; j < n; ++j) {
    const double f = rate(i, j);
    if (target < f) break;
    target -= f;
  }
  if (j >= n) j = n - 1;
  return {i, j};
}

Vec3 sample_offset(double rho, double R_ij, double start_factor, Rng& rng) {
  for (;;) {
    const double x = rho * (2.0 * rng.uniform() - 1.0);
    // Density proportional to |y| on [-rho, rho]: |y| = rho sqrt(U) (inverse
    // transform of the CDF (|y|/rho)^2), sign from a second uniform.
    const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
    const double y = sign * rho * std::sqrt(rng.uniform());
    if (x * x + y * y <= rho * rho) return Vec3(x, y, -sign * start_factor * R_ij);
  }
}

HistoryRow history_row(const Population& pop, std::int64_t event_index, const std::string& outcome) {
  const PopulationStats s = population_stats(pop.aggregates);
  HistoryRow r;
  r.event_index = event_index;
  r.time = pop.time;
  r.n_aggregates = static_cast<std::int64_t>(pop.aggregates.size());
  r.delta_v = pop.delta_v;
  r.mean_size = s.mean_size;
  r.d32 = s.d32;
  r.monomer_fraction = s.monomer_fraction;
  r.dimer_fraction = s.dimer_fraction;
  r.outcome = outcome;
  r.n_doublings = static_cast<std::int64_t>(pop.doubling_events.size());
  return r;
}

Population initial_population(const RunConfig& cfg) {
  Population p;
  p.units = cfg.units();
  p.viscosity = cfg.system.viscosity;
  p.n0 = cfg.system.n0;
  // DeltaV = N0 (4/3) pi a^3 / phi, a = 1 internally.
  p.delta_v = static_cast<double>(p.n0) * (4.0 / 3.0) * M_PI / cfg.system.volume_fraction;
  p.seed = cfg.seed;
  p.population_label = setting_name(cfg.population);
  p.config_digest = cfg.digest;
  for (std::int64_t k = 0; k < p.n0; ++k) {
    Aggregate a;
    a.id = p.next_id++;
    a.x.push_back(Vec3::Zero());
    p.aggregates.push_back(std::move(a));
  }
  p.history.push_back(history_row(p, -1, "initial"));
  return p;
}

Event schedule_event(const Population& pop, const RunConfig& cfg) {
  if (pop.aggregates.size() < 2)
    fail(ErrorKind::Input, "the population has fewer than two aggregates: no encounter is possible");
  const Kernel kernel = Kernel::from_config(cfg);
  const PairRates rates(pop.aggregates, kernel, pop.delta_v);
  Rng rng(pop.seed, static_cast<std::uint64_t>(pop.next_event), StreamPurpose::Schedule);
  Event e;
  e.units = pop.units;
  e.event_index = pop.next_event;
  e.f_tot = rates.total();
  e.waiting_time = waiting_time(e.f_tot, rng.uniform());  // E4
  e.time_after = pop.time + e.waiting_time;
  const auto [i, j] = rates.choose(rng.uniform());  // E5-E6
  const Aggregate& ai = pop.aggregates[static_cast<size_t>(i)];
  const Aggregate& aj = pop.aggregates[static_cast<size_t>(j)];
  e.id_i = ai.id;
  e.id_j = aj.id;
  e.size_i = ai.size();
  e.size_j = aj.size();
  e.radius_i = rates.radius(i);
  e.radius_j = rates.radius(j);
  e.eps = kernel.eps(e.size_i, e.size_j);
  const double R_ij = e.radius_i + e.radius_j;
  e.offset = sample_offset(e.eps * R_ij, R_ij, cfg.mc.start_distance_factor, rng);  // E7
  e.seed = pop.seed;
  e.rng = Rng::name();
  e.kernel = setting_name(kernel.kind);
  e.config_digest = cfg.digest;
  e.snapshot_digest = population_digest(pop);
  return e;
}

bool maybe_double(Population& pop, double threshold) {
  if (static_cast<double>(pop.aggregates.size()) >= threshold * static_cast<double>(pop.n0)) return false;
  const size_t n = pop.aggregates.size();
  pop.aggregates.reserve(2 * n);
  for (size_t k = 0; k < n; ++k) {
    Aggregate c = pop.aggregates[k];
    c.clone_of = pop.aggregates[k].id;
    c.id = pop.next_id++;
    pop.aggregates.push_back(std::move(c));
  }
  pop.delta_v *= 2.0;
  pop.doubling_events.push_back(pop.next_event - 1);
  return true;
}

void apply_encounter(Population& pop, const Event& ev, const EncounterResult& res, const RunConfig& cfg) {
  auto mismatch = [](const std::string& what) { fail(ErrorKind::Mismatch, what); };
  if (ev.event_index != pop.next_event)
    mismatch("event " + std::to_string(ev.event_index) + " is not the snapshot's next event " +
             std::to_string(pop.next_event));
  if (ev.snapshot_digest != population_digest(pop))
    mismatch("snapshot_digest: the event was not drawn from this snapshot (digest differs)");
  if (res.event_index != ev.event_index)
    mismatch("encounter result is for event " + std::to_string(res.event_index) + ", not " +
             std::to_string(ev.event_index));
  if (res.input_i != ev.id_i || res.input_j != ev.id_j)
    mismatch("encounter result is for aggregates (" + std::to_string(res.input_i) + ", " + std::to_string(res.input_j) +
             "), the event's pair is (" + std::to_string(ev.id_i) + ", " + std::to_string(ev.id_j) + ")");
  if (ev.config_digest != cfg.digest) mismatch("the event was drawn with another configuration (digest differs)");
  int slot_i = -1, slot_j = -1;
  for (size_t k = 0; k < pop.aggregates.size(); ++k) {
    if (pop.aggregates[k].id == ev.id_i) slot_i = static_cast<int>(k);
    if (pop.aggregates[k].id == ev.id_j) slot_j = static_cast<int>(k);
  }
  if (slot_i < 0 || slot_j < 0) mismatch("the event's aggregates are not in the snapshot");
  const int n_in =
      pop.aggregates[static_cast<size_t>(slot_i)].size() + pop.aggregates[static_cast<size_t>(slot_j)].size();
  int n_out = 0;
  for (const auto& a : res.aggregates) n_out += a.size();
  if (n_out != n_in)
    mismatch("primary particles not conserved: the pair has " + std::to_string(n_in) + ", the encounter returns " +
             std::to_string(n_out));
  const std::int64_t total_before = pop.total_particles();

  // The returned aggregates: keep ids of unchanged membership (a miss), new ids
  // otherwise; frozen geometry, translated so that the centre of mass is at 0.
  // An aggregate that keeps its id keeps its lineage (the result file carries none).
  std::vector<Aggregate> out = res.aggregates;
  bool kept_i = false, kept_j = false;
  for (auto& a : out) {
    if (a.id == -1) {
      a.id = pop.next_id++;
      a.parent_a = ev.id_i;
      a.parent_b = ev.id_j;
      a.born_event = ev.event_index;
      a.clone_of = -1;
    } else if (a.id == ev.id_i || a.id == ev.id_j) {
      bool& kept = a.id == ev.id_i ? kept_i : kept_j;
      if (kept) mismatch("encounter result returns id " + std::to_string(a.id) + " twice");
      kept = true;
      const Aggregate& in = pop.aggregates[static_cast<size_t>(a.id == ev.id_i ? slot_i : slot_j)];
      a.parent_a = in.parent_a;
      a.parent_b = in.parent_b;
      a.born_event = in.born_event;
      a.clone_of = in.clone_of;
    } else {
      mismatch("encounter result returns id " + std::to_string(a.id) + ", which is not one of the pair");
    }
    translate(a, -centre_of_mass(a));
  }
  // Slots: first result -> i's slot, second -> j's slot, more appended, fewer: erase j's.
  pop.aggregates[static_cast<size_t>(slot_i)] = std::move(out[0]);
  if (out.size() >= 2) {
    pop.aggregates[static_cast<size_t>(slot_j)] = std::move(out[1]);
    for (size_t k = 2; k < out.size(); ++k) pop.aggregates.push_back(std::move(out[k]));
  } else {
    pop.aggregates.erase(pop.aggregates.begin() + slot_j);
  }
  pop.time = ev.time_after;
  pop.next_event = ev.event_index + 1;
  SHEARAGG_CHECK(pop.total_particles() == total_before, "particle count changed while replacing the pair");
  maybe_double(pop, cfg.mc.doubling_threshold);
  pop.history.push_back(history_row(pop, ev.event_index, res.outcome));
}

}  // namespace shearagg::mc
