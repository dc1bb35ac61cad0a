// Parameters of the colloidal interactions between primary particles (docs/model.md section 4):
// retarded van der Waals (E9), JKR contact with hysteresis (E10-E12) and, for population B,
// the Becker-Briesen tangential and torsional bond springs (E13-E15).
//
// ContactParams holds SI values exactly as in the run configuration (core/config.hpp,
// keys "interactions.*", "springs.*", "population"); ContactModel holds the same model in
// the internal dimensionless units of core/units.hpp (length a, time 1/gammadot, force
// 6 pi mu a^2 gammadot) plus the derived JKR constants. The conversion factors come from
// Units only (make_model).
#pragma once
#include <limits>
#include <string>

#include "core/settings.hpp"
#include "core/units.hpp"

namespace shearagg {
struct RunConfig;
}

namespace shearagg::contact {

// The settings "population" and "springs.yield", parsed with the configuration (core/settings.hpp).
using shearagg::PopulationModel;
using shearagg::YieldRule;

// No defaults and no ranges here: the schema (workflow/schemas/config.schema.json) is
// their one source. A ContactParams is made from a validated configuration
// (params_from_config) or from the schema's defaults (schema_defaults(), docs/model.md
// table 1); a caller may change fields afterwards, and validate() (called by make_model)
// checks them against the schema's ranges.
struct ContactParams {
  PopulationModel population{};  // config "population": A | B
  // --- E9, retarded van der Waals (config "interactions.*") ---
  double hamaker = kUnset;            // A_H, J: Hamaker constant solid-liquid-solid ("hamaker")
  double min_approach = kUnset;       // z0, m: minimum approach distance ("min_approach")
  double london_wavelength = kUnset;  // lambda, m: London wavelength of the retardation
  // Gap beyond which F_vdw is set to zero, m ("vdw_cutoff"; +infinity = no cut-off,
  // config null). See docs/contact.md "Far tail".
  double vdw_cutoff = kUnset;
  // --- E10-E12, JKR ---
  double surface_energy = kUnset;  // gamma_s, J/m^2 ("surface_energy")
  double youngs_modulus = kUnset;  // E, Pa: elastic modulus ("youngs_modulus")
  double poisson_ratio = kUnset;   // nu, 1: Poisson ratio ("poisson_ratio")
  // --- E13-E15, bond springs, population B only (config "springs.*") ---
  double k_t = kUnset;      // N/m: tangential spring stiffness
  double k_phi = kUnset;    // N m/rad: torsional spring stiffness
  double xi_max = kUnset;   // m: maximal tangential spring elongation
  double phi_max = kUnset;  // rad: maximal spring torsion
  YieldRule yield{};        // "springs.yield": reanchor | cap

  // The schema's defaults: params_from_config of a configuration without keys.
  static ContactParams schema_defaults();

  // Throws Error(ErrorKind::Config) naming the offending key (e.g.
  // "interactions.youngs_modulus") for a value outside the schema's type or range
  // (non-finite included).
  void validate() const;

 private:
  // Not a value until filled: NaN fails validate() (so make_model) if a field is missed.
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  ContactParams() {}  // user-provided, so not an aggregate: ContactParams{} does not compile
  friend ContactParams params_from_config(const RunConfig& config);
};

// From the validated run configuration (core/config.hpp): the values as they are.
ContactParams params_from_config(const RunConfig& config);

// The model in internal units (a = 1). All forces are in units of 6 pi mu a^2 gammadot,
// lengths (gaps) in units of a, stiffnesses in force/a, torsional stiffness in force*a/rad.
struct ContactModel {
  bool springs = false;  // population B
  // E9
  double hamaker = 0.0;                                         // A_H / (force*a), internal energy
  double z0 = 0.0;                                              // z0 / a
  double lambda = 0.0;                                          // lambda / a
  double vdw_cutoff = std::numeric_limits<double>::infinity();  // gap / a
  // E10-E12 (derived)
  double f_adh = 0.0;    // F_adh = (3/2) pi gamma_s a                      (E10)
  double b0 = 0.0;       // b0 = (9 pi gamma_s a^2 (1-nu^2) / (2E))^(1/3)   (E11)
  double h_scale = 0.0;  // b0^2 / a, the scale of h(F)                      (E11)
  double h_po = 0.0;     // pull-off gap (3 pi^2 gamma_s^2 a (1-nu^2)^2 / (8 E^2))^(1/3) (E12)
  // E13-E15
  double k_t = 0.0;
  double k_phi = 0.0;
  double xi_max = 0.0;
  double phi_max = 0.0;
  YieldRule yield = YieldRule::Reanchor;
  double rod_length = 2.0;  // 2a, the lever of E13-E14
};

// Validates `p` (Error Config) and converts through `units` (units.length must be the
// particle radius a; units.force the internal force unit).
ContactModel make_model(const ContactParams& p, const Units& units);

}  // namespace shearagg::contact
