// mc-schedule: draw the next Monte Carlo event (docs/model.md E2-E7) from a snapshot, or
// make it by hand (--pair, --offset).
#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "handmade/handmade.hpp"
#include "mc/monte_carlo.hpp"
#include "population/snapshot_io.hpp"
#include "tool_main.hpp"

int main(int argc, char** argv) {
  using namespace shearagg;
  CLI::App app{
      "mc-schedule: draw the next encounter event from a population snapshot.\n"
      "Computes the pair frequencies E2 (f_ij = (4/3) gammadot eps^3 R_ij^3 / DeltaV), the waiting time E4,\n"
      "the pair E5-E6 and the initial offset E7, from the random stream (seed, event index).\n"
      "--pair I J --offset X Y Z: a hand-made event, the chosen pair and offset (metres, as in the event file)\n"
      "instead of drawn ones, everything else as drawn; dem-encounter and population-update accept it.\n"
      "Output: event JSON with SI values (s, 1/s, m); see docs/formats.md."};
  add_standard_flags(app);
  std::string config, snapshot, out;
  std::vector<std::int64_t> pair;
  std::vector<double> offset;
  app.add_option("--config", config, "run configuration (JSON, docs/config.md)")->required();
  app.add_option("--snapshot", snapshot, "population snapshot (HDF5)")->required();
  app.add_option("-o,--out", out, "event file to write (JSON)")->required();
  auto* o_pair =
      app.add_option("--pair", pair, "hand-made event: ids I J of the pair (I is put at the origin)")->expected(2);
  auto* o_offset = app.add_option("--offset", offset,
                                  "hand-made event: (x0, y0, z0) of J's centre of mass relative to I's, in metres "
                                  "(x vorticity, y gradient, z flow: u = gammadot y e_z; upstream is z0 y0 < 0)")
                       ->expected(3);
  o_pair->needs(o_offset);
  o_offset->needs(o_pair);
  return run_tool(app, "mc-schedule", argc, argv, [&] {
    require_distinct_paths({config, snapshot}, {out});
    const RunConfig cfg = load_config(config);
    const Population pop = read_population(snapshot);
    check_run_invariants(pop, snapshot);
    if (pop.config_digest != cfg.digest)
      fail(ErrorKind::Mismatch, snapshot + ": the snapshot was made with another configuration than " + config +
                                    " (config digest " + pop.config_digest + " vs " + cfg.digest + ")");
    if (pair.empty()) {
      write_event(out, mc::schedule_event(pop, cfg));
    } else {
      const Vec3 x0 = Vec3(offset[0], offset[1], offset[2]) / pop.units.length;  // metres -> a
      write_event(out, hand_made_event(pop, cfg, pair[0], pair[1], x0, snapshot));
    }
  });
}
