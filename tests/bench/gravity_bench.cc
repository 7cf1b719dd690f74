// The static-equilibrium terms SEIKO evaluates every tick, on the URDF chain: g(q), G(q) = ∂g/∂q,
// K_F(q) = ∂(J_pᵀF)/∂q, and all of them (plus J_pᵀF) from one shared FK pass. Each benchmark
// cycles through the same 1,024 seeded configurations; results go to a sink.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/dynamics/static_derivatives.h"
#include "tests/bench/shipped_chain.h"

namespace teleop {
namespace {

using bench::kNumConfigs;
const Eigen::Vector3d kContactPoint_E(0.0, 0.0, -0.01);
const Eigen::Vector3d kContactForce_B(0.5, -0.3, 6.0);
const SerialChain& Chain() { return bench::ShippedChain(); }
const std::vector<JointVector>& Configs() { return bench::SeededConfigurations(); }

void BM_GravityTorques(benchmark::State& state) {
  const auto& q = Configs();
  std::size_t i = 0;
  for (auto _ : state) {
    JointVector g = GravityTorques(Chain(), q[i++ % kNumConfigs]);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GravityTorques);

void BM_GravityJacobian(benchmark::State& state) {
  const auto& q = Configs();
  std::size_t i = 0;
  for (auto _ : state) {
    Matrix6d G = GravityJacobian(Chain(), q[i++ % kNumConfigs]);
    benchmark::DoNotOptimize(G);
  }
}
BENCHMARK(BM_GravityJacobian);

void BM_ContactForceJacobian(benchmark::State& state) {
  const auto& q = Configs();
  std::size_t i = 0;
  for (auto _ : state) {
    Matrix6d K =
        ContactForceJacobian(Chain(), q[i++ % kNumConfigs], kContactPoint_E, kContactForce_B);
    benchmark::DoNotOptimize(K);
  }
}
BENCHMARK(BM_ContactForceJacobian);

void BM_AllFromOneFkPass(benchmark::State& state) {
  // what one SEIKO tick needs: g, J_p, J_pᵀF, G and K_F at the same q
  const auto& q = Configs();
  std::size_t i = 0;
  ChainFrames frames;
  for (auto _ : state) {
    const JointVector& qi = q[i++ % kNumConfigs];
    Chain().ComputeFrames(qi, &frames);
    JointVector g = GravityTorques(Chain(), frames);
    PointJacobian3d J_p = PointJacobian(Chain(), frames, kContactPoint_E);
    JointVector tau = J_p.transpose() * kContactForce_B;
    Matrix6d G = GravityJacobian(Chain(), frames);
    Matrix6d K = ContactForceJacobian(Chain(), frames, kContactPoint_E, kContactForce_B);
    benchmark::DoNotOptimize(g);
    benchmark::DoNotOptimize(tau);
    benchmark::DoNotOptimize(G);
    benchmark::DoNotOptimize(K);
  }
}
BENCHMARK(BM_AllFromOneFkPass);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
