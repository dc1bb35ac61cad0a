// dem-encounter: resolve one Monte Carlo event (MODEL.md section 5).
#include "core/config.hpp"
#include "dem/resolve.hpp"
#include "population/snapshot_io.hpp"
#include "tool_main.hpp"

int main(int argc, char** argv) {
  using namespace shearagg;
  CLI::App app{
      "dem-encounter: simulate one encounter between the event's two aggregates and write the result.\n"
      "Models: stokesian (Stokesian-dynamics DEM, MODEL.md section 5), ballistic (straight streamline,\n"
      "rigid sticking at first contact), merge (verification stand-in: always aggregate).\n"
      "Output: encounter result (HDF5, SI units; docs/formats.md)."};
  add_standard_flags(app);
  std::string config, snapshot, event, out;
  dem::ResolveOptions opt;
  bool quiet = false;
  app.add_option("--config", config, "run configuration (JSON)")->required();
  app.add_option("--snapshot", snapshot, "population snapshot the event was drawn from (HDF5)")->required();
  app.add_option("--event", event, "event (JSON, from mc-schedule)")->required();
  app.add_option("--out", out, "encounter result to write (HDF5)")->required();
  app.add_option("--model", opt.model, "override dem.model of the config")
      ->check(CLI::IsMember({"stokesian", "ballistic", "merge"}));
  app.add_flag("--quiet", quiet, "no progress on stderr");
  return run_tool(app, "dem-encounter", argc, argv, [&] {
    opt.quiet = quiet;
    const RunConfig cfg = load_config(config);
    const Population pop = read_population(snapshot);
    const Event ev = read_event(event);
    write_encounter(out, dem::resolve_encounter(pop, ev, cfg, opt));
  });
}
