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

namespace {

// Keys that were renamed: the old name is an error that names the new one, so that a
// configuration written for the old name cannot be read with the default in its place.
struct RenamedKey {
  const char* section;
  const char* old_name;
  const char* new_name;
  const char* why;
};
constexpr RenamedKey kRenamedKeys[] = {
    {"dem", "rel_tol", "abs_tol", "it is an absolute tolerance, in units of a (rad for rotations)"},
};

void refuse_renamed_keys(const json& doc, const std::string& source) {
  for (const RenamedKey& r : kRenamedKeys) {
    const auto sec = doc.find(r.section);
    if (sec != doc.end() && sec->is_object() && sec->contains(r.old_name))
      fail(ErrorKind::Config, source + ": key '" + r.section + "." + r.old_name + "' is now '" + r.section + "." +
                                  r.new_name + "' (" + r.why + "): rename it");
  }
}

}  // namespace

RunConfig parse_config(json doc, const std::string& source) {
  if (!doc.is_object()) fail(ErrorKind::Config, source + ": the configuration must be a JSON object");
  refuse_renamed_keys(doc, source);
  validate_and_fill(doc, config_schema(), source);
  RunConfig c;
  c.population = parse_setting<PopulationModel>(doc["population"].get<std::string>(), source);
  c.seed = doc["seed"].get<std::uint64_t>();
  const json& s = doc["system"];
  c.system = {s["radius"],         s["volume_fraction"], s["n0"], s["shear_rate"], s["viscosity"],
              s["liquid_density"], s["particle_density"]};
  const json& i = doc["interactions"];
  c.interactions.hamaker = i["hamaker"];
  c.interactions.min_approach = i["min_approach"];
  c.interactions.london_wavelength = i["london_wavelength"];
  if (!i["vdw_cutoff"].is_null()) c.interactions.vdw_cutoff = i["vdw_cutoff"].get<double>();
  c.interactions.surface_energy = i["surface_energy"];
  c.interactions.youngs_modulus = i["youngs_modulus"];
  c.interactions.poisson_ratio = i["poisson_ratio"];
  const json& b = doc["springs"];
  c.springs = {b["k_t"], b["k_phi"], b["xi_max"], b["phi_max"],
               parse_setting<YieldRule>(b["yield"].get<std::string>(), source)};
  const json& h = doc["hydrodynamics"];
  c.hydro = {h["lubrication_cutoff"], h["lubrication_range"], h["far_field_refresh"],
             parse_setting<FarFieldCoupling>(h["far_field_coupling"].get<std::string>(), source)};
  const json& m = doc["mc"];
  c.mc = {m["eps_monomer"],
          m["eps_other"],
          m["start_distance_factor"],
          m["doubling_threshold"],
          parse_setting<Orientation>(m["orientation"].get<std::string>(), source),
          parse_setting<KernelKind>(m["kernel"].get<std::string>(), source),
          m["kernel_coefficient"]};
  const json& d = doc["dem"];
  c.dem = {parse_setting<DemModel>(d["model"].get<std::string>(), source),
           parse_setting<DemIntegrator>(d["integrator"].get<std::string>(), source),
           d["dt_base"],
           d["n_rot"],
           d["abs_tol"],
           d["max_steps"]};
  // Cross-key checks the schema cannot express.
  if (c.hydro.lubrication_range <= c.hydro.lubrication_cutoff)
    fail(ErrorKind::Config, source + ": key 'hydrodynamics.lubrication_range': must exceed lubrication_cutoff");
  if (c.mc.kernel != KernelKind::Encounter && c.dem.model != DemModel::Merge)
    fail(ErrorKind::Config, source + ": key 'mc.kernel': the verification kernel '" + setting_name(c.mc.kernel) +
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
