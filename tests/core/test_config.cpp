// Configuration: schema defaults (docs/model.md table 1), unknown keys, types, ranges.
#include <gtest/gtest.h>

#include "core/config.hpp"
#include "core/error.hpp"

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
  EXPECT_EQ(c.population, "A");
  EXPECT_EQ(c.mc.orientation, "keep");
  EXPECT_EQ(c.springs.yield, "reanchor");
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
      {"system", "radius", -1e-7},         {"system", "radius", 0.0},
      {"system", "volume_fraction", 1.0},  {"system", "volume_fraction", 0.0},
      {"system", "n0", 1},                 {"system", "n0", 2.5},
      {"system", "shear_rate", "fast"},    {"interactions", "youngs_modulus", 0.0},
      {"interactions", "poisson_ratio", 0.6}, {"interactions", "poisson_ratio", -0.1},
      {"springs", "k_t", -1.0},            {"springs", "k_phi", -1e-18},
      {"springs", "yield", "melt"},        {"mc", "eps_other", 1.5},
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
