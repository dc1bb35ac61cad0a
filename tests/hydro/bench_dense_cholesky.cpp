// Google Benchmark: dense Cholesky of an SPD n x n matrix, Eigen's LLT against LAPACK
// dpotrf from OpenBLAS, at n = 300, 618 (6N for N = 103: the DEM's stage matrix and
// R_FU) and 1200 (docs/performance.md "Per-step cost"). The LAPACK variant is built only
// when tests/hydro/CMakeLists.txt finds the single-threaded OpenBLAS of Debian
// (libopenblas-serial-dev; not a dependency of the project: measured not faster here).
//   BM_EigenLLT/n      Eigen::LLT (copy into the factor's storage + blocked factorization)
//   BM_EigenLLTInPlace/n  Eigen::LLT<Ref<MatrixXd>> on a buffer refilled from the matrix
//   BM_LapackDpotrf/n  the buffer refilled, then dpotrf_("L")
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#ifdef SHEARAGG_BENCH_LAPACK
extern "C" void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
#endif

namespace {
Eigen::MatrixXd spd(int n) {
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  return B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
}

void BM_EigenLLT(benchmark::State& st) {
  const Eigen::MatrixXd A = spd(static_cast<int>(st.range(0)));
  Eigen::LLT<Eigen::MatrixXd> llt(A.rows());
  for (auto _ : st) {
    llt.compute(A);
    benchmark::DoNotOptimize(llt.matrixLLT().data());
  }
}
BENCHMARK(BM_EigenLLT)->Arg(300)->Arg(618)->Arg(1200)->Unit(benchmark::kMillisecond);

void BM_EigenLLTInPlace(benchmark::State& st) {
  const Eigen::MatrixXd A = spd(static_cast<int>(st.range(0)));
  Eigen::MatrixXd W(A.rows(), A.cols());
  for (auto _ : st) {
    W.triangularView<Eigen::Lower>() = A;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(W);
    benchmark::DoNotOptimize(W.data());
  }
}
BENCHMARK(BM_EigenLLTInPlace)->Arg(300)->Arg(618)->Arg(1200)->Unit(benchmark::kMillisecond);

#ifdef SHEARAGG_BENCH_LAPACK
void BM_LapackDpotrf(benchmark::State& st) {
  const Eigen::MatrixXd A = spd(static_cast<int>(st.range(0)));
  Eigen::MatrixXd W(A.rows(), A.cols());
  const int n = static_cast<int>(A.rows());
  const char uplo = 'L';
  for (auto _ : st) {
    W.triangularView<Eigen::Lower>() = A;
    int info = 0;
    dpotrf_(&uplo, &n, W.data(), &n, &info);
    if (info != 0) st.SkipWithError("dpotrf failed");
    benchmark::DoNotOptimize(W.data());
  }
}
BENCHMARK(BM_LapackDpotrf)->Arg(300)->Arg(618)->Arg(1200)->Unit(benchmark::kMillisecond);
#endif
}  // namespace

BENCHMARK_MAIN();
