// Configuration: schema defaults (docs/model.md table 1), unknown keys, types, ranges.
#include <gtest/gtest.h>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"

#include <type_traits>
#include <vector>

using namespace shearagg;
using nlohmann::json;

namespace {
json minimal() { return json{{"config_version", 1}}; }

std::string config_error(json doc) {
  try {
    parse_config(std::move(doc), "test.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Config);
    return e.what();
  }
  ADD_FAILURE() << "expected a config error";
  return "";
}
}  // namespace

TEST(Config, DefaultsAreTheReferenceRunOfModelTable1) {
  const RunConfig c = parse_config(minimal(), "test.json");
  // docs/model.md section 1, table 1.
  EXPECT_DOUBLE_EQ(c.system.radius, 500e-9);
  EXPECT_DOUBLE_EQ(c.system.volume_fraction, 1e-4);
  EXPECT_EQ(c.system.n0, 200);
  EXPECT_DOUBLE_EQ(c.system.shear_rate, 10.0);
  EXPECT_DOUBLE_EQ(c.system.viscosity, 1e-3);
  EXPECT_DOUBLE_EQ(c.interactions.hamaker, 0.97e-20);
  EXPECT_DOUBLE_EQ(c.interactions.surface_energy, 4.7e-3);
  EXPECT_DOUBLE_EQ(c.interactions.min_approach, 0.165e-9);
  EXPECT_DOUBLE_EQ(c.interactions.london_wavelength, 100e-9);
  EXPECT_DOUBLE_EQ(c.interactions.youngs_modulus, 3.4e9);
  EXPECT_DOUBLE_EQ(c.interactions.poisson_ratio, 0.5);
  EXPECT_DOUBLE_EQ(c.springs.k_t, 1.85e-5);
  EXPECT_DOUBLE_EQ(c.springs.k_phi, 9.2e-18);
  EXPECT_DOUBLE_EQ(c.springs.xi_max, 50e-9);
  EXPECT_DOUBLE_EQ(c.springs.phi_max, 0.10);
  EXPECT_DOUBLE_EQ(c.hydro.lubrication_cutoff, 0.1e-9);
  EXPECT_DOUBLE_EQ(c.dem.dt_base, 1e-7);
  EXPECT_DOUBLE_EQ(c.dem.n_rot, 8);
  EXPECT_DOUBLE_EQ(c.mc.eps_monomer, 1.0);
  EXPECT_DOUBLE_EQ(c.mc.eps_other, 0.5);
  EXPECT_FALSE(c.interactions.vdw_cutoff.has_value());
  EXPECT_EQ(c.population, PopulationModel::A);
  EXPECT_EQ(c.mc.orientation, Orientation::Keep);
  EXPECT_EQ(c.springs.yield, YieldRule::Reanchor);
  EXPECT_EQ(c.mc.kernel, KernelKind::Encounter);
  EXPECT_EQ(c.dem.model, DemModel::Stokesian);
  EXPECT_DOUBLE_EQ(c.dem.abs_tol, 1e-5);
  // Internal units (docs/model.md section 1): force 6 pi mu a^2 gammadot = 4.712e-14 N.
  EXPECT_NEAR(c.units().force, 6 * M_PI * 1e-3 * 25e-14 * 10, 1e-27);
}

TEST(Config, DigestIsCanonicalAndChangesWithValues) {
  json a = minimal();
  a["system"] = {{"n0", 50}, {"radius", 5e-7}};
  json b = minimal();
  b["system"] = {{"radius", 5e-7}, {"n0", 50}};  // other key order, same meaning
  EXPECT_EQ(parse_config(a, "a").digest, parse_config(b, "b").digest);
  b["system"]["n0"] = 51;
  EXPECT_NE(parse_config(a, "a").digest, parse_config(b, "b").digest);
  // Spelling out a default gives the same digest as leaving it out.
  json c = minimal();
  c["seed"] = 1;
  EXPECT_EQ(parse_config(minimal(), "x").digest, parse_config(c, "c").digest);
}

TEST(Config, UnknownAndMisspelledKeysAreErrors) {
  json d = minimal();
  d["system"] = {{"raduis", 5e-7}};
  const std::string m = config_error(d);
  EXPECT_NE(m.find("system.raduis"), std::string::npos) << m;
  EXPECT_NE(m.find("test.json"), std::string::npos) << m;
  json top = minimal();
  top["shear_rate"] = 10;  // right name, wrong level
  EXPECT_NE(config_error(top).find("'shear_rate'"), std::string::npos);
}

TEST(Config, WrongTypesAndNonPhysicalValuesNameTheKey) {
  struct Case {
    const char* section;
    const char* key;
    json value;
  };
  const Case cases[] = {
      {"system", "radius", -1e-7},
      {"system", "radius", 0.0},
      {"system", "volume_fraction", 1.0},
      {"system", "volume_fraction", 0.0},
      {"system", "n0", 1},
      {"system", "n0", 2.5},
      {"system", "shear_rate", "fast"},
      {"interactions", "youngs_modulus", 0.0},
      {"interactions", "poisson_ratio", 0.6},
      {"interactions", "poisson_ratio", -0.1},
      {"springs", "k_t", -1.0},
      {"springs", "k_phi", -1e-18},
      {"springs", "yield", "melt"},
      {"mc", "eps_other", 1.5},
      {"dem", "model", "quantum"},
  };
  for (const auto& c : cases) {
    json d = minimal();
    d[c.section] = {{c.key, c.value}};
    const std::string m = config_error(d);
    EXPECT_NE(m.find(std::string(c.section) + "." + c.key), std::string::npos) << m;
  }
  EXPECT_NE(config_error(json{{"config_version", 2}}).find("config_version"), std::string::npos);
  EXPECT_NE(config_error(json::object()).find("config_version"), std::string::npos);
}

TEST(Config, VerificationKernelsNeedTheMergeStandIn) {
  json d = minimal();
  d["mc"] = {{"kernel", "constant"}};
  EXPECT_NE(config_error(d).find("mc.kernel"), std::string::npos);
  d["dem"] = {{"model", "merge"}};
  EXPECT_NO_THROW(parse_config(d, "x"));
}

namespace {
// The names of setting E, in order, as the C++ table has them and as the schema's "enum" has them.
template <class E>
std::pair<std::vector<std::string>, std::vector<std::string>> names_in_code_and_schema() {
  std::vector<std::string> code, schema;
  for (const auto& [v, name] : SettingNames<E>::names) code.push_back(name);
  const std::string key = SettingNames<E>::key;
  const json* node = &config_schema();
  for (std::size_t start = 0;;) {  // walk "a.b" through the nested "properties"
    const std::size_t dot = key.find('.', start);
    node = &node->at("properties").at(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& e : node->at("enum")) schema.push_back(e.get<std::string>());
  return {code, schema};
}

template <class E>
void expect_every_name_parses_to_its_value(const std::string& section, const std::string& name_in_section) {
  for (const auto& [value, name] : SettingNames<E>::names) {
    json d = minimal();
    if (section.empty())
      d[name_in_section] = name;
    else
      d[section] = {{name_in_section, name}};
    if constexpr (std::is_same_v<E, KernelKind>)
      if (value != KernelKind::Encounter) d["dem"] = {{"model", "merge"}};  // the verification kernels need it
    RunConfig c = parse_config(d, "test.json");
    E got{};
    if constexpr (std::is_same_v<E, PopulationModel>) got = c.population;
    if constexpr (std::is_same_v<E, DemModel>) got = c.dem.model;
    if constexpr (std::is_same_v<E, KernelKind>) got = c.mc.kernel;
    if constexpr (std::is_same_v<E, Orientation>) got = c.mc.orientation;
    if constexpr (std::is_same_v<E, YieldRule>) got = c.springs.yield;
    if constexpr (std::is_same_v<E, DemIntegrator>) got = c.dem.integrator;
    if constexpr (std::is_same_v<E, FarFieldCoupling>) got = c.hydro.far_field_coupling;
    EXPECT_EQ(got, value) << name;
    EXPECT_STREQ(setting_name(got), name);
  }
}
}  // namespace

TEST(Config, EnumeratedSettingsHaveTheNamesOfTheSchema) {
  // One table of names per setting (core/settings.hpp); the schema must list the same,
  // in the same order, or a value would validate and then have no meaning (or the reverse).
  const auto check = [](const auto& names) { EXPECT_EQ(names.first, names.second); };
  check(names_in_code_and_schema<PopulationModel>());
  check(names_in_code_and_schema<DemModel>());
  check(names_in_code_and_schema<KernelKind>());
  check(names_in_code_and_schema<Orientation>());
  check(names_in_code_and_schema<YieldRule>());
  check(names_in_code_and_schema<DemIntegrator>());  // its development values are not in the schema
  check(names_in_code_and_schema<FarFieldCoupling>());
}

TEST(Config, EnumeratedSettingsAreParsedIntoTheirValues) {
  expect_every_name_parses_to_its_value<PopulationModel>("", "population");
  expect_every_name_parses_to_its_value<DemModel>("dem", "model");
  expect_every_name_parses_to_its_value<KernelKind>("mc", "kernel");
  expect_every_name_parses_to_its_value<Orientation>("mc", "orientation");
  expect_every_name_parses_to_its_value<YieldRule>("springs", "yield");
  expect_every_name_parses_to_its_value<DemIntegrator>("dem", "integrator");
  expect_every_name_parses_to_its_value<FarFieldCoupling>("hydrodynamics", "far_field_coupling");
}

TEST(Config, DevelopmentIntegratorsAreRefusedByTheConfigurationWithTheReason) {
  // implicit-ros34pw2 and rigid are values of DemIntegrator (DemSettings, the benches)
  // but not of dem.integrator: the schema's enum refuses them, naming the allowed values,
  // and so does the parse itself, saying why.
  for (const char* name : {"implicit-ros34pw2", "rigid"}) {
    SCOPED_TRACE(name);
    json d = minimal();
    d["dem"] = {{"integrator", name}};
    const std::string m = config_error(d);
    EXPECT_NE(m.find("'dem.integrator'"), std::string::npos) << m;
    EXPECT_NE(m.find("\"implicit\""), std::string::npos) << m;
    EXPECT_NE(m.find("\"explicit-paper\""), std::string::npos) << m;
    try {
      parse_setting<DemIntegrator>(name, "run.json");
      FAIL() << "expected a configuration error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Config);
      EXPECT_EQ(std::string(e.what()), std::string("run.json: key 'dem.integrator': \"") + name +
                                           "\" is in development (settable in code and the benches, DemSettings), "
                                           "not a configuration value: must be \"implicit\" or \"explicit-paper\"");
    }
    EXPECT_FALSE(setting_from_name<DemIntegrator>(name).has_value());
    ASSERT_TRUE(setting_from_name_or_development<DemIntegrator>(name).has_value());
    const DemIntegrator v = *setting_from_name_or_development<DemIntegrator>(name);
    EXPECT_TRUE(is_development_setting(v));
    EXPECT_STREQ(setting_name(v), name);  // files and messages name it
  }
  EXPECT_FALSE(is_development_setting(DemIntegrator::Implicit));
  EXPECT_FALSE(is_development_setting(DemIntegrator::ExplicitPaper));
  EXPECT_FALSE(setting_from_name_or_development<DemIntegrator>("ros2").has_value());
}

TEST(Config, AnUnknownSettingNameIsAnErrorNamingTheKeyAndTheAllowedNames) {
  // The parse itself (the schema's enum catches a bad name first in parse_config).
  try {
    parse_setting<DemModel>("quantum", "run.json");
    FAIL() << "expected a configuration error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Config);
    EXPECT_STREQ(e.what(),
                 "run.json: key 'dem.model': must be \"stokesian\", \"ballistic\" or \"merge\", got \"quantum\"");
  }
  EXPECT_FALSE(setting_from_name<YieldRule>("Cap").has_value());  // names are case-sensitive
}

TEST(Config, TheOldKeyDemRelTolIsAnErrorThatNamesDemAbsTol) {
  json d = minimal();
  d["dem"] = {{"rel_tol", 1e-4}};
  const std::string m = config_error(d);
  EXPECT_NE(m.find("test.json"), std::string::npos) << m;
  EXPECT_NE(m.find("'dem.rel_tol'"), std::string::npos) << m;
  EXPECT_NE(m.find("'dem.abs_tol'"), std::string::npos) << m;
  d["dem"] = {{"abs_tol", 1e-4}};
  EXPECT_DOUBLE_EQ(parse_config(d, "test.json").dem.abs_tol, 1e-4);
}
