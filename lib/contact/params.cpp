#include "contact/params.hpp"

#include <cmath>
#include <sstream>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/schema.hpp"

namespace shearagg::contact {

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what, double value) {
  std::ostringstream os;
  os.precision(17);
  os << "contact parameter '" << key << "' " << what << ", got " << value;
  fail(ErrorKind::Config, os.str());
}

}  // namespace

void ContactParams::validate() const {
  // The parameters as the configuration document they come from, checked against the
  // schema's types and ranges (the rest of the document takes the schema's defaults).
  nlohmann::json doc = {
      {"config_version", 1},
      {"population", setting_name(population)},
      {"interactions",
       {{"hamaker", hamaker},
        {"min_approach", min_approach},
        {"london_wavelength", london_wavelength},
        // +infinity is "no cut-off", the configuration's null.
        {"vdw_cutoff",
         vdw_cutoff == std::numeric_limits<double>::infinity() ? nlohmann::json() : nlohmann::json(vdw_cutoff)},
        {"surface_energy", surface_energy},
        {"youngs_modulus", youngs_modulus},
        {"poisson_ratio", poisson_ratio}}},
      {"springs",
       {{"k_t", k_t}, {"k_phi", k_phi}, {"xi_max", xi_max}, {"phi_max", phi_max}, {"yield", setting_name(yield)}}}};
  validate_and_fill(doc, config_schema(), "contact parameters");
}

ContactParams ContactParams::schema_defaults() {
  static const ContactParams d =
      params_from_config(parse_config(nlohmann::json{{"config_version", 1}}, "the schema's defaults"));
  return d;
}

ContactParams params_from_config(const RunConfig& c) {
  ContactParams p;
  p.population = c.population;
  p.hamaker = c.interactions.hamaker;
  p.min_approach = c.interactions.min_approach;
  p.london_wavelength = c.interactions.london_wavelength;
  p.vdw_cutoff = c.interactions.vdw_cutoff ? *c.interactions.vdw_cutoff : std::numeric_limits<double>::infinity();
  p.surface_energy = c.interactions.surface_energy;
  p.youngs_modulus = c.interactions.youngs_modulus;
  p.poisson_ratio = c.interactions.poisson_ratio;
  p.k_t = c.springs.k_t;
  p.k_phi = c.springs.k_phi;
  p.xi_max = c.springs.xi_max;
  p.phi_max = c.springs.phi_max;
  p.yield = c.springs.yield;
  return p;
}

ContactModel make_model(const ContactParams& p, const Units& u) {
  p.validate();
  if (!(u.length > 0.0) || !std::isfinite(u.length)) bad("system.radius", "(units.length) must be > 0", u.length);
  if (!(u.force > 0.0) || !std::isfinite(u.force)) bad("units.force", "must be > 0", u.force);
  if (!(p.xi_max < 2.0 * u.length))
    bad("springs.xi_max", "must be smaller than the rod length 2a (the tangential elongation cannot exceed it)",
        p.xi_max);
  ContactModel m;
  m.springs = p.population == PopulationModel::B;
  // Internal units: a = 1 (u.length is the particle radius), so every "a" below is 1.
  m.hamaker = p.hamaker / u.energy();
  m.z0 = p.min_approach / u.length;
  m.lambda = p.london_wavelength / u.length;
  m.vdw_cutoff = std::isinf(p.vdw_cutoff) ? std::numeric_limits<double>::infinity() : p.vdw_cutoff / u.length;
  const double gamma = p.surface_energy / u.surface_energy();
  const double young = p.youngs_modulus / u.pressure();
  const double one_m_nu2 = 1.0 - p.poisson_ratio * p.poisson_ratio;
  m.f_adh = 1.5 * M_PI * gamma;                                                                           // E10
  m.b0 = std::cbrt(9.0 * M_PI * gamma * one_m_nu2 / (2.0 * young));                                       // E11
  m.h_scale = m.b0 * m.b0;                                                                                // b0^2/a, E11
  m.h_po = std::cbrt(3.0 * M_PI * M_PI * gamma * gamma * one_m_nu2 * one_m_nu2 / (8.0 * young * young));  // E12
  m.k_t = p.k_t / u.stiffness();
  m.k_phi = p.k_phi / u.torsional_stiffness();
  m.xi_max = p.xi_max / u.length;
  m.phi_max = p.phi_max;
  m.yield = p.yield;
  m.rod_length = 2.0;
  return m;
}

}  // namespace shearagg::contact
