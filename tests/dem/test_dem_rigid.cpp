// The rigid-cluster integrator (in development, rigid_clusters.hpp) where it is proven,
// for population B's rigid bodies and population A's rigid networks,
// against the yardstick (tests/data/dem/yardstick, tol 1e-6 with the far field exact at
// every evaluation). The trajectory writer's frame rule: test_trajectory.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "contact/force_field.hpp"
#include "contact/jkr.hpp"
#include "core/error.hpp"
#include "dem/rigid_clusters.hpp"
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

// ---------------------------------------------------------------- population A
// Rigid networks of centres with free spins (rigid_clusters.hpp, docs/dem.md "A rigid
// network with free spins").

namespace {
// Spheres of radius 1 at the given centres with a bond for every touching pair.
int floppy(const std::vector<Vec3>& x) {
  const auto sys = make_system(x, {}, false);
  contact::ContactSet cs;
  const RunConfig cfg = dem_config("A");
  contact::add_bonds(cs, sys.bonds, 0, contact::make_model(contact::params_from_config(cfg), cfg.units()));
  std::vector<int> all(x.size());
  for (size_t k = 0; k < x.size(); ++k) all[k] = static_cast<int>(k);
  return dem::floppy_modes(x, all, cs);
}

// A stored tight solution (path under tests/data/dem) re-run with the default settings.
struct AgainstTight {
  StoredResult ref, r;
  dem::DemReport rep;
  double deviation = 0;
};
AgainstTight run_default(const std::string& stored) {
  AgainstTight a;
  a.ref = read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/" + stored);
  a.r = run_case(a.ref.input, RunOverrides{}, &a.rep);
  a.deviation = max_deviation(a.r.x, a.ref.x);
  EXPECT_EQ(a.r.bonds, a.ref.bonds) << stored;
  return a;
}
}  // namespace

TEST(RigidNetworks, FloppyModesOfKnownFrameworks) {
  // Bar frameworks of touching unit spheres (bars of length 2), counted by hand:
  // 3P coordinates - 6 rigid motions (5 on a line) - independent bars (Maxwell, with
  // Calladine's correction where a bar is redundant).
  const double s3 = std::sqrt(3.0);
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(1, s3, 0), d(1, s3 / 3, 2 * std::sqrt(2.0 / 3.0));
  EXPECT_EQ(floppy({a}), 0);
  EXPECT_EQ(floppy({a, b}), 0);                                    // a dimer: 6 - 5 - 1
  EXPECT_EQ(floppy({a, b, Vec3(4, 0, 0)}), 2);                     // straight trimer: 9 - 5 - 2 (two bends)
  EXPECT_EQ(floppy({a, b, c}), 0);                                 // triangle: 9 - 6 - 3
  EXPECT_EQ(floppy({a, b, Vec3(2, 2, 0)}), 1);                     // bent trimer: 9 - 6 - 2 (its angle)
  EXPECT_EQ(floppy({a, b, c, d}), 0);                              // tetrahedron: 12 - 6 - 6
  EXPECT_EQ(floppy({a, b, Vec3(2, 2, 0), Vec3(0, 2, 0)}), 2);      // square ring: 12 - 6 - 4
  const Vec3 e = 2 * Vec3(1, s3 / 3, 0) - d;                       // d mirrored through the face a b c
  EXPECT_EQ(floppy({a, b, c, d, e}), 0);                           // triangular bipyramid: 15 - 6 - 9
  EXPECT_EQ(floppy({a, b, c, d, d + Vec3(0, 0, 2)}), 2);           // tetrahedron and a sphere on one bond
  // Octahedron of edge 2: 18 - 6 - 12.
  const double r = std::sqrt(2.0);
  EXPECT_EQ(floppy({Vec3(r, 0, 0), Vec3(-r, 0, 0), Vec3(0, r, 0), Vec3(0, -r, 0), Vec3(0, 0, r), Vec3(0, 0, -r)}),
            0);
}

