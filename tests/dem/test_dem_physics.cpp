// Physics checks of the Stokesian DEM (docs/model.md section 5), each against an
// independent value: the undisturbed flow, the JKR equilibrium gap of docs/model.md 4.2,
// the rigid-doublet motion from the rigid-body solver of lib/hydro, exact symmetry
// between populations A and B for monomers, and conservation. Every check of the
// dynamics runs once per flexible integrator (kIntegrators below: one body, several
// integrators, as OpenMM runs one test body on every platform).
#include <gtest/gtest.h>

#include <cstdio>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>

#include "core/error.hpp"
#include "dem/stokesian_dem.hpp"
#include "dem_test_util.hpp"
#include "hydro/stokesian_system.hpp"

using namespace shearagg;
using namespace shearagg::testing;

namespace {
// h(F = 0) of docs/model.md 4.2 for the default parameters: -0.31690 nm, a = 500 nm.
constexpr double kJkrZeroLoadGap = -0.31690e-9 / 500e-9;

// The flexible integrators (dem.integrator) and the longest simulated time (1/gammadot)
// one test may ask of each. Adding an integrator is one line here.
struct Integrator {
  DemIntegrator value;
  double affordable_time;
  const char* name() const { return setting_name(value); }
  // DemSettings only, not a configuration value (core/settings.hpp).
  bool development() const { return is_development_setting(value); }
};
const Integrator kIntegrators[] = {
    {DemIntegrator::Implicit, std::numeric_limits<double>::infinity()},
    // E19 never steps beyond dt_b = 1e-7 s = 1e-6/gammadot, so ~1e6 steps per unit of time
    // (FarApartMonomersFollowTheUndisturbedFlow, 2/gammadot: 2e6 steps, 10.5 s on the
    // loaded 2-core machine, 2026-12-17): the cases over 2/gammadot (tumbling doublets,
    // whole encounters, the capture bisection) would take minutes each and are left to
    // the implicit one.
    {DemIntegrator::ExplicitPaper, 2.0},
    // In development (DemSettings only, docs/dem.md "Third-order W-method"): the same
    // checks hold for it.
    {DemIntegrator::ImplicitRos34pw2, std::numeric_limits<double>::infinity()},
};
// ctest names the parameter by this (not by the bytes of the struct).
void PrintTo(const Integrator& i, std::ostream* os) { *os << i.name(); }

class DemPhysics : public ::testing::TestWithParam<Integrator> {
 protected:
  // The default configuration of population `pop` with this test's integrator.
  // A development integrator (not a configuration value) is set on the DemSettings only.
  static RunConfig config(const char* pop) {
    if (GetParam().development()) return dem_config(pop);
    return dem_config(pop, {{"dem", {{"integrator", GetParam().name()}}}});
  }
  static dem::DemSettings settings(const RunConfig& cfg) {
    dem::DemSettings s = dem::DemSettings::from_config(cfg);
    s.integrator = GetParam().value;
    return s;
  }
  // False (and the test is reported as skipped, with the reason) when the test simulates
  // more time than this integrator can afford in a unit test.
  static bool affordable(double simulated_time) { return simulated_time <= GetParam().affordable_time; }
};

std::string integrator_test_name(const ::testing::TestParamInfo<Integrator>& info) {
  std::string n = info.param.name();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';  // gtest names: [A-Za-z0-9_]
  return n;
}

#define SKIP_UNLESS_AFFORDABLE(simulated_time)                                                         \
  do {                                                                                                 \
    if (!affordable(simulated_time))                                                                   \
      GTEST_SKIP() << GetParam().name() << " cannot afford " << (simulated_time) << "/gammadot here (" \
                   << GetParam().affordable_time << " at most, kIntegrators)";                         \
  } while (0)
}  // namespace

INSTANTIATE_TEST_SUITE_P(EveryFlexibleIntegrator, DemPhysics, ::testing::ValuesIn(kIntegrators), integrator_test_name);

