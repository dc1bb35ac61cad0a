// Core of the `stokes-probe` debugging tool: one configuration in, its Stokesian
// dynamics motion out (JSON). See docs/hydro.md ("stokes-probe") for the format.
#pragma once
#include <nlohmann/json.hpp>

namespace shearagg::hydro {

// Input keys: "positions" [[x,y,z],...] (required, internal units of length a),
// "groups" [[i,j,...],...] (optional rigid groups), "forces", "torques" [[..],...]
// (optional, per particle, default 0), "shear_rate" (default 1), "params" (optional
// HydroParams fields: radius, viscosity, lubrication_cutoff, lubrication_full_gap,
// lubrication_range, min_gap). Throws Error(Input) naming the offending key.
nlohmann::json run_probe(const nlohmann::json& in);

}  // namespace shearagg::hydro
