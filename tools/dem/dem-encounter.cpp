// dem-encounter: resolve one Monte Carlo event (docs/model.md section 5).
#include <cmath>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "dem/resolve.hpp"
#include "dem/result_check.hpp"
#include "dem/stokesian_dem.hpp"
#include "dem/trajectory.hpp"
#include "population/snapshot_io.hpp"
#include "tool_main.hpp"

namespace {

// A CLI11 check that accepts the configuration names of setting E (the one table of
// core/settings.hpp) and, for a development value, says that it is one.
template <class E>
CLI::Validator setting_check() {
  std::string names;
  for (const auto& [v, n] : shearagg::SettingNames<E>::names) names += (names.empty() ? "" : ",") + std::string(n);
  return CLI::Validator(
      [](std::string& name) {
        return shearagg::setting_from_name<E>(name) ? std::string() : shearagg::setting_name_problem<E>(name);
      },
      "{" + names + "}");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace shearagg;
  CLI::App app{
      "dem-encounter: simulate one encounter between the event's two aggregates and write the result.\n"
      "Models: stokesian (Stokesian-dynamics DEM, docs/model.md section 5; the default of the config),\n"
      "ballistic (straight streamline, rigid sticking at first contact), merge (verification stand-in).\n"
      "Integrators of the stokesian model: implicit (default, ROS2 with error control and contact event\n"
      "location) or explicit-paper (explicit Euler with the E19 step; the published reference).\n"
      "The encounter lasts the E20 duration gammadot t_s = (|z0| - R_ij)/|y0| + 4 pi n_rot unless --duration.\n"
      "Output: encounter result (HDF5, SI units; docs/formats.md)."};
  add_standard_flags(app);
  std::string config, snapshot, event, out, model_name, integrator_name;
  dem::ResolveOptions opt;
  bool quiet = false, single = false;
  std::int64_t aggregate = -1;
  app.add_option("--config", config, "run configuration (JSON)")->required();
  app.add_option("--snapshot", snapshot, "population snapshot the event was drawn from (HDF5)")->required();
  app.add_option("--event", event, "event (JSON, from mc-schedule)");
  app.add_option("-o,--out", out, "encounter result to write (HDF5)")->required();
  app.add_option("--model", model_name, "override dem.model of the config")->check(setting_check<DemModel>());
  app.add_option("--integrator", integrator_name, "override dem.integrator of the config")
      ->check(setting_check<DemIntegrator>());
  app.add_option("--duration", opt.duration, "simulated time in units of 1/gammadot (default: E20)");
  app.add_option("--trajectory", opt.trajectory_path,
                 "write a trajectory: X.xyz extended XYZ (um; OVITO, ASE), X.xdmf or X.h5 the pair X.xdmf + X.h5 "
                 "(SI; ParaView); docs/formats.md");
  app.add_option("--stride", opt.trajectory_stride, "steps between trajectory frames")->capture_default_str();
  app.add_flag("--single", single, "single-aggregate mode: --aggregate-id ID alone in shear for --duration");
  app.add_option("--aggregate-id", aggregate, "id of the aggregate for --single");
  add_renamed_option(app, "--aggregate", "--aggregate-id ID");
  app.add_option("--checkpoint", opt.checkpoint_path,
                 "checkpoint file (JSON): continue the encounter from it if it exists, write it after a leg of the "
                 "encounter every --checkpoint-every seconds, remove it when the result is written; the result is "
                 "the uninterrupted one bit for bit (docs/dem.md \"Legs and checkpoints\")");
  app.add_option("--checkpoint-every", opt.checkpoint_seconds, "wall seconds between checkpoint writes")
      ->capture_default_str();
  app.add_flag("--quiet", quiet, "no progress on stderr");
  return run_tool(app, "dem-encounter", argc, argv, [&] {
    opt.quiet = quiet;
    if (app.count("--model")) opt.model = setting_from_name<DemModel>(model_name);  // checked by the parser
    if (app.count("--integrator")) opt.integrator = setting_from_name<DemIntegrator>(integrator_name);
    // No silent leniency: a stride below 1 or a duration that is not a finite positive
    // time would otherwise be replaced by a default or run forever.
    if (opt.trajectory_stride < 1)
      fail(ErrorKind::Usage, "--stride must be >= 1 (got " + std::to_string(opt.trajectory_stride) + ")");
    if (app.count("--duration") && !(std::isfinite(opt.duration) && opt.duration > 0))
      fail(ErrorKind::Usage, "--duration must be a finite positive time in units of 1/gammadot");
    opt.failure_dump_path = out + ".failed.json";
    std::vector<std::string> outputs = dem::trajectory_files(opt.trajectory_path);  // Usage error: bad extension
    outputs.insert(outputs.begin(), {out, opt.failure_dump_path});
    if (!opt.checkpoint_path.empty()) outputs.push_back(opt.checkpoint_path);
    require_distinct_paths({config, snapshot, event}, outputs);
    const RunConfig cfg = load_config(config);
    // An option the chosen mode does not use is an error, not silently ignored.
    const DemModel model = single ? DemModel::Stokesian : opt.model.value_or(cfg.dem.model);
    if (single && (app.count("--model") || !event.empty()))
      fail(ErrorKind::Usage,
           "--single simulates one aggregate with the stokesian model: it takes no --model or --event");
    if (!single && app.count("--aggregate-id")) fail(ErrorKind::Usage, "--aggregate-id is for --single");
    if (model != DemModel::Stokesian) {
      for (const char* o : {"--trajectory", "--integrator", "--duration"})
        if (app.count(o))
          fail(ErrorKind::Usage, std::string(o) + " needs the stokesian model: the " + setting_name(model) +
                                     " model has no time steps (it moves j rigidly to its first contact)");
    }
    if (!opt.checkpoint_path.empty() && (single || model != DemModel::Stokesian))
      fail(ErrorKind::Usage, "--checkpoint is for an event with the stokesian model (not --single, not " +
                                 std::string(setting_name(model)) + ")");
    if (app.count("--checkpoint-every") && opt.checkpoint_path.empty())
      fail(ErrorKind::Usage, "--checkpoint-every needs --checkpoint");
    if (!(std::isfinite(opt.checkpoint_seconds) && opt.checkpoint_seconds >= 0))
      fail(ErrorKind::Usage, "--checkpoint-every must be a finite time >= 0 (seconds)");
    if (app.count("--stride") && opt.trajectory_path.empty())
      fail(ErrorKind::Usage, "--stride sets the steps between trajectory frames: it needs --trajectory");
    require_writable_folder(out);  // before the simulation, not after it
    if (!opt.checkpoint_path.empty()) require_writable_folder(opt.checkpoint_path);
    const Population pop = read_population(snapshot);
    check_run_invariants(pop, snapshot);
    if (single) {
      if (pop.config_digest != cfg.digest)
        fail(ErrorKind::Mismatch, snapshot + ": the snapshot was made with another configuration than " + config +
                                      " (config digest " + pop.config_digest + " vs " + cfg.digest + ")");
      if (aggregate < 0 || opt.duration < 0)
        fail(ErrorKind::Usage, "--single needs --aggregate-id ID and --duration T");
      if (opt.duration > dem::kMaxEncounterDuration)
        fail(ErrorKind::Usage,
             "--duration exceeds the limit of " + std::to_string(dem::kMaxEncounterDuration) + " (1/gammadot)");
      EncounterResult r = dem::simulate_single(pop, aggregate, opt.duration, cfg, dem::settings_for(cfg, opt));
      r.config_digest = cfg.digest;
      dem::strip_wall_time(r);
      write_encounter(out, r);
      if (!quiet && r.wall_seconds >= 0) std::cerr << "dem-encounter: wall time " << r.wall_seconds << " s\n";
      return;
    }
    if (event.empty()) fail(ErrorKind::Usage, "--event is required (or use --single)");
    const Event ev = read_event(event);
    dem::check_event_belongs(pop, ev, cfg, snapshot, event);  // names the event file and field
    EncounterResult r;
    try {
      r = dem::resolve_encounter(pop, ev, cfg, opt);
    } catch (const Error& e) {
      // a checkpoint of another encounter names itself
      if (e.kind() != ErrorKind::Mismatch ||
          (!opt.checkpoint_path.empty() && std::string(e.what()).rfind(opt.checkpoint_path + ":", 0) == 0))
        throw;
      fail(ErrorKind::Mismatch, event + " and " + snapshot + ": " + e.what());
    }
    write_encounter(out, r);
    if (!opt.checkpoint_path.empty()) {  // used up; a checkpoint left behind is only refused later
      std::error_code ec;
      std::filesystem::remove(opt.checkpoint_path, ec);
      if (ec)
        std::cerr << "dem-encounter: warning: cannot remove " << opt.checkpoint_path << ": " << ec.message() << "\n";
    }
    // Wall time is not part of the result file (identical inputs, identical bytes).
    if (!quiet && r.wall_seconds >= 0) std::cerr << "dem-encounter: wall time " << r.wall_seconds << " s\n";
  });
}