TEST_P(DemPhysics, FarApartMonomersFollowTheUndisturbedFlow) {
  SKIP_UNLESS_AFFORDABLE(2.0);
  // Two force-free spheres 30 a apart. The disturbance of a force-free sphere in shear
  // is its stresslet field, |u'| <= (5/2)(a/r)^2 gammadot a ~ 2.8e-3 at r = 30 a; over
  // t = 2 that bounds the deviation from u = y e_z by 5.6e-3 a.
  const RunConfig cfg = config("A");
  auto sys = make_system({Vec3(0, 1, 0)}, {Vec3(30, -1, 0)}, false);
  const double t = 2.0;
  dem::simulate(sys, t, cfg, settings(cfg));
  EXPECT_NEAR(sys.x[0].z(), 1 * t, 5.6e-3);
  EXPECT_NEAR(sys.x[1].z(), -1 * t, 5.6e-3);
  EXPECT_NEAR(sys.x[0].y(), 1, 5.6e-3);
  EXPECT_NEAR(sys.x[1].x(), 30, 5.6e-3);
  EXPECT_TRUE(sys.bonds.empty());
}

TEST_P(DemPhysics, ContactRelaxesToTheJkrGapAndStaysThereUnderShear) {
  SKIP_UNLESS_AFFORDABLE(2 * 4 * 2.5);  // two populations, four runs of 2.5
  for (const char* pop : {"A", "B"}) {
    const RunConfig cfg = config(pop);
    // Touching at gap 0, bonded, axis along the flow: the doublet tumbles.
    auto sys = make_system({Vec3(0, 0, -1)}, {Vec3(0, 0, 1)}, cfg.springs_enabled());
    sys.bonds = {dem::new_bond(sys.x, 0, 1, cfg.springs_enabled())};
    for (int k = 0; k < 4; ++k) {
      dem::simulate(sys, 2.5, cfg, settings(cfg));  // 10/gammadot in all: more than half a tumble
      ASSERT_EQ(sys.bonds.size(), 1u) << pop;
      // Tolerance 1% of the gap (3 pm): the hydrodynamic load on the doublet is O(1)
      // internal force units against F_adh = 2.35e5, so the load shifts h(F) by < 1e-5
      // relative; what remains is the integrator's O(h^2) bond-chord residual.
      EXPECT_NEAR(gap(sys, 0, 1), kJkrZeroLoadGap, 0.01 * std::abs(kJkrZeroLoadGap))
          << pop << " after " << 2.5 * (k + 1);
    }
  }
}

TEST_P(DemPhysics, ANewContactRelaxesToTheJkrGapWithoutOvershoot) {
  SKIP_UNLESS_AFFORDABLE(2 * 0.05);
  // (ROS34PW2 with the ROS2 stage linearization passed the bound by 1.06 %, measured
  // 2026-12-17; with its stages projected on the bond lengths, 2026-12-18, it passes.)
  // A contact formed at gap 0 relaxes (overdamped, no inertia) monotonically to the JKR
  // zero-load gap: its gap must never pass below it. Allowance 1% of the gap (3 pm), as
  // above: the load of the flow shifts h(F) by < 1e-5 relative. (The tangent-stiffness
  // Newton jump of the implicit step went to -0.55 nm before coming back.)
  for (const char* pop : {"A", "B"}) {
    const RunConfig cfg = config(pop);
    auto sys = make_system({Vec3(0, 0, -1)}, {Vec3(0, 0, 1)}, cfg.springs_enabled());
    sys.bonds = {dem::new_bond(sys.x, 0, 1, cfg.springs_enabled())};
    const dem::DemReport rep = dem::simulate(sys, 0.05, cfg, settings(cfg));
    EXPECT_GE(rep.min_gap_seen, kJkrZeroLoadGap - 0.01 * std::abs(kJkrZeroLoadGap)) << pop;
    EXPECT_NEAR(gap(sys, 0, 1), kJkrZeroLoadGap, 0.01 * std::abs(kJkrZeroLoadGap)) << pop;
  }
}

