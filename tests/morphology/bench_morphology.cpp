// Benchmark of the morphology analysis: 100 000 aggregates of mixed sizes,
// P uniform in 1..200 (mean 100.5, about 1e7 particles). To keep memory small, a pool of
// 2000 distinct random-sticking aggregates is cycled 50 times (the work per aggregate is
// the same as for 100 000 distinct ones). Run:
//   build-morph/bench/bench_morphology --benchmark_filter=100k
#include <benchmark/benchmark.h>

#include "core/rng.hpp"
#include "morphology/fractal_fit.hpp"
#include "morphology/geometries.hpp"
#include "morphology/measures.hpp"
#include "morphology/statistics.hpp"
#include "morphology/text_import.hpp"

namespace sm = shearagg::morphology;

namespace {

const std::vector<shearagg::Aggregate>& pool() {
  static const std::vector<shearagg::Aggregate> p = [] {
    std::vector<shearagg::Aggregate> v;
    shearagg::Rng rng(7, 0, shearagg::StreamPurpose::Test);
    for (int k = 0; k < 2000; ++k) {
      const int P = 1 + static_cast<int>(rng.uniform() * 200);
      auto a = sm::testgeo::random_tree(P, 1000 + k, k);
      a.bonds = sm::detect_bonds(a.x, 0.01);  // all contacts, as stored by the DEM
      v.push_back(std::move(a));
    }
    return v;
  }();
  return p;
}

constexpr int kAggregates = 100000;

void BM_Analyze100k_StoredBonds(benchmark::State& state) {
  const auto& p = pool();
  for (auto _ : state) {
    double sink = 0.0;
    for (int k = 0; k < kAggregates; ++k) sink += sm::analyze_aggregate(p[k % p.size()], {}, "bench").aspect_ratio;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["aggregates"] = kAggregates;
}
BENCHMARK(BM_Analyze100k_StoredBonds)->Unit(benchmark::kSecond)->Iterations(3);

// Imported geometry: bonds detected by distance, then analysed.
void BM_Analyze100k_DetectBonds(benchmark::State& state) {
  const auto& p = pool();
  for (auto _ : state) {
    double sink = 0.0;
    for (int k = 0; k < kAggregates; ++k) {
      shearagg::Aggregate a;
      a.x = p[k % p.size()].x;
      a.bonds = sm::detect_bonds(a.x, 0.01);
      sink += sm::analyze_aggregate(a, {}, "bench").aspect_ratio;
    }
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_Analyze100k_DetectBonds)->Unit(benchmark::kSecond)->Iterations(3);

void BM_Statistics100k(benchmark::State& state) {
  const auto& p = pool();
  std::vector<sm::AggregateMorphology> m;
  for (int k = 0; k < kAggregates; ++k) m.push_back(sm::analyze_aggregate(p[k % p.size()], {}, "bench"));
  for (auto _ : state) benchmark::DoNotOptimize(sm::compute_statistics(m).d32);
}
BENCHMARK(BM_Statistics100k)->Unit(benchmark::kMillisecond);

// Text import of the 2000-aggregate pool (about 2e5 particle lines) with bond detection.
void BM_TextImport2000(benchmark::State& state) {
  std::vector<shearagg::Aggregate> bare = pool();
  for (auto& a : bare) a.bonds.clear();  // no bond lines: distance criterion
  const std::string text = sm::format_aggregate_text(bare, 5e-7);
  for (auto _ : state) benchmark::DoNotOptimize(sm::parse_aggregate_text(text, "bench.txt", {}).aggregates.size());
  state.counters["bytes"] = static_cast<double>(text.size());
}
BENCHMARK(BM_TextImport2000)->Unit(benchmark::kMillisecond);

// Fit with 2000 + 2000 bootstrap replicates on 10 000 aggregates in 3 realizations.
void BM_FitFractal10k(benchmark::State& state) {
  std::vector<sm::FitPoint> pts;
  shearagg::Rng rng(3, 0, shearagg::StreamPurpose::Test);
  for (int k = 0; k < 10000; ++k) {
    const double rg = 2.0 + 8.0 * rng.uniform();
    pts.push_back({1.3 * std::pow(rg, 1.9) * std::exp(0.1 * rng.normal()), rg, "r" + std::to_string(k % 3)});
  }
  for (auto _ : state) benchmark::DoNotOptimize(sm::fit_fractal(pts).d_f);
}
BENCHMARK(BM_FitFractal10k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
