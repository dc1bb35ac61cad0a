// Golden-encounter regression: fixed encounters re-run with the default integrator and
// settings against results stored by `build/bench/dem_reference golden
// tests/data/dem/golden` (tests/dem/reference_cases.hpp). Not an accuracy check (that
// is the yardstick, docs/dem.md): it makes every change that moves results visible.
// A change that moves them on purpose regenerates the files in the same commit and
// says by how much in its message.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "reference_cases.hpp"

using namespace shearagg;
using namespace shearagg::testing;

namespace {
constexpr double kGoldenBound = 5e-4;  // units of a; justified in StoredEncountersAreReproduced
std::vector<std::string> golden_files() {
  std::vector<std::string> f;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SHEARAGG_TEST_DATA) + "/dem/golden"))
    if (e.path().extension() == ".json") f.push_back(e.path().string());
  std::sort(f.begin(), f.end());
  return f;
}
}  // namespace

TEST(DemGolden, StoredEncountersAreReproduced) {
  const auto files = golden_files();
  ASSERT_EQ(files.size(), golden_cases().size()) << "every golden case has a stored result";
  for (const auto& path : files) {
    const StoredResult ref = read_stored(path);
    const StoredResult r = run_case(ref.input, {});
    const double d = max_deviation(r.x, ref.x);
    std::printf("%-28s steps %lld (stored %lld), max |dx| %.2e a\n", ref.input.name.c_str(),
                static_cast<long long>(r.steps), static_cast<long long>(ref.steps), d);
    EXPECT_EQ(r.bonds, ref.bonds) << ref.input.name << ": bonded graph moved";
    // Same code, same inputs: on the generating build (native Release) the results are
    // bit-identical. Other compilers and CPUs round differently (fused multiply-adds,
    // vector widths), and the adaptive controller turns round-off into a slightly
    // different step sequence: measured against the portable -O1 sanitizer build
    // (2026-12-16) up to 6.5e-5 a (monomer-dimer-A, 1412 against 1414 steps), the other
    // cases 1e-11 .. 5e-6 a. The bound, 5e-4 a, is 8x that; changing a setting of the
    // method moves these encounters by far more (a tenfold tolerance: below).
    EXPECT_LT(d, kGoldenBound) << ref.input.name << ": final positions moved";
  }
}

TEST(DemGolden, TheComparisonCanFail) {
  // The same comparison detects a change of the settings: a tenfold looser tolerance
  // moves the monomer-dimer encounter by far more than the golden bound (measured
  // 2026-12-16: see the printed value).
  const StoredResult ref = read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/golden/monomer-dimer-B.json");
  RunOverrides o;
  o.tol = 1e-4;
  const StoredResult r = run_case(ref.input, o);
  const double d = max_deviation(r.x, ref.x);
  std::printf("tol 1e-4 against the stored tol 1e-5 result: max |dx| %.2e a\n", d);
  EXPECT_GT(d, 10 * kGoldenBound);
}

TEST(DemGolden, IterativeMobilitySolvesReproduceTheStoredEncounters) {
  // The stage-point mobility solves by preconditioned conjugate gradients
  // (DemSettings::iterative_min_particles, the default only from 80 particles) switched
  // on at every size: the golden encounters (2-10 particles, solved by factorization
  // when stored) are reproduced within the same bound. Measured 2026-12-21: 1e-11 to
  // 2e-5 a, the same step counts except monomer-dimer-B (1251 against 1253); on the
  // yardstick the same steps and deviations to three digits except the chaotic whole A
  // encounters (docs/hydro.md "Iterative mobility solves").
  long solves = 0;
  for (const auto& path : golden_files()) {
    const StoredResult ref = read_stored(path);
    RunOverrides o;
    o.iterative_min_particles = 1;
    dem::DemReport rep;
    const StoredResult r = run_case(ref.input, o, &rep);
    solves += rep.iterative_solves;
    const double d = max_deviation(r.x, ref.x);
    std::printf("%-28s steps %lld (stored %lld), iterative solves %ld (fallbacks %ld), max |dx| %.2e a\n",
                ref.input.name.c_str(), static_cast<long long>(r.steps), static_cast<long long>(ref.steps),
                rep.iterative_solves, rep.iterative_fallbacks, d);
    EXPECT_EQ(r.bonds, ref.bonds) << ref.input.name << ": bonded graph moved";
    EXPECT_LT(d, kGoldenBound) << ref.input.name << ": final positions moved";
  }
  EXPECT_GT(solves, 0) << "the iterative solves were not used";
}