TEST(RigidNetworks, ADimerTumblesLikeTheFlexibleSolution) {
  // A bonded population-A dimer alone in shear for 6/gammadot: its spheres spin freely and
  // its centres turn as a rigid rod (the collinear body of the rigid-network model, with
  // the axial turn removed). Reference: the flexible implicit integrator at tol 1e-8 with
  // the far field rebuilt at every evaluation (the full model, JKR bond elastic).
  // The bond starts at its unloaded JKR gap (E11 at F = 0), where the flexible solution
  // keeps it: a dimer made at gap 0 would shorten by 6e-4 a in the flexible solution only.
  const RunConfig cfg = dem_config("A");
  const double h0 = contact::jkr_gap(contact::make_model(contact::params_from_config(cfg), cfg.units()), 0.0);
  const Vec3 n = Vec3(0.3, 0.8, -0.5).normalized();
  const std::vector<Vec3> xi = {-(1 + 0.5 * h0) * n, (1 + 0.5 * h0) * n};
  RunOverrides tight;
  tight.tol = 1e-8;
  tight.far_field_refresh = 0;
  tight.yield_tol_factor = tight.run_in_tol_factor = 1;
  ReferenceCase c;
  c.name = "dimer-A";
  c.population = "A";
  c.xi = xi;
  c.duration = 6.0;
  const StoredResult flex = run_case(c, tight);
  RunOverrides o;
  o.integrator = DemIntegrator::Rigid;
  o.tol = 1e-7;
  dem::DemReport rep;
  // The rigid-network threshold is 16 particles; the test lowers it to the dimer.
  o.dev_flags = "minp=2";
  const StoredResult rigid = run_case(c, o, &rep);
  const double d = max_deviation(rigid.x, flex.x);
  const Vec3 n1 = (flex.x[1] - flex.x[0]).normalized();
  std::printf("dimer axis turned by %.3f rad; rigid network %lld steps, %.2e a from the flexible solution\n",
              std::acos(std::clamp(n1.dot(n), -1.0, 1.0)), static_cast<long long>(rigid.steps), d);
  EXPECT_EQ(rep.rigid_handovers, 0);
  EXPECT_GT(std::acos(std::clamp(n1.dot(n), -1.0, 1.0)), 0.5) << "the test needs a dimer that turns";
  // Measured 2026-12-21: 28 steps, 2.1e-9 a. 1e-7 a: one rigid step's tolerance (the
  // bond's elastic stretch under the tumbling loads is smaller still). Started at gap 0
  // instead (the bond's relaxation left out) the deviation is 3.4e-4 a.
  EXPECT_LT(d, 1e-7);
}

TEST(RigidNetworks, CompactAggregatesMatchTheYardstick) {
  // Compact population-A aggregates of the reference run (no floppy modes) with a monomer
  // over 8/gammadot, against their tight solutions (tol 1e-6, far field exact at every
  // evaluation), with the default settings (rigid networks). Measured 2026-12-21: A51 34
  // steps, 1.5e-4 a (flexible throughout, the default before: 2214 steps, 5.8e-3 a); A62
  // 34 steps, 2.8e-4 a (flexible: 2431 steps, 7.2e-3 a).
  for (const char* name : {"yardstick/reference-A51-monomer-8-A", "yardstick-long/reference-A62-monomer-8-A"}) {
    const StoredResult ref = read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/" + name + ".json");
    RunOverrides o;
    dem::DemReport rep;
    const StoredResult r = run_case(ref.input, o, &rep);
    const double d = max_deviation(r.x, ref.x);
    std::printf("%s: rigid network %lld steps, %.2e a from the yardstick\n", name, static_cast<long long>(r.steps), d);
    EXPECT_EQ(r.bonds, ref.bonds);
    EXPECT_EQ(rep.rigid_handovers, 0) << name;
    // 1.5e-3 a: five times the larger measured deviation, and four times below the
    // default integrator's.
    EXPECT_LT(d, 1.5e-3) << name;
    EXPECT_LT(r.steps, ref.steps / 20) << name;
  }
}

TEST(RigidNetworks, AWholeMissIsCloserToTheYardstickThanTheFlexibleIntegrator) {
  // The whole E20 encounter of the A51 pair (112/gammadot, a miss) against its tight
  // solution (tests/data/dem/yardstick-long, 91 028 steps). Measured 2026-12-21: rigid
  // networks 450 steps, 1.7e-2 a, 1.5 s; flexible throughout 32 130 steps, 0.279 a, 81 s.
  const AgainstTight a = run_default("yardstick-long/whole-A51-monomer-A.json");
  const double d = a.deviation;
  std::printf("whole A51 miss: rigid networks %lld steps, %.2e a from the yardstick\n",
              static_cast<long long>(a.r.steps), d);
  EXPECT_EQ(a.rep.rigid_handovers, 0);
  // 3e-2 a: the measured 1.7e-2 with margin for a different step sequence, and nine
  // times below the flexible integrator's deviation.
  EXPECT_LT(d, 3e-2);
}

