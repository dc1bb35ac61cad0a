#include "core/config.hpp"

#include <cstdio>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_text.hpp"
#include "core/schema.hpp"
#include "core/schema_text.hpp"  // generated: kConfigSchemaText

namespace shearagg {

using nlohmann::json;

const json& config_schema() {
  static const json schema = json::parse(kConfigSchemaText);
  return schema;
}

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

RunConfig parse_config(json doc, const std::string& source) {
  if (!doc.is_object()) fail(ErrorKind::Config, source + ": the configuration must be a JSON object");
  validate_and_fill(doc, config_schema(), source);
  RunConfig c;
  c.population = doc["population"].get<std::string>();
  c.seed = doc["seed"].get<std::uint64_t>();
  const json& s = doc["system"];
  c.system = {s["radius"], s["volume_fraction"], s["n0"], s["shear_rate"], s["viscosity"], s["liquid_density"],
              s["particle_density"]};
  const json& i = doc["interactions"];
  c.interactions.hamaker = i["hamaker"];
  c.interactions.min_approach = i["min_approach"];
  c.interactions.london_wavelength = i["london_wavelength"];
  if (!i["vdw_cutoff"].is_null()) c.interactions.vdw_cutoff = i["vdw_cutoff"].get<double>();
  c.interactions.surface_energy = i["surface_energy"];
  c.interactions.youngs_modulus = i["youngs_modulus"];
  c.interactions.poisson_ratio = i["poisson_ratio"];
  const json& b = doc["springs"];
  c.springs = {b["k_t"], b["k_phi"], b["xi_max"], b["phi_max"], b["yield"]};
  const json& h = doc["hydrodynamics"];
  c.hydro = {h["lubrication_cutoff"], h["lubrication_range"], h["far_field_refresh"], h["far_field_coupling"]};
  const json& m = doc["mc"];
  c.mc = {m["eps_monomer"], m["eps_other"], m["start_distance_factor"], m["doubling_threshold"],
          m["orientation"], m["kernel"], m["kernel_coefficient"]};
  const json& d = doc["dem"];
  c.dem = {d["model"], d["integrator"], d["dt_base"], d["n_rot"], d["rel_tol"], d["max_steps"]};
  // Cross-key checks the schema cannot express.
  if (c.hydro.lubrication_range <= c.hydro.lubrication_cutoff)
    fail(ErrorKind::Config, source + ": key 'hydrodynamics.lubrication_range': must exceed lubrication_cutoff");
  if (c.mc.kernel != "encounter" && c.dem.model != "merge")
    fail(ErrorKind::Config, source + ": key 'mc.kernel': the verification kernel '" + c.mc.kernel +
                                "' needs dem.model = 'merge' (it is not a physical encounter rate)");
  c.digest = fnv1a_hex(doc.dump());  // nlohmann dumps object keys sorted: canonical
  c.document = std::move(doc);
  return c;
}

RunConfig load_config(const std::string& path) {
  std::string text = read_text_file(path);
  return parse_config(parse_json_text(text, path, ErrorKind::Config), path);
}

}  // namespace shearagg
