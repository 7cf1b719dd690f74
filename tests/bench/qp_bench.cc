// One SEIKO-sized QP solve (core/ik/seiko_ik.h: 9 variables, 3 equalities, 36 inequalities):
// our DenseQpSolver (Goldfarb–Idnani) next to Ipopt 3.11 (tests/support/ipopt_qp.h, the test
// oracle) on the same 64 seeded random strictly convex QPs (tests/support/random_qp.h), cycled.
// Before timing, main() checks that both give the same x to 1e-6 on all of them, and stops if not.
//
//   OursSolve      DenseQpSolver::Solve: Cholesky, J = L⁻ᵀ, dual active-set steps
//   OursFactorOnly the same solver on the problem with its constraints removed (Cholesky + the
//                  unconstrained minimum): the floor under every solve
//   IpoptSolve     Ipopt (MUMPS, tol 1e-10, adaptive μ) from x = 0
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdio>
#include <random>
#include <vector>

#include "core/ik/qp/dense_qp.h"
#include "tests/support/ipopt_qp.h"
#include "tests/support/random_qp.h"

namespace teleop {
namespace {

using testing::kSeikoQpEq;
using testing::kSeikoQpIn;
using testing::kSeikoQpN;
using testing::OwnedQp;

constexpr int kNumCases = 64;

const std::vector<OwnedQp>& Cases() {
  static const std::vector<OwnedQp> cases = [] {
    std::mt19937_64 rng(4242);
    std::vector<OwnedQp> v;
    for (int i = 0; i < kNumCases; ++i) v.push_back(testing::RandomSeikoQp(rng));
    return v;
  }();
  return cases;
}

void BM_OursSolve(benchmark::State& state) {
  DenseQpSolver solver(kSeikoQpN, kSeikoQpEq, kSeikoQpIn);
  Eigen::Matrix<double, kSeikoQpN, 1> x;
  long iterations = 0;
  int i = 0;
  for (auto _ : state) {
    const Status s = solver.Solve(Cases()[i].problem(), x);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(x.data());
    iterations += solver.iterations();
    i = (i + 1) % kNumCases;
  }
  state.counters["steps"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_OursSolve);

void BM_OursFactorOnly(benchmark::State& state) {
  DenseQpSolver solver(kSeikoQpN, kSeikoQpEq, kSeikoQpIn);
  Eigen::Matrix<double, kSeikoQpN, 1> x;
  const Eigen::MatrixXd no_rows(0, kSeikoQpN);
  const Eigen::VectorXd no_values(0);
  int i = 0;
  for (auto _ : state) {
    const OwnedQp& qp = Cases()[i];
    const Status s = solver.Solve({qp.H, qp.c, no_rows, no_values, no_rows, no_values}, x);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(x.data());
    i = (i + 1) % kNumCases;
  }
}
BENCHMARK(BM_OursFactorOnly);

void BM_IpoptSolve(benchmark::State& state) {
  testing::IpoptQpSolver solver;
  int i = 0;
  for (auto _ : state) {
    const testing::IpoptQpResult r = solver.Solve(Cases()[i].problem());
    benchmark::DoNotOptimize(r.x.data());
    i = (i + 1) % kNumCases;
  }
}
BENCHMARK(BM_IpoptSolve)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace teleop

int main(int argc, char** argv) {
  using namespace teleop;
  DenseQpSolver ours(testing::kSeikoQpN, testing::kSeikoQpEq, testing::kSeikoQpIn);
  testing::IpoptQpSolver ipopt;
  Eigen::VectorXd x(testing::kSeikoQpN);
  for (const testing::OwnedQp& qp : Cases()) {
    const testing::IpoptQpResult reference = ipopt.Solve(qp.problem());
    if (!ours.Solve(qp.problem(), x).ok() || !reference.solved ||
        (x - reference.x).cwiseAbs().maxCoeff() > 1e-6) {
      std::fprintf(stderr, "qp_bench: DenseQpSolver and Ipopt disagree; not timing\n");
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