TEST(RigidNetworks, AWholeCaptureIsCloserToTheYardstickThanTheFlexibleIntegrator) {
  // The A51 aggregate meeting a monomer at y0 = 0.1 R_ij over 140/gammadot: captured, the
  // monomer rolls on one bond, then in a groove on two (82/gammadot), then settles on
  // three. Tight solution in tests/data/dem/yardstick-long (116 832 steps, 13 min CPU).
  // Measured 2026-12-21: rigid networks 2350 steps, 2.7e-2 a (the rolling monomer a body
  // held by its bonds, the run-ins flexible: 3.4/gammadot); flexible throughout 40 037
  // steps, 0.268 a.
  const AgainstTight a = run_default("yardstick-long/hit-A51-monomer-A.json");
  const double d = a.deviation;
  std::printf("whole A51 capture: rigid networks %lld steps, %.2e a from the yardstick, %.2f/gammadot flexible\n",
              static_cast<long long>(a.r.steps), d, a.rep.rigid_flexible_time);
  EXPECT_EQ(a.rep.contacts_formed, 3);
  EXPECT_LT(a.rep.rigid_flexible_time, 10.0) << "only the contact run-ins are flexible";
  // 6e-2 a: twice the measured deviation (a different step sequence moves the capture's
  // run-ins), and four times below the flexible integrator's.
  EXPECT_LT(d, 6e-2);
}

TEST(RigidNetworks, ACaptureOfTwoAggregatesIsCloserToTheYardstickThanTheFlexibleIntegrator) {
  // A32 and A20 of A r1 at event 400 (both rigid), the second released at (0.2, 0.1) R_ij,
  // 140/gammadot: they stick, roll on each other (the merged cluster has no rigid core;
  // the two bodies of before are kept, the bonds between them constraints) and form six
  // contacts. Tight solution (flexible throughout): 110 700 steps, 20 min CPU. Measured
  // 2026-12-21: 2460 steps, 9.1e-3 a, 4.7/gammadot flexible; flexible throughout 37 788
  // steps, 8.9e-2 a.
  const AgainstTight a = run_default("yardstick-long/hit-A32-A20-A.json");
  std::printf("A32 + A20 capture: %lld steps, %.2e a, %.2f/gammadot flexible\n", static_cast<long long>(a.r.steps),
              a.deviation, a.rep.rigid_flexible_time);
  EXPECT_EQ(a.rep.contacts_formed, 6);
  // 6/gammadot: with the bodies of before kept the run-ins alone are flexible (4.7);
  // without them the stuck pair stays flexible until it is rigid as one (8.2, checked).
  EXPECT_LT(a.rep.rigid_flexible_time, 6.0);
  EXPECT_LT(a.deviation, 3e-2);  // three times the measured deviation, three times below the flexible one
}

TEST(RigidNetworks, AFloppyAggregateWithARigidCoreMatchesTheYardstick) {
  // A25 of the reference run has two floppy modes; peeled of its particles with fewer than
  // three bonds it leaves a rigid core, and the peeled particles move as bodies held by
  // their bonds. Measured 2026-12-21: 40 steps, 3.5e-4 a from the yardstick (flexible
  // throughout: 1843 steps, 5.0e-3 a; the whole aggregate as one rigid network: 0.62 a).
  const AgainstTight a = run_default("yardstick-long/reference-A25f2-monomer-8-A.json");
  const double d = a.deviation;
  std::printf("A25 (2 floppy modes): rigid core and held bonds, %lld steps, %.2e a\n",
              static_cast<long long>(a.r.steps), d);
  EXPECT_EQ(a.rep.rigid_handovers, 0);
  EXPECT_LT(d, 1.5e-3);  // as CompactAggregatesMatchTheYardstick
}

