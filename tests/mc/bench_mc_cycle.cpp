// Benchmark: one Monte Carlo event's bookkeeping as the workflow runs it,
// whole-process wall time including HDF5 I/O: mc-schedule + population-update,
// with N_a = 300 aggregates (a 400-particle population after 100 ballistic events).
// The in-process cost of the same two steps is measured separately.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/config.hpp"
#include "dem/resolve.hpp"
#include "mc/monte_carlo.hpp"
#include "population/snapshot_io.hpp"

using namespace shearagg;
namespace fs = std::filesystem;

namespace {

struct Setup {
  std::string dir;
  RunConfig cfg;
  Population pop;
  Setup() {
    dir = (fs::temp_directory_path() / "shearagg-bench-mc").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    const char* text = R"({"config_version": 1, "seed": 1, "system": {"n0": 400}, "dem": {"model": "ballistic"}})";
    std::ofstream(dir + "/run.json") << text;
    cfg = parse_config(nlohmann::json::parse(text), "bench");
    pop = mc::initial_population(cfg);
    while (pop.aggregates.size() > 300) {
      const Event ev = mc::schedule_event(pop, cfg);
      mc::apply_encounter(pop, ev, dem::resolve_encounter(pop, ev, cfg, {}), cfg);
    }
    write_population(dir + "/s.h5", pop);
    const Event ev = mc::schedule_event(pop, cfg);
    write_event(dir + "/e.json", ev);
    write_encounter(dir + "/r.h5", dem::resolve_encounter(pop, ev, cfg, {}));
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

void run(const std::string& cmd) {
  if (std::system(cmd.c_str()) != 0) std::abort();
}

}  // namespace

static void BM_ScheduleAndUpdateProcesses(benchmark::State& state) {
  Setup& s = setup();
  const std::string t = SHEARAGG_TOOL_DIR;
  const std::string sched = "cd " + s.dir + " && " + t + "/mc-schedule --config run.json --snapshot s.h5 --out e.json";
  const std::string upd =
      "cd " + s.dir + " && " + t +
      "/population-update --config run.json --snapshot s.h5 --event e.json --encounter r.h5 --out s1.h5";
  for (auto _ : state) {
    run(sched);
    run(upd);
  }
  state.counters["N_a"] = static_cast<double>(s.pop.aggregates.size());
}
BENCHMARK(BM_ScheduleAndUpdateProcesses)->Unit(benchmark::kMillisecond)->MinTime(2.0);

static void BM_ScheduleAndUpdateInProcess(benchmark::State& state) {
  Setup& s = setup();
  const EncounterResult r = read_encounter(s.dir + "/r.h5");
  for (auto _ : state) {
    Population p = read_population(s.dir + "/s.h5");
    const Event ev = mc::schedule_event(p, s.cfg);
    mc::apply_encounter(p, ev, r, s.cfg);
    write_population(s.dir + "/s2.h5", p);
  }
}
BENCHMARK(BM_ScheduleAndUpdateInProcess)->Unit(benchmark::kMillisecond);

static void BM_PairRatesAndChoice(benchmark::State& state) {
  Setup& s = setup();
  const mc::Kernel k = mc::Kernel::from_config(s.cfg);
  double u = 0.37;
  for (auto _ : state) {
    mc::PairRates rates(s.pop.aggregates, k, s.pop.delta_v);
    benchmark::DoNotOptimize(rates.choose(u));
  }
}
BENCHMARK(BM_PairRatesAndChoice)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
