// Google Benchmark of the hydro module (docs/hydro.md, "Performance"):
//   BM_FullAssemblySolve/N  set_positions (far-field assembly + Cholesky of the 11N
//                           grand mobility + far-field R_FU + lubrication + Cholesky of
//                           R_FU) followed by solve_free: one full SD step.
//   BM_ReusedFarFieldSolve/N  the same step when the reuse criterion keeps the far field.
//   BM_TurnedFarField/N     set_positions of a turned configuration under FarFieldUpdate::Turn
//                           (the kept far field turned by the best fit, lubrication rebuilt),
//                           no solve: the cost of a turn (docs/performance.md "Turning the
//                           far field").
//   BM_EigenCholeskyInverse/N the machine's reference "limit": Eigen LLT of a dense SPD
//                           11N x 11N matrix plus its inverse (LLT solve with identity).
//   BM_RigidBodiesEvaluate/N0/N1  RigidBodyHydro::evaluate of two rigid networks with free
//                           spins (the population-A rigid description, docs/dem.md "Rigid
//                           networks of population A"): body 0 of N0, body 1 of N1 spheres,
//                           10 a apart; the exact far-field coupling per evaluation.
//   BM_ReuseAccuracy/f_permille  two 20-sphere aggregates carried by the shear for 300
//                           steps of 0.01/gammadot (rigid groups, explicit Euler); counters: max relative velocity error of the reused far
//                           field against a full re-inversion, fraction of rebuilds.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "hydro/rigid_bodies.hpp"
#include "hydro/stokesian_system.hpp"

using namespace shearagg::hydro;
using V3 = Eigen::Vector3d;

namespace {
// Random cluster with near-contact gaps (log-uniform in [1e-5, 1] a).
std::vector<V3> cluster(int n, unsigned seed, const V3& offset = V3::Zero()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<V3> x = {offset};
  while (static_cast<int>(x.size()) < n) {
    const V3& base = x[static_cast<size_t>(u(rng) * x.size())];
    V3 dir(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
    if (dir.norm() < 0.1) continue;
    const V3 c = base + dir.normalized() * (2 + std::pow(10.0, -5 + 5 * u(rng)));
    bool ok = true;
    for (const auto& y : x) ok = ok && (c - y).norm() >= 2 + 1e-5;
    if (ok) x.push_back(c);
  }
  return x;
}
// Two aggregates of n/2 spheres, as in an encounter.
std::vector<V3> encounter(int n) {
  auto a = cluster(n / 2, 1), b = cluster(n - n / 2, 2, V3(0, 3, -25));
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
}  // namespace

static void BM_FullAssemblySolve(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto x = encounter(n);
  StokesianSystem sys;
  const Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * n);
  for (auto _ : st) {
    sys.set_positions(x);
    benchmark::DoNotOptimize(sys.solve_free(F, 1.0).U_Omega.data());
  }
  st.counters["lub_pairs"] = sys.lubrication_pairs();
  st.counters["matrix_11N"] = 11 * n;
}
BENCHMARK(BM_FullAssemblySolve)->Arg(2)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

static void BM_ReusedFarFieldSolve(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  auto x = encounter(n);
  HydroParams p;
  p.refresh_fraction = 1e9;  // always reuse after the first build
  StokesianSystem sys(p);
  sys.set_positions(x);
  const Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * n);
  for (auto _ : st) {
    x[0].x() += 1e-9;
    sys.set_positions(x);
    benchmark::DoNotOptimize(sys.solve_free(F, 1.0).U_Omega.data());
  }
}
BENCHMARK(BM_ReusedFarFieldSolve)->Arg(2)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

