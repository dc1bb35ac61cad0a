// lib/population: the history CSV (docs/formats.md "History CSV"), E1 and E27 of
// population/geometry.hpp against hand values, and the digest's reach.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "population/geometry.hpp"
#include "population/history_csv.hpp"
#include "population/population.hpp"

using namespace shearagg;

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  return f;
}
Population two_row_population() {
  Population p;
  p.units = Units::from_physical(500e-9, 10.0, 1e-3);  // a = 500 nm, 1/gammadot = 0.1 s
  HistoryRow r0;
  r0.event_index = -1;
  r0.n_aggregates = 4;
  r0.delta_v = 1e6;
  r0.mean_size = 1;
  r0.d32 = 2;
  r0.monomer_fraction = 1;
  r0.outcome = "initial";
  HistoryRow r1 = r0;
  r1.event_index = 0;
  r1.time = 0.3;
  r1.n_aggregates = 3;
  r1.mean_size = 4.0 / 3;
  r1.d32 = 2.7;
  r1.monomer_fraction = 2.0 / 3;
  r1.dimer_fraction = 1.0 / 3;
  r1.outcome = "aggregation";
  r1.n_doublings = 1;
  p.history = {r0, r1};
  return p;
}
}  // namespace

TEST(HistoryCsv, HasTheDocumentedColumnsAndSiValuesThatReadBackExactly) {
  const Population p = two_row_population();
  std::stringstream in(history_csv(p));
  std::string line;
  std::getline(in, line);
  // docs/formats.md, "History CSV": the 13 columns, in this order.
  EXPECT_EQ(line,
            "event_index,events_done,time_s,gammadot_t,n_aggregates,delta_v_m3,mean_size,d32_m,d32_a,"
            "monomer_fraction,dimer_fraction,n_doublings,outcome");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) ASSERT_EQ(r.size(), 13u);
  const auto& r = rows[1];
  EXPECT_EQ(r[0], "0");
  EXPECT_EQ(r[1], "1");
  // Numbers are written in their shortest round-trip form: they read back bit for bit.
  EXPECT_EQ(std::stod(r[2]), 0.3 * p.units.time);  // s
  EXPECT_EQ(std::stod(r[3]), 0.3);                 // gammadot t
  EXPECT_EQ(r[4], "3");
  EXPECT_EQ(std::stod(r[5]), 1e6 * p.units.volume());  // m^3
  EXPECT_EQ(std::stod(r[6]), 4.0 / 3);
  EXPECT_EQ(std::stod(r[7]), 2.7 * p.units.length);  // m
  EXPECT_EQ(std::stod(r[8]), 2.7);                   // a
  EXPECT_EQ(std::stod(r[9]), 2.0 / 3);
  EXPECT_EQ(std::stod(r[10]), 1.0 / 3);
  EXPECT_EQ(r[11], "1");
  EXPECT_EQ(r[12], "aggregation");
  EXPECT_EQ(rows[0][0], "-1");
  EXPECT_EQ(rows[0][1], "0");
  EXPECT_EQ(rows[0][12], "initial");
  // Hand value of the SI conversion: 2.7 a = 1.35 um (to < 1e-15 relative: one rounding).
  EXPECT_NEAR(std::stod(r[7]), 1.35e-6, 1e-21);
}

TEST(PopulationGeometry, OuterRadiusAndSauterDiameterOfHandBuiltAggregates) {
  Aggregate mono, dimer, chain;
  mono.x = {Vec3(5, 5, 5)};
  dimer.x = {Vec3(0, 0, 0), Vec3(2, 0, 0)};
  chain.x = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(4, 0, 0)};
  // E1: R = max |x - x_cm| + a: 1, 2, 3.
  EXPECT_EQ(outer_radius(mono), 1.0);
  EXPECT_EQ(outer_radius(dimer), 2.0);
  EXPECT_EQ(outer_radius(chain), 3.0);
  EXPECT_EQ(outer_radius(chain.x, centre_of_mass(chain.x)), 3.0);
  const PopulationStats s = population_stats(std::vector<Aggregate>{mono, dimer, chain, mono});
  EXPECT_EQ(s.n_aggregates, 4);
  EXPECT_EQ(s.n_particles, 7);
  EXPECT_DOUBLE_EQ(s.mean_size, 7.0 / 4);
  // E27: d32 = 2 sum R^3 / sum R^2 = 2 (1 + 8 + 27 + 1) / (1 + 4 + 9 + 1) = 74/15.
  EXPECT_DOUBLE_EQ(s.d32, 74.0 / 15);
  EXPECT_DOUBLE_EQ(s.monomer_fraction, 0.5);
  EXPECT_DOUBLE_EQ(s.dimer_fraction, 0.25);
  EXPECT_EQ(s.largest, 3);
  // The same from sizes and radii (the analysis' entry point) and nothing from none.
  const PopulationStats t = population_stats(std::vector<SizeAndRadius>{{1, 1.0}, {2, 2.0}, {3, 3.0}, {1, 1.0}});
  EXPECT_EQ(t.d32, s.d32);
  EXPECT_EQ(t.mean_size, s.mean_size);
  EXPECT_EQ(population_stats(std::vector<Aggregate>{}).n_aggregates, 0);
}

TEST(PopulationDigest, ChangesWithGeometryAndHistory) {
  Population p = two_row_population();
  Aggregate a;
  a.id = 0;
  a.x = {Vec3(0, 0, 0), Vec3(2, 0, 0)};
  p.aggregates = {a};
  const std::string d0 = population_digest(p);
  EXPECT_EQ(d0.size(), 16u);
  EXPECT_EQ(population_digest(p), d0);  // a pure function of the state
  Population moved = p;
  moved.aggregates[0].x[1].x() = 2.0 + 1e-12;
  EXPECT_NE(population_digest(moved), d0);
  Population later = p;
  later.history.back().outcome = "miss";
  EXPECT_NE(population_digest(later), d0);
}
