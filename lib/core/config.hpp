// The run configuration: one JSON document with every parameter of a run
// (docs/model.md table 1, contact model, numerical settings, seed). Keys, types, ranges,
// defaults and units are defined once, in workflow/schemas/config.schema.json,
// which is embedded in the library at build time; docs/config.md documents it.
// All values here are SI, exactly as in the file; Units converts to internal.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/settings.hpp"
#include "core/units.hpp"

namespace shearagg {

struct SystemConfig {
  double radius;            // a, m
  double volume_fraction;   // phi
  std::int64_t n0;          // N0
  double shear_rate;        // gammadot, 1/s
  double viscosity;         // mu, Pa s
  double liquid_density;    // kg/m^3
  double particle_density;  // kg/m^3
};

struct InteractionConfig {
  double hamaker;                    // A_H, J
  double min_approach;               // z0, m
  double london_wavelength;          // lambda, m
  std::optional<double> vdw_cutoff;  // gap, m; nullopt = no cut-off
  double surface_energy;             // gamma_s, J/m^2
  double youngs_modulus;             // E, Pa
  double poisson_ratio;              // nu
};

struct SpringConfig {
  double k_t;       // N/m
  double k_phi;     // N m/rad
  double xi_max;    // m
  double phi_max;   // rad
  YieldRule yield;  // "reanchor" | "cap"
};

struct HydroConfig {
  double lubrication_cutoff;            // delta, m
  double lubrication_range;             // m
  double far_field_refresh;             // fraction
  FarFieldCoupling far_field_coupling;  // "reused" | "exact" (docs/hydro.md "Two aggregates")
};

struct McConfig {
  double eps_monomer;
  double eps_other;
  double start_distance_factor;
  double doubling_threshold;
  Orientation orientation;    // "keep" | "random"
  KernelKind kernel;          // "encounter" | "constant" | "sum" | "product"
  double kernel_coefficient;  // m^3/s
};

struct DemConfig {
  DemModel model;            // "stokesian" | "ballistic" | "merge"
  DemIntegrator integrator;  // "implicit" | "explicit-paper" (never a development value)
  double dt_base;            // s
  double n_rot;
  double abs_tol;  // local error tolerance, units of a (rad for rotations)
  std::int64_t max_steps;
};

struct RunConfig {
  PopulationModel population = PopulationModel::A;  // "A" | "B"
  std::uint64_t seed = 0;
  SystemConfig system{};
  InteractionConfig interactions{};
  SpringConfig springs{};
  HydroConfig hydro{};
  McConfig mc{};
  DemConfig dem{};
  nlohmann::json document;  // the validated document with every default filled in
  std::string digest;       // FNV-1a 64 of the canonical dump of `document`

  Units units() const { return Units::from_physical(system.radius, system.shear_rate, system.viscosity); }
  bool springs_enabled() const { return population == PopulationModel::B; }
};

// The embedded schema (workflow/schemas/config.schema.json).
const nlohmann::json& config_schema();

// Validates, fills defaults, and converts. `source` names the origin in messages.
RunConfig parse_config(nlohmann::json doc, const std::string& source);
// Reads and parses a JSON file; errors name the file.
RunConfig load_config(const std::string& path);

// FNV-1a 64-bit digest as 16 hex characters.
std::string fnv1a_hex(const std::string& bytes);

}  // namespace shearagg
