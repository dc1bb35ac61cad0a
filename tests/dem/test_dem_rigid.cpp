// The rigid-cluster integrator (in development, rigid_clusters.hpp) where it is proven,
// against the yardstick (tests/data/dem/yardstick, tol 1e-6 with the far field exact at
// every evaluation). The trajectory writer's frame rule: test_trajectory.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "reference_cases.hpp"

using namespace shearagg;
using namespace shearagg::testing;

TEST(RigidClusters, DoubletEncounterMatchesTheYardstick) {
  // A whole E20 monomer-monomer encounter of population B: the bonded doublet tumbles
  // for ~100/gammadot. Measured 2026-12-16: 484 steps, 2.6e-4 a from the yardstick
  // (the default implicit integrator: 9484 steps, 2.7e-2 a).
  const StoredResult ref = read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/yardstick/whole-1+1-B.json");
  RunOverrides o;
  o.integrator = DemIntegrator::Rigid;
  dem::DemReport rep;
  const StoredResult r = run_case(ref.input, o, &rep);
  const double d = max_deviation(r.x, ref.x);
  std::printf("rigid: %lld steps, max |dx| %.2e a from the yardstick\n", static_cast<long long>(r.steps), d);
  EXPECT_EQ(r.bonds, ref.bonds);
  EXPECT_EQ(rep.rigid_handovers, 0) << "a doublet's spring loads stay far below yield";
  // 1e-3 a: four times the measured deviation (round-off in the step sequence across
  // builds), and 27x below the default integrator's deviation on the same encounter.
  EXPECT_LT(d, 1e-3);
  EXPECT_LT(r.steps, ref.steps / 10);
}

TEST(RigidClusters, MonomerOntoADimerKeepsTheBondedGraph) {
  // Capture of a monomer by a bonded dimer (golden case): same bonds as the default,
  // particles conserved, final positions within the default's own deviation from a
  // tight solution (measured: rigid 7.0e-4 a, default 1.2e-3 a from tol 1e-6 with an
  // exact far field; rigid against the stored default 1.9e-3 a). Bound 5e-3 a.
  const StoredResult ref = read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/golden/monomer-dimer-B.json");
  RunOverrides o;
  o.integrator = DemIntegrator::Rigid;
  const StoredResult r = run_case(ref.input, o);
  ASSERT_EQ(r.x.size(), ref.x.size());
  EXPECT_EQ(r.bonds, ref.bonds);
  EXPECT_LT(max_deviation(r.x, ref.x), 5e-3);
}

TEST(RigidClusters, RefusesPopulationA) {
  // Population A's contacts roll and slide freely: its clusters are not rigid.
  const RunConfig cfg = dem_config("A");
  auto sys = make_system({Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(0.4, 0.8, -3.8)}, false);
  dem::DemSettings s = dem::DemSettings::from_config(cfg);
  s.integrator = DemIntegrator::Rigid;
  try {
    dem::simulate(sys, 1.0, cfg, s);
    FAIL() << "population A accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
  }
}