TEST_P(DemPhysics, BondedDimerOfPopulationBTumblesLikeTheRigidDoublet) {
  SKIP_UNLESS_AFFORDABLE(8.0);
  // Reference: the rigid-body motion of the same doublet from lib/hydro's rigid-group
  // solver (6 unknowns for the pair), integrated with RK4 at dt = 0.01 (its own error
  // ~1e-8). Both start with the axis along the flow (z) in the shear plane (y-z).
  const RunConfig cfg = config("B");
  const double T = 8.0;  // about half a Jeffery period of a touching doublet
  hydro::StokesianSystem hs;
  auto axis_rate = [&](const Vec3& d) {
    hs.set_positions({-0.5 * d, 0.5 * d});
    const auto m = hs.solve_rigid({{0, 1}}, Eigen::VectorXd::Zero(12), 1.0);
    return Vec3(m.angular_velocity[0].cross(d));
  };
  const double r = 2.0 + kJkrZeroLoadGap;
  Vec3 d(0, 0, r);
  const double dt = 0.01;
  for (int k = 0; k < static_cast<int>(T / dt); ++k) {
    const Vec3 k1 = axis_rate(d), k2 = axis_rate(d + 0.5 * dt * k1), k3 = axis_rate(d + 0.5 * dt * k2),
               k4 = axis_rate(d + dt * k3);
    d += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    d *= r / d.norm();
  }
  const double ref_angle = std::atan2(d.y(), d.z());
  auto sys = make_system({Vec3(0, 0, -r / 2)}, {Vec3(0, 0, r / 2)}, true);
  sys.bonds = {dem::new_bond(sys.x, 0, 1, true)};
  dem::simulate(sys, T, cfg, settings(cfg));
  const Vec3 e = sys.x[1] - sys.x[0];
  double angle = std::atan2(e.y(), e.z());
  if (angle - ref_angle > M_PI) angle -= 2 * M_PI;
  if (angle - ref_angle < -M_PI) angle += 2 * M_PI;

  std::printf("doublet axis after %.1f/gammadot: %.5f rad, rigid-doublet reference %.5f rad\n", T, angle, ref_angle);
  // The reference turned by a large angle (it is not a trivial comparison).
  EXPECT_GT(std::abs(ref_angle), 1.0);
  // 5e-3 rad: the springs let the pair roll by (torque / spring stiffness) ~ 1e-3 rad,
  // and the integrator's phase error at the default tolerance (1e-5) is 3.0e-4 rad here
  // (measured 2026-12-12; 7.4e-3 rad before the stage-point contact force turned with
  // the pair, docs/dem.md).
  EXPECT_NEAR(angle, ref_angle, 5e-3);
  EXPECT_NEAR(e.x(), 0.0, 1e-6);  // stays in the shear plane by symmetry
}

TEST_P(DemPhysics, MonomerCaptureSmallOffsetsCapturedLargeMissedSameForAAndB) {
  SKIP_UNLESS_AFFORDABLE(22 * 4 * M_PI * 0.5);  // 22 encounters, each longer than its 0.5 rotations
  // j released 6 a upstream at (x0, y0). For monomers the springs of population B only
  // act after contact, and no contact breaks, so A and B must give the same outcomes:
  // an exact check. The critical offset along x at y0 = 1 is reported.
  auto captured = [](const char* pop, double x0, double y0) {
    const RunConfig cfg = config(pop);
    auto sys = monomer_pair(x0, y0, 6.0, cfg.springs_enabled());
    dem::simulate(sys, pair_duration(y0, 6.0, 0.5), cfg, settings(cfg));
    return !sys.bonds.empty();
  };
  for (const char* pop : {"A", "B"}) {
    EXPECT_TRUE(captured(pop, 0.2, 1.0)) << pop;
    EXPECT_TRUE(captured(pop, 0.0, 0.5)) << pop;
    EXPECT_FALSE(captured(pop, 1.95, 1.0)) << pop;
    EXPECT_FALSE(captured(pop, 0.0, 1.98)) << pop;
  }
  double crit[2];
  for (int p = 0; p < 2; ++p) {
    const char* pop = p == 0 ? "A" : "B";
    double lo = 0.2, hi = 1.95;
    for (int it = 0; it < 7; ++it) {
      const double mid = 0.5 * (lo + hi);
      (captured(pop, mid, 1.0) ? lo : hi) = mid;
    }
    crit[p] = 0.5 * (lo + hi);
  }
  EXPECT_NEAR(crit[0], crit[1], 0.02) << "critical offsets of A and B differ";
  ::testing::Test::RecordProperty("critical_x0_at_y0_1_A", std::to_string(crit[0]));
  ::testing::Test::RecordProperty("critical_x0_at_y0_1_B", std::to_string(crit[1]));
  std::printf("critical offset x0 at y0 = a: A %.3f a, B %.3f a\n", crit[0], crit[1]);
}

