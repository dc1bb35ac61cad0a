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

// Every default is docs/model.md table 1 (the reference run).
struct ContactParams {
  PopulationModel population = PopulationModel::A;  // config "population": "A" | "B"
  // --- E9, retarded van der Waals (config "interactions.*") ---
  double hamaker = 0.97e-20;          // A_H, J: Hamaker constant solid-liquid-solid ("hamaker", >= 0)
  double min_approach = 0.165e-9;     // z0, m: minimum approach distance ("min_approach", > 0)
  double london_wavelength = 100e-9;  // lambda, m: London wavelength of the retardation (> 0)
  // Gap beyond which F_vdw is set to zero, m ("vdw_cutoff"; +infinity = no cut-off, the default;
  // config null). See docs/contact.md "Far tail".
  double vdw_cutoff = std::numeric_limits<double>::infinity();
  // --- E10-E12, JKR ---
  double surface_energy = 4.7e-3;  // gamma_s, J/m^2 ("surface_energy", > 0)
  double youngs_modulus = 3.4e9;   // E, Pa: elastic modulus ("youngs_modulus", > 0)
  double poisson_ratio = 0.5;      // nu, 1: Poisson ratio ("poisson_ratio", in [0, 0.5])
  // --- E13-E15, bond springs, population B only (config "springs.*") ---
  double k_t = 1.85e-5;                   // N/m: tangential spring stiffness (>= 0)
  double k_phi = 9.2e-18;                 // N m/rad: torsional spring stiffness (>= 0)
  double xi_max = 50e-9;                  // m: maximal tangential spring elongation (> 0)
  double phi_max = 0.10;                  // rad: maximal spring torsion (> 0)
  YieldRule yield = YieldRule::Reanchor;  // "springs.yield": "reanchor" | "cap"

  // Throws Error(ErrorKind::Config) naming the offending key (e.g. "interactions.youngs_modulus")
  // for a non-finite or out-of-range value.
  void validate() const;
};

// From the validated run configuration (core/config.hpp). Calls validate().
ContactParams params_from_config(const RunConfig& config);

// "reanchor" / "cap" <-> YieldRule; unknown names throw Error(Config) naming `key`.
YieldRule parse_yield_rule(const std::string& name, const std::string& key = "springs.yield");
const char* to_string(YieldRule rule);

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
