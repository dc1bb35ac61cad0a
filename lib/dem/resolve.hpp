// dem-encounter's entry point: resolve one event with the configured model.
#pragma once
#include <string>

#include "core/config.hpp"
#include "population/encounter.hpp"
#include "population/population.hpp"

namespace shearagg::dem {

struct ResolveOptions {
  std::string model;  // overrides cfg.dem.model when not empty
  bool quiet = true;
};

EncounterResult resolve_encounter(const Population& pop, const Event& ev, const RunConfig& cfg,
                                  const ResolveOptions& opt);

}  // namespace shearagg::dem
