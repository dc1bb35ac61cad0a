#include "dem/resolve.hpp"

#include <chrono>
#include <filesystem>

#include "core/error.hpp"
#include "dem/ballistic.hpp"
#include "dem/encounter_checkpoint.hpp"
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
      DemSettings s = settings_for(cfg, opt);
      std::optional<EncounterCheckpoint> resume;
      using Clock = std::chrono::steady_clock;
      auto last_write = Clock::now();
      if (!opt.checkpoint_path.empty()) {
        const nlohmann::json identity = checkpoint_identity(ev, cfg, s, duration);
        resume = read_checkpoint(opt.checkpoint_path, identity, cfg.springs_enabled());
        if (resume) {
          s.resume_from = &*resume;
          if (!s.quiet)
            std::fprintf(stderr, "dem-encounter: continuing from %s at t = %g/gammadot (%lld steps done)\n",
                         opt.checkpoint_path.c_str(), resume->t, static_cast<long long>(resume->report.steps));
        }
        s.on_leg_end = [&, identity](const EncounterCheckpoint& c) {
          if (std::chrono::duration<double>(Clock::now() - last_write).count() < opt.checkpoint_seconds) return;
          write_checkpoint(opt.checkpoint_path, c, identity, cfg.units());
          last_write = Clock::now();
        };
      }
      try {
        r = resolve_stokesian(std::move(sys), ev, cfg, s, duration);
      } catch (const Error& e) {
        // simulate() refuses a checkpoint that does not fit the encounter: name the file
        const std::string what = e.what();
        if (resume && e.kind() == ErrorKind::Mismatch && what.rfind("checkpoint: ", 0) == 0)
          fail(ErrorKind::Mismatch, opt.checkpoint_path + ": " + what.substr(12));
        throw;
      }
      if (capped) r.diagnostics["duration_capped"] = true;
      break;
    }
  }
  strip_wall_time(r);
  return r;
}

}  // namespace shearagg::dem
