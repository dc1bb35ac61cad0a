// Benchmark of the colloidal force field (docs/model.md section 4): one aggregate of 200
// particles with 300 bonds (JKR contacts; population B: with springs), vdW between all
// 19900 pairs (no cut-off, the default). Figures in docs/contact.md "Performance".
#include <benchmark/benchmark.h>

#include <random>

#include "contact_test_util.hpp"

namespace {

using namespace shearagg::contact;

// Random cluster of 200 particles with exactly 300 bonds: 199 attachment bonds of a tree
// plus 101 triangle closures (random_cluster with p_loop), first seed that gives 300.
const testing::Config& cluster(PopulationModel pop) {
  static testing::Config cfg[2];
  static bool made[2] = {false, false};
  const int k = pop == PopulationModel::B ? 1 : 0;
  if (!made[k]) {
    const ContactModel m = testing::reference_model(pop);
    for (unsigned seed = 1;; ++seed) {
      std::mt19937_64 rng(seed);
      cfg[k] = testing::random_cluster(m, 200, rng, 0.002, 0.5);
      if (cfg[k].contacts.size() == 300) break;
    }
    made[k] = true;
  }
  return cfg[k];
}

void BM_Forces(benchmark::State& st, PopulationModel pop) {
  const ForceField ff(testing::reference_model(pop));
  const testing::Config& c = cluster(pop);
  Eigen::VectorXd f;
  for (auto _ : st) {
    ff.evaluate(c.x, c.contacts, f);
    benchmark::DoNotOptimize(f.data());
  }
  st.counters["bonds"] = double(c.contacts.size());
}

void BM_ForcesAndJacobian(benchmark::State& st, PopulationModel pop) {
  const ForceField ff(testing::reference_model(pop));
  const testing::Config& c = cluster(pop);
  Eigen::VectorXd f;
  Jacobian J;
  for (auto _ : st) {
    ff.evaluate(c.x, c.contacts, f, &J);
    benchmark::DoNotOptimize(J.central.data());
  }
  st.counters["central_blocks"] = double(J.central.size());
  st.counters["spring_blocks"] = double(J.springs.size());
}

// The same with the optional vdW cut-off at a gap of 1 um (2 a): pairs beyond it are skipped.
void BM_ForcesAndJacobianCutoff(benchmark::State& st) {
  ContactParams p = ContactParams::schema_defaults();
  p.population = PopulationModel::B;
  p.vdw_cutoff = 1e-6;
  const ForceField ff(make_model(p, testing::reference_units()));
  const testing::Config& c = cluster(PopulationModel::B);
  Eigen::VectorXd f;
  Jacobian J;
  for (auto _ : st) {
    ff.evaluate(c.x, c.contacts, f, &J);
    benchmark::DoNotOptimize(J.central.data());
  }
  st.counters["central_blocks"] = double(J.central.size());
}

// What an implicit step adds on top: J scattered into a dense 6N x 6N (1200 x 1200) matrix
// (the Stokesian resistance matrix is dense anyway).
void BM_JacobianAddToDense(benchmark::State& st) {
  const ForceField ff(testing::reference_model(PopulationModel::B));
  const testing::Config& c = cluster(PopulationModel::B);
  Eigen::VectorXd f;
  Jacobian J;
  ff.evaluate(c.x, c.contacts, f, &J);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(1200, 1200);
  for (auto _ : st) {
    J.add_to(M, -1e-3);
    benchmark::DoNotOptimize(M.data());
  }
}

// Matrix-free product J v (for a Krylov solver).
void BM_JacobianApply(benchmark::State& st) {
  const ForceField ff(testing::reference_model(PopulationModel::B));
  const testing::Config& c = cluster(PopulationModel::B);
  Eigen::VectorXd f;
  Jacobian J;
  ff.evaluate(c.x, c.contacts, f, &J);
  const Eigen::VectorXd v = Eigen::VectorXd::Ones(1200);
  for (auto _ : st) {
    Eigen::VectorXd y = J.apply(v);
    benchmark::DoNotOptimize(y.data());
  }
}

// State update of one step: rods and torsion, hysteresis, yield.
void BM_Advance(benchmark::State& st) {
  const ForceField ff(testing::reference_model(PopulationModel::B));
  const testing::Config& c = cluster(PopulationModel::B);
  const std::vector<Vec3> theta(c.x.size(), Vec3(1e-6, 2e-6, -1e-6));
  ContactSet s = c.contacts;
  for (auto _ : st) {
    StepReport r = ff.advance(c.x, c.x, theta, s);
    benchmark::DoNotOptimize(r.formed.data());
  }
}

BENCHMARK_CAPTURE(BM_Forces, A, PopulationModel::A)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Forces, B, PopulationModel::B)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ForcesAndJacobian, A, PopulationModel::A)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ForcesAndJacobian, B, PopulationModel::B)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForcesAndJacobianCutoff)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_JacobianAddToDense)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_JacobianApply)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Advance)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
