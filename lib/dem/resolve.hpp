// dem-encounter's entry point: resolve one event with the configured model.
#pragma once
#include <string>

#include "core/config.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg::dem {

struct ResolveOptions {
  std::string model;            // overrides cfg.dem.model when not empty
  std::string integrator;       // overrides cfg.dem.integrator when not empty
  bool quiet = true;            // no progress on stderr
  std::string trajectory_path;  // trajectory (stokesian model; .xyz or .xdmf/.h5, dem/trajectory.hpp), empty: none
  int trajectory_stride = 100;
  std::string failure_dump_path;  // JSON dump of the last state on numerical failure
  double duration = -1;           // override of the E20 duration (1/gammadot); < 0: E20
};

struct DemSettings;
// The Stokesian DEM's settings: the config's, overridden by the command-line options.
DemSettings settings_for(const RunConfig& cfg, const ResolveOptions& opt);

EncounterResult resolve_encounter(const Population& pop, const Event& ev, const RunConfig& cfg,
                                  const ResolveOptions& opt);

}  // namespace shearagg::dem
