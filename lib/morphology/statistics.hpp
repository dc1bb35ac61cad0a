// Population (snapshot) statistics, docs/model.md section 6: <P>, monomer and dimer number
// fractions, Sauter diameter d32 (E27; computed by population/geometry.hpp's
// population_stats, as for the history table), and the distributions of docs/model.md section 7
// (AR for P >= 5, <n_c> and <theta> against P). Lengths in units of a.
#pragma once
#include <cstdint>
#include <vector>

#include "morphology/measures.hpp"

namespace shearagg::morphology {

struct SizeClass {
  int size = 0;                         // P
  std::int64_t count = 0;               // aggregates of this size
  double mean_coordination = 0.0;       // mean of <n_c> over them
  double sd_coordination = 0.0;         // sample standard deviation (0 if count == 1)
  double isostatic_coordination = 0.0;  // 2(P-1)/P, reference line of figure 5
  std::int64_t theta_count = 0;         // aggregates of this size that have chains (P >= 3)
  double mean_theta_deg = 0.0;          // mean of <theta> over them (NaN if theta_count == 0)
  double sd_theta_deg = 0.0;
  double mean_aspect_ratio = 0.0;
  double mean_rg = 0.0;
};

struct StatisticsOptions {
  int ar_min_size = 5;        // AR distribution over aggregates with P >= this (figure 7)
  double ar_bin_width = 0.1;  // histogram bins [1 + k w, 1 + (k+1) w)
};

struct SnapshotStatistics {
  std::int64_t n_aggregates = 0;
  std::int64_t n_particles = 0;
  double mean_size = 0.0;         // <P>
  double monomer_fraction = 0.0;  // number fraction of aggregates with P = 1
  double dimer_fraction = 0.0;    // P = 2
  double d32 = 0.0;               // E27: 2 sum R^3 / sum R^2 (units of a)
  int max_size = 0;
  StatisticsOptions options;
  std::vector<double> ar_values;           // AR of the aggregates with P >= ar_min_size, ascending
  std::vector<std::int64_t> ar_histogram;  // counts per bin, from AR = 1
  std::vector<SizeClass> by_size;          // ascending P, only sizes present
};

// Throws Error(Input) if `m` is empty, Error(Config) for invalid options.
SnapshotStatistics compute_statistics(const std::vector<AggregateMorphology>& m, const StatisticsOptions& opt = {});

}  // namespace shearagg::morphology