TEST_P(DemPhysics, EncountersConservePrimaryParticlesAndClassifyOutcomes) {
  SKIP_UNLESS_AFFORDABLE(pair_duration(0.8, 7, 0.25) + 2.0);
  const RunConfig cfg = config("B");
  // Monomer onto a dimer: aggregation, 3 particles, one aggregate.
  auto sys = make_system({Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.3, 0.8, -7)}, true);
  dem::simulate(sys, pair_duration(0.8, 7, 0.25), cfg, settings(cfg));
  std::string oc;
  auto out = dem::split_components(sys, &oc);
  EXPECT_EQ(oc, "aggregation");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].size(), 3);
  EXPECT_EQ(out[0].id, -1);
  // A far pass: miss, ids kept, members unchanged.
  auto miss = make_system({Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(5, 1, -7)}, true);
  dem::simulate(miss, 2.0, cfg, settings(cfg));
  out = dem::split_components(miss, &oc);
  EXPECT_EQ(oc, "miss");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, 0);
  EXPECT_EQ(out[1].id, 1);
  EXPECT_EQ(out[0].size() + out[1].size(), 3);
}

TEST(DemPhysics, OutcomeClassificationOnConstructedGraphs) {
  // Constructed contact graphs (no dynamics): i = {0,1,2}, j = {3,4}.
  auto sys = make_system({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(4, 0, 0)}, {Vec3(0, 5, 0), Vec3(2, 5, 0)}, false);
  std::string oc;
  // Split: i loses its bond 1-2.
  auto split = sys;
  split.bonds.erase(
      std::remove_if(split.bonds.begin(), split.bonds.end(), [](const Bond& b) { return b.p == 1 && b.q == 2; }),
      split.bonds.end());
  auto out = dem::split_components(split, &oc);
  EXPECT_EQ(oc, "split");
  EXPECT_EQ(out.size(), 3u);
  // Exchange: particle 2 leaves i and joins j.
  auto ex = split;
  ex.bonds.push_back({2, 3});
  out = dem::split_components(ex, &oc);
  EXPECT_EQ(oc, "exchange");
  EXPECT_EQ(out.size(), 2u);
  for (const auto& a : out) EXPECT_EQ(a.id, -1);
  // Aggregation: a bond between the two.
  auto agg = sys;
  agg.bonds.push_back({2, 3});
  out = dem::split_components(agg, &oc);
  EXPECT_EQ(oc, "aggregation");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].size(), 5);
  EXPECT_EQ(out[0].bonds.size(), 4u);
  // Miss.
  out = dem::split_components(sys, &oc);
  EXPECT_EQ(oc, "miss");
  int total = 0;
  for (const auto& a : out) total += a.size();
  EXPECT_EQ(total, 5);
}

