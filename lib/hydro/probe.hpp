// Core of the `stokes-probe` debugging tool: one configuration in, its Stokesian
// dynamics motion out (JSON). See docs/hydro.md ("stokes-probe") for the format.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace shearagg::hydro {

// Input keys: "positions" [[x,y,z],...] (required, internal units of length a),
// "groups" [[i,j,...],...] (optional rigid groups), "forces", "torques" [[..],...]
// (optional, per particle, default 0), "shear_rate" (default 1), "params" (optional
// HydroParams fields: radius, viscosity, lubrication_cutoff, lubrication_full_gap,
// lubrication_range, min_gap). Unknown keys are errors. Throws Error(Input)
// "source: key 'k': ..." naming the offending key (or Error(Numerical) from the solve).
nlohmann::json run_probe(const nlohmann::json& in, const std::string& source = "stokes-probe input");

}  // namespace shearagg::hydro
