#include "contact/params.hpp"

#include <cmath>
#include <sstream>

#include "core/config.hpp"
#include "core/error.hpp"

namespace shearagg::contact {

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what, double value) {
  std::ostringstream os;
  os.precision(17);
  os << "contact parameter '" << key << "' " << what << ", got " << value;
  fail(ErrorKind::Config, os.str());
}

void require_finite(const std::string& key, double v) {
  if (!std::isfinite(v)) bad(key, "must be finite", v);
}
void require_positive(const std::string& key, double v) {
  require_finite(key, v);
  if (!(v > 0.0)) bad(key, "must be > 0", v);
}
void require_non_negative(const std::string& key, double v) {
  require_finite(key, v);
  if (!(v >= 0.0)) bad(key, "must be >= 0", v);
}

}  // namespace

void ContactParams::validate() const {
  require_non_negative("interactions.hamaker", hamaker);
  require_positive("interactions.min_approach", min_approach);
  require_positive("interactions.london_wavelength", london_wavelength);
  if (std::isnan(vdw_cutoff) || !(vdw_cutoff > 0.0))
    bad("interactions.vdw_cutoff", "must be > 0 (or +infinity / null for no cut-off)", vdw_cutoff);
  require_positive("interactions.surface_energy", surface_energy);
  require_positive("interactions.youngs_modulus", youngs_modulus);
  require_finite("interactions.poisson_ratio", poisson_ratio);
  if (poisson_ratio < 0.0 || poisson_ratio > 0.5)
    bad("interactions.poisson_ratio", "must lie in [0, 0.5]", poisson_ratio);
  require_non_negative("springs.k_t", k_t);
  require_non_negative("springs.k_phi", k_phi);
  require_positive("springs.xi_max", xi_max);
  require_positive("springs.phi_max", phi_max);
  if (yield != YieldRule::Reanchor && yield != YieldRule::Cap)
    fail(ErrorKind::Config, "contact parameter 'springs.yield' has an unknown value");
  if (population != PopulationModel::A && population != PopulationModel::B)
    fail(ErrorKind::Config, "contact parameter 'population' has an unknown value");
}

YieldRule parse_yield_rule(const std::string& name, const std::string& key) {
  if (const auto rule = setting_from_name<YieldRule>(name)) return *rule;
  fail(ErrorKind::Config, "contact parameter '" + key + "' must be \"reanchor\" or \"cap\", got \"" + name + "\"");
}

const char* to_string(YieldRule rule) { return setting_name(rule); }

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
  p.validate();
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