static void BM_TurnedFarField(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto x = encounter(n);
  HydroParams p;
  p.refresh_fraction = 1e9;  // always reuse after the first build
  StokesianSystem sys(p);
  sys.set_positions(x);
  std::vector<V3> y[2] = {x, x};
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(1e-3, V3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  for (auto& v : y[1]) v = Q * v;
  int k = 0;
  for (auto _ : st) {
    k ^= 1;
    sys.set_positions(y[k], StokesianSystem::FarFieldUpdate::Turn);
    benchmark::DoNotOptimize(sys.R_FU().data());
  }
  st.counters["rotations"] = static_cast<double>(sys.reuse_stats().far_field_rotations);
}
BENCHMARK(BM_TurnedFarField)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

static void BM_EigenCholeskyInverse(benchmark::State& st) {
  const int m = 11 * static_cast<int>(st.range(0));
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(m, m);
  A = A * A.transpose() + m * Eigen::MatrixXd::Identity(m, m);
  for (auto _ : st) {
    Eigen::LLT<Eigen::MatrixXd> llt(A);
    Eigen::MatrixXd inv = llt.solve(Eigen::MatrixXd::Identity(m, m));
    benchmark::DoNotOptimize(inv.data());
  }
}
BENCHMARK(BM_EigenCholeskyInverse)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

static void BM_RigidBodiesEvaluate(benchmark::State& st) {
  const int n0 = static_cast<int>(st.range(0)), n1 = static_cast<int>(st.range(1));
  auto x = cluster(n0, 1);
  V3 far = V3::Zero();
  for (const auto& y : x) far = far.cwiseMax(y);
  const auto b = cluster(n1, 2, V3(far.x() + 10, 0, 0));
  std::vector<std::vector<int>> groups(2);
  for (int k = 0; k < n0; ++k) groups[0].push_back(k);
  for (int k = 0; k < n1; ++k) groups[1].push_back(n0 + k);
  x.insert(x.end(), b.begin(), b.end());
  RigidBodyHydro rb{HydroParams{}};
  rb.set_bodies(groups, x, true);
  const Eigen::Matrix3d Q1 = Eigen::AngleAxisd(0.3, V3(0, 0, 1)).toRotationMatrix();
  const std::vector<V3> X = {rb.initial_centroid(0), rb.initial_centroid(1) + V3(-1, 0.5, 0)};
  const std::vector<Eigen::Matrix3d> Q = {Eigen::Matrix3d::Identity(), Q1};
  Eigen::MatrixXd A;
  Eigen::VectorXd bv;
  for (auto _ : st) {
    rb.evaluate(X, Q, 1.0, A, bv);
    benchmark::DoNotOptimize(A.data());
    benchmark::DoNotOptimize(rb.particle_loads(Eigen::VectorXd::Zero(rb.unknowns())).data());
  }
  st.counters["unknowns"] = rb.unknowns();
  st.counters["A_trace"] = A.trace();  // the same in both variants compared (a check, not a timing)
}
BENCHMARK(BM_RigidBodiesEvaluate)->Args({50, 1})->Args({100, 10})->Args({130, 130})->Args({190, 135})
    ->Unit(benchmark::kMillisecond);

static void BM_ReuseAccuracy(benchmark::State& st) {
  constexpr int kSteps = 300;
  const double f = st.range(0) * 1e-3;
  double max_err = 0, rebuild_frac = 0;
  for (auto _ : st) {
    auto x0 = cluster(20, 3), x1 = cluster(20, 4, V3(1.0, 4.0, -14.0));
    std::vector<V3> x = x0;
    x.insert(x.end(), x1.begin(), x1.end());
    const int n = static_cast<int>(x.size());
    std::vector<std::vector<int>> groups(2);
    for (int k = 0; k < n; ++k) groups[k < 20 ? 0 : 1].push_back(k);
    HydroParams p;
    p.refresh_fraction = f;
    StokesianSystem reuse(p), full;
    const Eigen::VectorXd F = Eigen::VectorXd::Zero(6 * n);
    const double dt = 0.01;  // in 1/gammadot: 300 steps carry aggregate 2 ~ 12 a along z
    max_err = 0;
    for (int step = 0; step < kSteps; ++step) {
      reuse.set_positions(x);
      full.set_positions(x);
      const RigidMotion a = reuse.solve_rigid(groups, F, 1.0), b = full.solve_rigid(groups, F, 1.0);
      const Eigen::VectorXd rel = b.particles.U_Omega - full.undisturbed(1.0);  // disturbance motion
      max_err = std::max(max_err, (a.particles.U_Omega - b.particles.U_Omega).norm() / rel.norm());
      for (int k = 0; k < n; ++k) x[k] += dt * b.particles.U_Omega.segment<3>(6 * k);
    }
    rebuild_frac = reuse.reuse_stats().far_field_builds / double(kSteps);
  }
  st.counters["max_rel_err"] = max_err;
  st.counters["rebuild_fraction"] = rebuild_frac;
}
BENCHMARK(BM_ReuseAccuracy)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
