#include "dem/resolve.hpp"

#include "core/error.hpp"
#include "dem/ballistic.hpp"
#include "dem/stokesian_dem.hpp"

namespace shearagg::dem {

DemSettings settings_for(const RunConfig& cfg, const ResolveOptions& opt) {
  DemSettings s = DemSettings::from_config(cfg);
  if (opt.integrator) s.integrator = *opt.integrator;
  s.quiet = opt.quiet;
  s.trajectory_path = opt.trajectory_path;
  s.trajectory_stride = opt.trajectory_stride;
  s.failure_dump_path = opt.failure_dump_path;
  return s;
}

double capped_encounter_duration(const Event& ev, double n_rot, bool* capped) {
  const double d = encounter_duration(ev, n_rot);
  *capped = !(d <= kMaxEncounterDuration);
  return *capped ? kMaxEncounterDuration : d;
}

void strip_wall_time(EncounterResult& res) {
  if (res.diagnostics.is_object() && res.diagnostics.contains("wall_seconds")) {
    if (res.diagnostics["wall_seconds"].is_number()) res.wall_seconds = res.diagnostics["wall_seconds"].get<double>();
    res.diagnostics.erase("wall_seconds");
  }
}

EncounterResult resolve_encounter(const Population& pop, const Event& ev, const RunConfig& cfg,
                                  const ResolveOptions& opt) {
  if (ev.snapshot_digest != population_digest(pop))
    fail(ErrorKind::Mismatch, "event " + std::to_string(ev.event_index) +
                                  ": snapshot_digest: the event was not drawn from this snapshot (digest " +
                                  ev.snapshot_digest + ", the snapshot's is " + population_digest(pop) + ")");
  if (ev.config_digest != cfg.digest)
    fail(ErrorKind::Mismatch, "event " + std::to_string(ev.event_index) +
                                  ": config_digest: the event was drawn with another configuration (digest " +
                                  ev.config_digest + ", the configuration's is " + cfg.digest + ")");
  if (opt.duration > kMaxEncounterDuration)
    fail(ErrorKind::Usage, "--duration " + std::to_string(opt.duration) + " exceeds the limit of " +
                               std::to_string(kMaxEncounterDuration) + " (1/gammadot)");
  EncounterSystem sys = place_pair(pop, ev, cfg);
  EncounterResult r;
  switch (opt.model.value_or(cfg.dem.model)) {
    case DemModel::Ballistic:
      r = resolve_ballistic(std::move(sys), ev, cfg);
      break;
    case DemModel::Merge:
      r = resolve_merge(std::move(sys), ev, cfg);
      break;
    case DemModel::Stokesian: {
      bool capped = false;
      const double duration = opt.duration >= 0 ? opt.duration : capped_encounter_duration(ev, cfg.dem.n_rot, &capped);
      r = resolve_stokesian(std::move(sys), ev, cfg, settings_for(cfg, opt), duration);
      if (capped) r.diagnostics["duration_capped"] = true;
      break;
    }
  }
  strip_wall_time(r);
  return r;
}

}  // namespace shearagg::dem