TEST_P(DemPhysics, NumericalFailuresStopWithADiagnostic) {
  const RunConfig cfg = config("A");
  const std::string dump = (std::filesystem::temp_directory_path() / "shearagg-dem-failure.json").string();
  std::filesystem::remove(dump);
  // Overlapping particles that are not in contact: the vdW force is singular there.
  auto sys = make_system({Vec3(0, 0, 0)}, {Vec3(0, 0, 1.9)}, false);
  dem::DemSettings s = settings(cfg);
  s.failure_dump_path = dump;
  try {
    dem::simulate(sys, 1.0, cfg, s);
    FAIL() << "expected a numerical failure";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Numerical);
    EXPECT_NE(std::string(e.what()).find(dump), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::exists(dump));
  std::filesystem::remove(dump);
  // Non-finite input.
  auto nan = make_system({Vec3(0, 0, 0)}, {Vec3(0, std::nan(""), 5)}, false);
  EXPECT_THROW(dem::simulate(nan, 1.0, cfg, settings(cfg)), Error);
  // Step-size collapse: a floor above the first trial step.
  auto ok = monomer_pair(0.2, 1.0, 6.0, false);
  dem::DemSettings floor = settings(cfg);
  floor.dt_min = 1.0;
  try {
    dem::simulate(ok, 5.0, cfg, floor);
    FAIL() << "expected a step-size collapse";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Numerical);
    EXPECT_NE(std::string(e.what()).find("collapsed"), std::string::npos) << e.what();
  }
}

TEST(DemPhysics, ABondGivenWithItsEndsSwappedKeepsItsTorsion) {
  // E15: phi accumulates (Omega_b - Omega_a) . n_ab; swapping a and b flips both factors,
  // so a bond stored as (q, p) carries the same torsion as (p, q), with its rods swapped.
  auto sys = make_system({Vec3(0, 0, -1), Vec3(0, 0, 1)}, {}, true);
  ASSERT_EQ(sys.bonds.size(), 1u);
  Bond b = sys.bonds[0];
  b.torsion = 0.05;
  std::swap(b.p, b.q);
  std::swap(b.rod_p, b.rod_q);
  sys.bonds = {b};
  std::string outcome;
  const auto parts = dem::split_components(sys, &outcome);
  ASSERT_EQ(parts.size(), 1u);
  ASSERT_EQ(parts[0].bonds.size(), 1u);
  EXPECT_EQ(parts[0].bonds[0].p, 0);
  EXPECT_EQ(parts[0].bonds[0].q, 1);
  EXPECT_EQ(parts[0].bonds[0].torsion, 0.05);
  EXPECT_EQ(parts[0].bonds[0].rod_p, b.rod_q);
}

TEST(DemHydroParams, TheHydroModulesOwnDefaultsAreTheSchemasAtTheReferenceRadius) {
  // lib/hydro does not read the configuration: HydroParams' defaults (used by the hydro
  // tests and stokes-probe) are the schema's defaults in units of a = 500 nm. They must
  // not drift apart from the schema (the one source): the DEM's parameters from the
  // default configuration are the same values. 4 ulp (EXPECT_DOUBLE_EQ): 1e-10 m / 5e-7 m
  // is not exactly the literal 2e-4 in binary.
  const RunConfig cfg = parse_config(nlohmann::json{{"config_version", 1}}, "defaults");
  ASSERT_EQ(cfg.system.radius, 500e-9);
  const hydro::HydroParams from_schema = dem::dem_hydro_params(cfg);
  const hydro::HydroParams own;
  EXPECT_DOUBLE_EQ(from_schema.lubrication_cutoff, own.lubrication_cutoff);
  EXPECT_DOUBLE_EQ(from_schema.lubrication_range, own.lubrication_range);
  EXPECT_DOUBLE_EQ(from_schema.lubrication_full_gap, own.lubrication_full_gap);  // set_lubrication_range's rule
  // The one deliberate difference: the hydro module's default is exact SD (rebuild at
  // every set_positions), the run's is a reuse criterion (hydrodynamics.far_field_refresh).
  EXPECT_EQ(own.refresh_fraction, 0.0);
  EXPECT_EQ(from_schema.refresh_fraction, cfg.hydro.far_field_refresh);
}
