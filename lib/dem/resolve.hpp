// dem-encounter's entry point: resolve one event with the configured model.
#pragma once
#include <optional>
#include <string>

#include "core/config.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg::dem {

struct ResolveOptions {
  std::optional<DemModel> model;            // overrides cfg.dem.model when set
  std::optional<DemIntegrator> integrator;  // overrides cfg.dem.integrator when set
  bool quiet = true;                        // no progress on stderr
  std::string trajectory_path;  // trajectory (stokesian model; .xyz or .xdmf/.h5, dem/trajectory.hpp), empty: none
  int trajectory_stride = 100;
  std::string failure_dump_path;  // JSON dump of the last state on numerical failure
  double duration = -1;           // override of the E20 duration (1/gammadot); < 0: E20
  // Checkpoint (stokesian model; encounter_checkpoint.hpp): continue from this file if it
  // exists (it must belong to this encounter), write it after a leg once checkpoint_seconds
  // of wall time have passed since the start or the last write, remove it when the result
  // is written. Empty: none.
  std::string checkpoint_path;
  double checkpoint_seconds = 600;
};

// The longest encounter simulated (units of 1/gammadot). The E20 duration grows as
// 1/|y0| and is unbounded for an offset on the stagnation streamline (y0 = 0, a valid
// draw of E7); it is capped here and the cap is recorded in the diagnostics
// ("duration_capped"). With the defaults (start factor 5, n_rot = 8: E20 = 4 R_ij/|y0|
// + 32 pi) the cap is reached for |y0| < 4.4e-3 R_ij, i.e. with probability
// (4.4e-3/eps)^2 < 8e-5 per event (E7: density of y proportional to |y| on |y| <= eps R_ij);
// those encounters are cut short (j arrives late or not at all, fewer rotations after
// contact), so their outcome may differ from an uncapped simulation. --duration may
// not exceed the cap.
constexpr double kMaxEncounterDuration = 1000.0;

// The E20 duration of the event, capped at kMaxEncounterDuration (*capped tells).
double capped_encounter_duration(const Event& ev, double n_rot, bool* capped);

struct DemSettings;
// The Stokesian DEM's settings: the config's, overridden by the command-line options.
DemSettings settings_for(const RunConfig& cfg, const ResolveOptions& opt);

// Resolves the event. The result carries the digests of the snapshot, the event and
// the configuration; wall-clock time is kept out of it (res.wall_seconds, reported on
// stderr by dem-encounter) so identical inputs give byte-identical files.
EncounterResult resolve_encounter(const Population& pop, const Event& ev, const RunConfig& cfg,
                                  const ResolveOptions& opt);

// Moves the wall-clock diagnostics out of the result's diagnostics into res.wall_seconds.
void strip_wall_time(EncounterResult& res);

}  // namespace shearagg::dem
