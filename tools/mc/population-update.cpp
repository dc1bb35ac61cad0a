// population-update: create the initial population, or apply an encounter result.
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "dem/result_check.hpp"
#include "handmade/handmade.hpp"
#include "mc/monte_carlo.hpp"
#include "population/history_csv.hpp"
#include "population/snapshot_io.hpp"
#include "tool_main.hpp"

int main(int argc, char** argv) {
  using namespace shearagg;
  CLI::App app{
      "population-update: create the initial population (--init) or apply one encounter result.\n"
      "--init: N0 monomers, DeltaV = N0 (4/3) pi a^3 / phi (docs/model.md section 2); with --aggregates FILE\n"
      "the aggregates of a text aggregate list instead (analyze-morphology's format, N0 = its particles; bonds\n"
      "by the DEM's contact rule, population-B springs unstrained; docs/tools.md).\n"
      "Update: replaces the event's pair by the aggregates the encounter returns, advances time by the\n"
      "waiting time, doubles DeltaV and clones every aggregate when N_a < doubling_threshold * N0, and\n"
      "appends a history row. Refuses an encounter result that does not match the event and snapshot.\n"
      "--export-history: writes the history table of --snapshot as CSV to -o (docs/formats.md, \"History CSV\"),\n"
      "no configuration needed."};
  add_standard_flags(app);
  std::string config, snapshot, event, encounter, out, csv, aggregates;
  bool init = false, export_history = false;
  app.add_flag("--init", init, "create the initial population from the config");
  app.add_flag("--export-history", export_history,
               "write the history table of --snapshot as CSV to -o (SI units) and nothing else");
  app.add_option("--config", config, "run configuration (JSON; required except with --export-history)");
  app.add_option("--snapshot", snapshot, "current population snapshot (HDF5)");
  app.add_option("--event", event, "event (JSON, from mc-schedule)");
  app.add_option("--encounter", encounter, "encounter result (HDF5, from dem-encounter)");
  app.add_option("--aggregates", aggregates,
                 "with --init: the initial aggregates, a text aggregate list ('<aggregate_id> <x> <y> <z>' per "
                 "particle, optional 'units a|m', 'radius <m>', 'bond <id> <p> <q>'; docs/morphology.md)");
  app.add_option("-o,--out", out, "next population snapshot to write (HDF5; with --export-history the CSV)")
      ->required();
  app.add_option("--history-csv", csv, "also write the whole history table as CSV (SI units)");
  return run_tool(app, "population-update", argc, argv, [&] {
    require_distinct_paths({config, snapshot, event, encounter, aggregates}, {out, csv});
    if (export_history) {
      if (init || !event.empty() || !encounter.empty() || !aggregates.empty() || !csv.empty() || !config.empty())
        fail(ErrorKind::Usage, "--export-history takes only --snapshot and -o");
      if (snapshot.empty()) fail(ErrorKind::Usage, "--export-history needs --snapshot");
      const Population pop = read_population(snapshot);
      check_run_invariants(pop, snapshot);
      write_text_atomically(out, history_csv(pop));
      return;
    }
    if (config.empty()) fail(ErrorKind::Usage, "--config is required");
    if (init && (!snapshot.empty() || !event.empty() || !encounter.empty()))
      fail(ErrorKind::Usage, "--init takes no --snapshot, --event or --encounter");
    if (!init && !aggregates.empty())
      fail(ErrorKind::Usage, "--aggregates gives the initial population: it needs --init");
    const RunConfig cfg = load_config(config);
    Population pop;
    if (init) {
      pop = aggregates.empty() ? mc::initial_population(cfg) : read_population_text(cfg, aggregates, config);
    } else {
      if (snapshot.empty() || event.empty() || encounter.empty())
        fail(ErrorKind::Usage, "an update needs --snapshot, --event and --encounter (or use --init)");
      pop = read_population(snapshot);
      check_run_invariants(pop, snapshot);
      if (pop.config_digest != cfg.digest)
        fail(ErrorKind::Mismatch, snapshot + ": the snapshot was made with another configuration than " + config);
      const Event ev = read_event(event);
      const EncounterResult res = read_encounter(encounter);
      dem::check_event_belongs(pop, ev, cfg, snapshot, event);
      dem::check_result_belongs(pop, ev, res, cfg, encounter);
      try {
        mc::apply_encounter(pop, ev, res, cfg);
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::Mismatch) throw;
        fail(ErrorKind::Mismatch, encounter + " does not match " + event + " and " + snapshot + ": " + e.what());
      }
    }
    write_population(out, pop);
    if (!csv.empty()) write_text_atomically(csv, history_csv(pop));
  });
}
