// Event location (lib/dem/event_location.hpp) against closed-form answers: the fraction
// of a straight move at which a pair reaches its switch window, for approach, tunnelling
// and separation, and the approach-resolution limit.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/params.hpp"
#include "dem/event_location.hpp"
#include "dem_test_util.hpp"

using namespace shearagg;

namespace {

contact::ContactModel model() {
  const RunConfig cfg = shearagg::testing::dem_config("A");
  return contact::make_model(contact::params_from_config(cfg), cfg.units());
}

contact::ContactSet bonded01() {
  contact::ContactSet c;
  contact::ContactPair cp;
  cp.a = 0;
  cp.b = 1;
  c.insert(cp);
  return c;
}

}  // namespace

TEST(EventLocation, HeadOnApproachStopsInsideTheFormationWindow) {
  const contact::ContactModel m = model();
  const contact::ForceField ff(m);
  const double allow = 0.01;
  // Gap 1 closing by 2 along x: |r0 + s dr| = 2 - allow/2 at s = (1 + allow/2) / 2.
  const std::vector<Vec3> x0 = {Vec3::Zero(), Vec3(3.0, 0, 0)}, x1 = {Vec3::Zero(), Vec3(1.0, 0, 0)};
  EXPECT_NEAR(dem::crossing_fraction(ff, {}, x0, x1, allow), (1.0 + 0.5 * allow) / 2.0, 1e-14);
  // A move ending inside the window (gap -allow/2) is admissible as a whole.
  const std::vector<Vec3> x2 = {Vec3::Zero(), Vec3(2.0 - 0.5 * allow, 0, 0)};
  EXPECT_EQ(dem::crossing_fraction(ff, {}, x0, x2, allow), 1.0);
}

TEST(EventLocation, APairCannotTunnelThroughContactWithinOneStep) {
  const contact::ContactModel m = model();
  const contact::ForceField ff(m);
  // b passes from (-3, 1, 0) to (3, 1, 0): both end points far apart, closest approach
  // at x = 0 with gap -1. First reach of |r| = D: x = -sqrt(D^2 - 1), s = (3 + x) / 6.
  const double allow = 0.02, D = 2.0 - 0.5 * allow;
  const std::vector<Vec3> x0 = {Vec3::Zero(), Vec3(-3.0, 1.0, 0)}, x1 = {Vec3::Zero(), Vec3(3.0, 1.0, 0)};
  EXPECT_NEAR(dem::crossing_fraction(ff, {}, x0, x1, allow), (3.0 - std::sqrt(D * D - 1.0)) / 6.0, 1e-14);
}

TEST(EventLocation, SeparationStopsInsideTheRuptureWindow) {
  const contact::ContactModel m = model();
  const contact::ForceField ff(m);
  const double allow = 0.1 * m.z0, g0 = -0.3 * m.h_po;  // a compressed bond pulled apart to 3 h_po
  const std::vector<Vec3> x0 = {Vec3::Zero(), Vec3(2.0 + g0, 0, 0)};
  const std::vector<Vec3> x1 = {Vec3::Zero(), Vec3(2.0 + 3 * m.h_po, 0, 0)};
  const double expect = (ff.switch_gap(true) + 0.5 * allow - g0) / (3 * m.h_po - g0);
  EXPECT_NEAR(dem::crossing_fraction(ff, bonded01(), x0, x1, allow), expect, 1e-12);
  // A bonded pair that approaches is no event, nor is an unbonded one that separates.
  const std::vector<Vec3> y0 = {Vec3::Zero(), Vec3(2.01, 0, 0)};
  EXPECT_EQ(dem::crossing_fraction(ff, {}, y0, x1, allow), 1.0);
  EXPECT_EQ(dem::crossing_fraction(ff, bonded01(), x1, x0, allow), 1.0);
}

TEST(EventLocation, ApproachResolutionLimitsTheClosingOfNearPairs) {
  const double frac = 0.3, tol = 1e-4;
  // Gap 0.5 closing by 0.3: allowed 0.3 * 0.5 + tol.
  const std::vector<Vec3> x0 = {Vec3::Zero(), Vec3(2.5, 0, 0)}, x1 = {Vec3::Zero(), Vec3(2.2, 0, 0)};
  EXPECT_NEAR(dem::approach_fraction({}, x0, x1, frac, tol), (frac * 0.5 + tol) / 0.3, 1e-13);
  // Not limited: a pair beyond 1 a, a pair in contact, a pair moving apart.
  const std::vector<Vec3> far0 = {Vec3::Zero(), Vec3(3.5, 0, 0)}, far1 = {Vec3::Zero(), Vec3(3.0, 0, 0)};
  EXPECT_EQ(dem::approach_fraction({}, far0, far1, frac, tol), 1.0);
  EXPECT_EQ(dem::approach_fraction(bonded01(), x0, x1, frac, tol), 1.0);
  EXPECT_EQ(dem::approach_fraction({}, x1, x0, frac, tol), 1.0);
}
