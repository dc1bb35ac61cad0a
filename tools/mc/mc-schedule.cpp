// mc-schedule: draw the next Monte Carlo event (docs/model.md E2-E7) from a snapshot.
#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "mc/monte_carlo.hpp"
#include "population/snapshot_io.hpp"
#include "tool_main.hpp"

int main(int argc, char** argv) {
  using namespace shearagg;
  CLI::App app{
      "mc-schedule: draw the next encounter event from a population snapshot.\n"
      "Computes the pair frequencies E2 (f_ij = (4/3) gammadot eps^3 R_ij^3 / DeltaV), the waiting time E4,\n"
      "the pair E5-E6 and the initial offset E7, from the random stream (seed, event index).\n"
      "Output: event JSON with SI values (s, 1/s, m); see docs/formats.md."};
  add_standard_flags(app);
  std::string config, snapshot, out;
  app.add_option("--config", config, "run configuration (JSON, docs/config.md)")->required();
  app.add_option("--snapshot", snapshot, "population snapshot (HDF5)")->required();
  app.add_option("--out", out, "event file to write (JSON)")->required();
  return run_tool(app, "mc-schedule", argc, argv, [&] {
    require_distinct_paths({config, snapshot}, {out});
    const RunConfig cfg = load_config(config);
    const Population pop = read_population(snapshot);
    check_run_invariants(pop, snapshot);
    if (pop.config_digest != cfg.digest)
      fail(ErrorKind::Mismatch, snapshot + ": the snapshot was made with another configuration than " + config +
                                    " (config digest " + pop.config_digest + " vs " + cfg.digest + ")");
    write_event(out, mc::schedule_event(pop, cfg));
  });
}
