#include "dem/resolve.hpp"

#include "core/error.hpp"
#include "dem/ballistic.hpp"
#include "dem/stokesian_dem.hpp"
#include "mc/monte_carlo.hpp"

namespace shearagg::dem {

DemSettings settings_for(const RunConfig& cfg, const ResolveOptions& opt) {
  DemSettings s = DemSettings::from_config(cfg);
  if (!opt.integrator.empty()) s.integrator = opt.integrator;
  s.quiet = opt.quiet;
  s.trajectory_path = opt.trajectory_path;
  s.trajectory_stride = opt.trajectory_stride;
  s.failure_dump_path = opt.failure_dump_path;
  return s;
}

EncounterResult resolve_encounter(const Population& pop, const Event& ev, const RunConfig& cfg,
                                  const ResolveOptions& opt) {
  if (ev.snapshot_digest != mc::population_digest(pop))
    fail(ErrorKind::Mismatch, "the event was not drawn from this snapshot (digest differs)");
  if (ev.config_digest != cfg.digest)
    fail(ErrorKind::Mismatch, "the event was drawn with another configuration (digest differs)");
  const std::string model = opt.model.empty() ? cfg.dem.model : opt.model;
  EncounterSystem sys = place_pair(pop, ev, cfg);
  if (model == "ballistic") return resolve_ballistic(std::move(sys), ev, cfg);
  if (model == "merge") return resolve_merge(std::move(sys), ev, cfg);
  if (model == "stokesian") {
    return resolve_stokesian(std::move(sys), ev, cfg, settings_for(cfg, opt), opt.duration);
  }
  fail(ErrorKind::Usage, "unknown model '" + model + "'");
}

}  // namespace shearagg::dem