TEST(RigidNetworks, AWholeMissOfAFloppyAggregateIsCloserToTheYardstick) {
  // A34 of A r0 at event 400 (three floppy modes: a rigid core and three peeled particles)
  // meeting a monomer over the whole E20 encounter (112/gammadot, a miss), against its
  // tight solution (87 870 steps). Measured 2026-12-21: 726 steps, 4.2e-3 a, 4 s; flexible
  // throughout 34 407 steps, 0.397 a, 38 s.
  const AgainstTight a = run_default("yardstick-long/whole-A34f3-monomer-A.json");
  const double d = a.deviation;
  std::printf("whole A34 (3 floppy modes) miss: %lld steps, %.2e a\n", static_cast<long long>(a.r.steps), d);
  EXPECT_EQ(a.rep.rigid_handovers, 0);
  EXPECT_LT(d, 2e-2);  // five times the measured deviation, twenty times below the flexible integrator's
}

TEST(RigidNetworks, ASmallFloppyPartnerWithoutRigidCoreIsHeldAsSingleParticles) {
  // A27 (rigid) of A r0 at event 600 and A9 of the same snapshot (one floppy mode, every
  // particle with three bonds or more: no core to peel down to), A9 released at
  // (0.5, -1.5) R_ij, 20/gammadot: it passes the larger one and leaves. Its nine
  // particles are single bodies held by their 20 bonds as length constraints. Tight
  // solution (flexible throughout): 15 308 steps. Measured 2026-12-22: 116 steps, 6.9e-4 a,
  // 1.1 s; flexible throughout 5663 steps, 2.8e-2 a, 6.0 s. (Before, the rigid description
  // took coreless floppy clusters of at most four particles: this ran flexible.)
  const AgainstTight a = run_default("yardstick-long/floppy9-A27-pass-A.json");
  std::printf("A27 + floppy A9 pass: %lld steps, %.2e a, %.2f/gammadot flexible\n",
              static_cast<long long>(a.r.steps), a.deviation, a.rep.rigid_flexible_time);
  EXPECT_EQ(a.rep.rigid_handovers, 0);
  EXPECT_EQ(a.rep.rigid_flexible_time, 0.0);
  // 5e-3 a: seven times the measured deviation, six times below the flexible integrator's.
  EXPECT_LT(a.deviation, 5e-3);
}

TEST(RigidNetworks, AFloppyAggregateWithoutRigidCoreTakesTheDefaultPath) {
  // The yardstick's random 49-tree has no rigid core: the rigid description is refused at
  // the start and the encounter is the flexible implicit integrator's, to the last bit.
  const StoredResult ref =
      read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/yardstick/cluster49-monomer-4-A.json");
  dem::DemReport rep;
  ReferenceCase c = ref.input;
  c.duration = 0.5;  // the identity shows as well over an eighth of the case
  const StoredResult r = run_case(c, RunOverrides{}, &rep);  // the default: rigid networks where they hold
  RunOverrides flexible;
  flexible.dev_flags = "norigid";
  const StoredResult def = run_case(c, flexible);
  EXPECT_EQ(rep.rigid_handovers, 1);
  EXPECT_NE(rep.rigid_handover_reason.find("no rigid core"), std::string::npos) << rep.rigid_handover_reason;
  EXPECT_EQ(r.steps, def.steps);
  EXPECT_EQ(max_deviation(r.x, def.x), 0.0);
}

TEST(RigidNetworks, ANumericalFailureWritesTheFailureDump) {
  // A failure inside the rigid description (here: dem.max_steps reached) stops like the
  // flexible integrator's: Error(Numerical) naming the rigid description, the last state
  // in the failure dump.
  const StoredResult ref =
      read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/yardstick/reference-A51-monomer-8-A.json");
  const RunConfig cfg = dem_config("A");
  dem::DemSettings s = dem::DemSettings::from_config(cfg);
  s.max_steps = 5;
  const auto dump = std::filesystem::temp_directory_path() / "shearagg-rigid-failure.json";
  std::filesystem::remove(dump);
  s.failure_dump_path = dump.string();
  auto sys = make_system(ref.input.xi, ref.input.xj, false);
  try {
    dem::simulate(sys, ref.input.duration, cfg, s);
    FAIL() << "no failure";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Numerical);
    EXPECT_NE(std::string(e.what()).find("rigid description"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos) << e.what();
  }
  std::ifstream in(dump);
  ASSERT_TRUE(in.good()) << "no failure dump";
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("positions").size(), ref.input.xi.size() + ref.input.xj.size());
  std::filesystem::remove(dump);
}
