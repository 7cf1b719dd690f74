// FK and geometric Jacobian of the ViperX 300s: ours against KDL's recursive solvers, on the same
// chain from the same URDF, in the same run. Each benchmark cycles through the same 1,024 seeded
// configurations; a result is written to a sink so nothing is optimised away.
#include <benchmark/benchmark.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "tests/bench/shipped_chain.h"

namespace teleop {
namespace {

using bench::kNumConfigs;
const SerialChain& Chain() { return bench::ShippedChain(); }
const KDL::Chain& KdlChain() { return bench::ShippedKdlChain(); }
const std::vector<JointVector>& Configs() { return bench::SeededConfigurations(); }

void BM_OursForward(benchmark::State& state) {
  const auto& q = Configs();
  std::size_t i = 0;
  for (auto _ : state) {
    Eigen::Isometry3d X = Chain().Forward(q[i++ % kNumConfigs]);
    benchmark::DoNotOptimize(X);
  }
}
BENCHMARK(BM_OursForward);

void BM_OursJacobian(benchmark::State& state) {
  const auto& q = Configs();
  std::size_t i = 0;
  for (auto _ : state) {
    Jacobian6d J = Chain().Jacobian(q[i++ % kNumConfigs]);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_OursJacobian);

void BM_OursForwardPlusJacobian(benchmark::State& state) {
  // the two separate calls, as a caller needing both would make them without the combined API
  const auto& q = Configs();
  std::size_t i = 0;
  for (auto _ : state) {
    const JointVector& qi = q[i++ % kNumConfigs];
    Eigen::Isometry3d X = Chain().Forward(qi);
    Jacobian6d J = Chain().Jacobian(qi);
    benchmark::DoNotOptimize(X);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_OursForwardPlusJacobian);

void BM_OursForwardAndJacobianCombined(benchmark::State& state) {
  const auto& q = Configs();
  std::size_t i = 0;
  Eigen::Isometry3d X;
  Jacobian6d J;
  for (auto _ : state) {
    Chain().ForwardAndJacobian(q[i++ % kNumConfigs], &X, &J);
    benchmark::DoNotOptimize(X);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_OursForwardAndJacobianCombined);

std::vector<KDL::JntArray> KdlConfigs() {
  std::vector<KDL::JntArray> out;
  for (const auto& q : Configs()) {
    KDL::JntArray a(6);
    a.data = q;
    out.push_back(a);
  }
  return out;
}

void BM_KdlForward(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(KdlChain());
  const auto q = KdlConfigs();
  KDL::Frame X;
  std::size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(q[i++ % kNumConfigs], X);
    benchmark::DoNotOptimize(X);
  }
}
BENCHMARK(BM_KdlForward);

void BM_KdlJacobian(benchmark::State& state) {
  KDL::ChainJntToJacSolver jac(KdlChain());
  const auto q = KdlConfigs();
  KDL::Jacobian J(6);
  std::size_t i = 0;
  for (auto _ : state) {
    jac.JntToJac(q[i++ % kNumConfigs], J);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_KdlJacobian);

void BM_KdlForwardPlusJacobian(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(KdlChain());
  KDL::ChainJntToJacSolver jac(KdlChain());
  const auto q = KdlConfigs();
  KDL::Frame X;
  KDL::Jacobian J(6);
  std::size_t i = 0;
  for (auto _ : state) {
    const KDL::JntArray& qi = q[i++ % kNumConfigs];
    fk.JntToCart(qi, X);
    jac.JntToJac(qi, J);
    benchmark::DoNotOptimize(X);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_KdlForwardPlusJacobian);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
