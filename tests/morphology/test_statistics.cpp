// Snapshot statistics (docs/model.md E27 and the section 7 distributions) against hand values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "morphology/geometries.hpp"
#include "morphology/statistics.hpp"

namespace sm = shearagg::morphology;
namespace tg = shearagg::morphology::testgeo;

// Population: monomer (R = 1), chains of 2, 3, 5 and 6 (R = P, see test_measures) and a
// triangle (R = 1 + 2/sqrt(3)). By hand: <P> = (1+2+3+5+6+3)/6 = 20/6; monomer and dimer
// fractions 1/6; d32 = 2 sum R^3 / sum R^2 (E27). AR for P >= 5: the chains of 5 and 6,
// AR = sqrt(1 + 5 (P^2 - 1)/3) = sqrt(41), sqrt(178/3). Size class 3 holds the chain
// (<n_c> = 4/3, theta 180) and the triangle (<n_c> = 2, theta 60).
// Tolerance 1e-12: a handful of products of O(10) numbers (rounding ~1e-15).
TEST(MorphologyStatistics, HandComputedPopulation) {
  std::vector<sm::AggregateMorphology> m;
  for (const auto& a : {tg::sphere(), tg::chain(2), tg::chain(3), tg::chain(5), tg::chain(6), tg::triangle()})
    m.push_back(sm::analyze_aggregate(a, {}, "t"));
  sm::StatisticsOptions o;
  o.ar_min_size = 5;
  o.ar_bin_width = 0.5;
  const auto st = sm::compute_statistics(m, o);
  EXPECT_EQ(st.n_aggregates, 6);
  EXPECT_EQ(st.n_particles, 20);
  EXPECT_NEAR(st.mean_size, 20.0 / 6.0, 1e-12);
  EXPECT_NEAR(st.monomer_fraction, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(st.dimer_fraction, 1.0 / 6.0, 1e-12);
  const double rt = 1.0 + 2.0 / std::sqrt(3.0);
  const double s3 = 1 + 8 + 27 + 125 + 216 + rt * rt * rt, s2 = 1 + 4 + 9 + 25 + 36 + rt * rt;
  EXPECT_NEAR(st.d32, 2.0 * s3 / s2, 1e-12);
  EXPECT_EQ(st.max_size, 6);
  ASSERT_EQ(st.ar_values.size(), 2u);
  EXPECT_NEAR(st.ar_values[0], std::sqrt(41.0), 1e-12);
  EXPECT_NEAR(st.ar_values[1], std::sqrt(178.0 / 3.0), 1e-12);
  // Bins of width 0.5 from 1: sqrt(41) = 6.403 -> bin 10, sqrt(178/3) = 7.703 -> bin 13.
  ASSERT_EQ(st.ar_histogram.size(), 14u);
  EXPECT_EQ(st.ar_histogram[10], 1);
  EXPECT_EQ(st.ar_histogram[13], 1);
  EXPECT_EQ(st.ar_histogram[0] + st.ar_histogram[11] + st.ar_histogram[12], 0);
  ASSERT_EQ(st.by_size.size(), 5u);  // P = 1, 2, 3, 5, 6
  const auto& c3 = st.by_size[2];
  EXPECT_EQ(c3.size, 3);
  EXPECT_EQ(c3.count, 2);
  EXPECT_NEAR(c3.mean_coordination, (4.0 / 3.0 + 2.0) / 2.0, 1e-12);
  EXPECT_NEAR(c3.sd_coordination, std::sqrt(2.0) * (2.0 - 4.0 / 3.0) / 2.0, 1e-12);  // sd of two values
  EXPECT_NEAR(c3.isostatic_coordination, 4.0 / 3.0, 1e-12);
  EXPECT_EQ(c3.theta_count, 2);
  EXPECT_NEAR(c3.mean_theta_deg, 120.0, 1e-12);
  EXPECT_NEAR(c3.sd_theta_deg, std::sqrt(2.0) * 60.0, 1e-11);
  EXPECT_EQ(st.by_size[0].theta_count, 0);  // monomers and dimers have no chains
  EXPECT_TRUE(std::isnan(st.by_size[0].mean_theta_deg));
}

TEST(MorphologyStatistics, EmptyAndBadOptionsAreErrors) {
  EXPECT_THROW(sm::compute_statistics({}), shearagg::Error);
  std::vector<sm::AggregateMorphology> m = {sm::analyze_aggregate(tg::sphere(), {}, "t")};
  sm::StatisticsOptions o;
  o.ar_bin_width = 0.0;
  EXPECT_THROW(sm::compute_statistics(m, o), shearagg::Error);
}
