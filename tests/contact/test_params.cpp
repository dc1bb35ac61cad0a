// ContactParams validation (against the schema), conversion to internal units, and the
// run-config mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "contact/params.hpp"
#include "contact_test_util.hpp"
#include "core/config.hpp"
#include "core/error.hpp"

namespace shearagg::contact {
namespace {

using testing::reference_units;

void expect_config_error(const std::function<void(ContactParams&)>& mutate, const std::string& key) {
  ContactParams p = ContactParams::schema_defaults();
  mutate(p);
  try {
    p.validate();
    FAIL() << "expected a config error for " << key;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Config) << key;
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
  // make_model validates too.
  EXPECT_THROW(make_model(p, reference_units()), Error) << key;
}

TEST(ContactParams, SchemaDefaultsAreValid) { EXPECT_NO_THROW(ContactParams::schema_defaults().validate()); }

TEST(ContactParams, SchemaDefaultsAreTheTableOneValues) {
  // docs/model.md table 1, typed here independently of the schema file.
  const ContactParams p = ContactParams::schema_defaults();
  EXPECT_EQ(p.population, PopulationModel::A);
  EXPECT_EQ(p.hamaker, 0.97e-20);
  EXPECT_EQ(p.min_approach, 0.165e-9);
  EXPECT_EQ(p.london_wavelength, 100e-9);
  EXPECT_TRUE(std::isinf(p.vdw_cutoff));  // null: no cut-off
  EXPECT_EQ(p.surface_energy, 4.7e-3);
  EXPECT_EQ(p.youngs_modulus, 3.4e9);
  EXPECT_EQ(p.poisson_ratio, 0.5);
  EXPECT_EQ(p.k_t, 1.85e-5);
  EXPECT_EQ(p.k_phi, 9.2e-18);
  EXPECT_EQ(p.xi_max, 50e-9);
  EXPECT_EQ(p.phi_max, 0.10);
  EXPECT_EQ(p.yield, YieldRule::Reanchor);
}

TEST(ContactParams, BadParametersAreConfigErrors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_config_error([](ContactParams& p) { p.youngs_modulus = 0.0; }, "interactions.youngs_modulus");
  expect_config_error([](ContactParams& p) { p.youngs_modulus = -1e9; }, "interactions.youngs_modulus");
  expect_config_error([](ContactParams& p) { p.poisson_ratio = -0.01; }, "interactions.poisson_ratio");
  expect_config_error([](ContactParams& p) { p.poisson_ratio = 0.5000001; }, "interactions.poisson_ratio");
  expect_config_error([nan](ContactParams& p) { p.poisson_ratio = nan; }, "interactions.poisson_ratio");
  expect_config_error([](ContactParams& p) { p.k_t = -1e-6; }, "springs.k_t");
  expect_config_error([](ContactParams& p) { p.k_phi = -1e-20; }, "springs.k_phi");
  expect_config_error([](ContactParams& p) { p.hamaker = -1e-21; }, "interactions.hamaker");
  expect_config_error([](ContactParams& p) { p.surface_energy = 0.0; }, "interactions.surface_energy");
  expect_config_error([](ContactParams& p) { p.min_approach = 0.0; }, "interactions.min_approach");
  expect_config_error([](ContactParams& p) { p.london_wavelength = -1.0; }, "interactions.london_wavelength");
  expect_config_error([](ContactParams& p) { p.vdw_cutoff = 0.0; }, "interactions.vdw_cutoff");
  expect_config_error([nan](ContactParams& p) { p.vdw_cutoff = nan; }, "interactions.vdw_cutoff");
  expect_config_error([](ContactParams& p) { p.xi_max = 0.0; }, "springs.xi_max");
  expect_config_error([](ContactParams& p) { p.phi_max = -0.1; }, "springs.phi_max");
  expect_config_error([](ContactParams& p) { p.hamaker = std::numeric_limits<double>::infinity(); },
                      "interactions.hamaker");
  expect_config_error([](ContactParams& p) { p.vdw_cutoff = -std::numeric_limits<double>::infinity(); },
                      "interactions.vdw_cutoff");
  // The boundaries themselves are valid.
  ContactParams p = ContactParams::schema_defaults();
  p.poisson_ratio = 0.0;
  EXPECT_NO_THROW(p.validate());
  p.poisson_ratio = 0.5;
  p.k_t = 0.0;
  p.k_phi = 0.0;
  EXPECT_NO_THROW(p.validate());
}

TEST(ContactParams, XiMaxMustBeShorterThanTheRod) {
  ContactParams p = ContactParams::schema_defaults();
  p.xi_max = 1.0e-6;  // = 2a for a = 500 nm
  try {
    make_model(p, reference_units());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Config);
    EXPECT_NE(std::string(e.what()).find("springs.xi_max"), std::string::npos);
  }
}

TEST(ContactParams, InternalUnitsComeFromUnits) {
  const Units u = reference_units();
  const ContactModel m = make_model(ContactParams::schema_defaults(), u);
  // Independent arithmetic: force unit 6 pi mu a^2 gammadot = 4.71239e-14 N.
  const double F = 6 * M_PI * 1e-3 * 500e-9 * 500e-9 * 10.0;
  EXPECT_NEAR(m.k_t, 1.85e-5 / (F / 500e-9), 1e-12 * m.k_t);
  EXPECT_NEAR(m.k_phi, 9.2e-18 / (F * 500e-9), 1e-12 * m.k_phi);
  EXPECT_NEAR(m.hamaker, 0.97e-20 / (F * 500e-9), 1e-12 * m.hamaker);
  EXPECT_NEAR(m.z0, 0.165e-9 / 500e-9, 1e-18);
  EXPECT_NEAR(m.lambda, 0.2, 1e-15);
  EXPECT_NEAR(m.xi_max, 0.1, 1e-15);
  EXPECT_EQ(m.rod_length, 2.0);
  EXPECT_FALSE(m.springs);
}

TEST(ContactParams, FromRunConfig) {
  nlohmann::json doc = {{"config_version", 1},
                        {"population", "B"},
                        {"interactions", {{"youngs_modulus", 1e9}, {"vdw_cutoff", 4e-7}}},
                        {"springs", {{"yield", "cap"}, {"k_t", 2e-5}}}};
  const RunConfig c = parse_config(doc, "test");
  const ContactParams p = params_from_config(c);
  EXPECT_EQ(p.population, PopulationModel::B);
  EXPECT_EQ(p.yield, YieldRule::Cap);
  EXPECT_EQ(p.youngs_modulus, 1e9);
  EXPECT_EQ(p.vdw_cutoff, 4e-7);
  EXPECT_EQ(p.k_t, 2e-5);
  EXPECT_EQ(p.k_phi, 9.2e-18);  // schema default = docs/model.md table 1
  const RunConfig d = parse_config(nlohmann::json{{"config_version", 1}}, "test");
  const ContactParams q = params_from_config(d);
  EXPECT_EQ(q.population, PopulationModel::A);
  EXPECT_TRUE(std::isinf(q.vdw_cutoff));
  EXPECT_TRUE(make_model(params_from_config(c), c.units()).springs);
}

}  // namespace
}  // namespace shearagg::contact
