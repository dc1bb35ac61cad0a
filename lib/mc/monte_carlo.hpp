// Monte Carlo solution of the population balance (docs/model.md section 2, E1-E7):
// encounter frequencies, waiting times, exact pair choice, initial offsets,
// the initial population, applying an encounter result, sub-volume doubling.
// Internal units throughout (length a, time 1/gammadot).
#pragma once
#include <vector>

#include "core/config.hpp"
#include "core/rng.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg::mc {

// Pair frequency f_ij in internal units (1/time), docs/model.md E2, or a verification
// kernel (constant/sum/product, f_ij = K/DeltaV) when cfg.mc.kernel says so.
struct Kernel {
  KernelKind kind = KernelKind::Encounter;    // mc.kernel
  double eps_monomer = 1.0, eps_other = 0.5;  // E2 cross-section factors
  double k0 = 0.0;                            // verification coefficient (internal a^3 gammadot)
  static Kernel from_config(const RunConfig& cfg);
  double eps(int size_i, int size_j) const { return (size_i == 1 && size_j == 1) ? eps_monomer : eps_other; }
  // R_i, R_j outer radii (E1), n_i, n_j primary-particle counts.
  double frequency(double R_i, double R_j, int n_i, int n_j, double delta_v) const;
};

// The rates of every unordered pair i<j, stored by rows for exact selection.
class PairRates {
 public:
  PairRates(const std::vector<Aggregate>& aggs, const Kernel& k, double delta_v);
  double total() const { return total_; }  // E3
  double rate(int i, int j) const;         // f_ij (i != j)
  // E5-E6: the pair with probability f_ij / f_tot, by walking cumulative sums
  // (row sums first, then within the row) with one uniform u in [0,1).
  std::pair<int, int> choose(double u) const;
  double radius(int i) const { return radius_[static_cast<size_t>(i)]; }

 private:
  const std::vector<Aggregate>& aggs_;
  Kernel kernel_;
  double delta_v_;
  std::vector<double> radius_;
  std::vector<int> size_;
  std::vector<double> row_;  // row_[i] = sum_{j>i} f_ij
  double total_ = 0;
};

// E4: waiting time dt = -ln(1 - U)/f_tot.
inline double waiting_time(double f_tot, double u) { return -std::log1p(-u) / f_tot; }

// E7: x uniform on [-rho, rho], y with density proportional to |y|, accepted inside
// the disc x^2 + y^2 <= rho^2; z0 = -sign(y) * start_factor * R_ij (upstream).
Vec3 sample_offset(double rho, double R_ij, double start_factor, Rng& rng);

// population-update --init: N0 monomers, DeltaV = N0 (4/3) pi a^3 / phi (section 2).
Population initial_population(const RunConfig& cfg);

// mc-schedule: draws the next event from the stream (seed, next_event). Throws
// Error(Input) if fewer than two aggregates remain.
Event schedule_event(const Population& pop, const RunConfig& cfg);

// population-update: checks that `res` belongs to `ev` and `pop` (Error(Mismatch)
// otherwise, naming what differs), replaces the pair, assigns ids, advances time
// by the waiting time, doubles DeltaV when N_a < threshold * N0, appends the history
// row. Conserves primary particles (checked).
void apply_encounter(Population& pop, const Event& ev, const EncounterResult& res, const RunConfig& cfg);

// Sub-volume doubling (section 2): DeltaV *= 2 and an exact copy of every aggregate
// with a new id (clone_of = original id). Returns whether it happened.
bool maybe_double(Population& pop, double threshold);

HistoryRow history_row(const Population& pop, std::int64_t event_index, const std::string& outcome);

}  // namespace shearagg::mc
