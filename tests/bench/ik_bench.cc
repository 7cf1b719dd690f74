// One IK step on the ViperX 300s: our Jacobian + damped least squares (ResolvedRateIk), next to
// KDL's ChainIkSolverVel_wdls (Jacobian + weighted DLS) with the same λ = 0.02 and ε = 0.05, on
// the same chain from the same URDF, in the same run. Every benchmark cycles through the same
// 1,024 seeded configurations and twists. Before timing, main() checks that our step with KDL's
// damping rule gives KDL's q̇ to 1e-9 on all of them, and stops if not.
//
//   OursJointVelocity/kdl_rule  Jacobian + DLS, damping only σᵢ < ε (KDL's rule): like for like
//   OursJointVelocity/damp_all  Jacobian + DLS, damping every σᵢ (our default)
//   OursSolve/pose_...          the whole RRMC step (6-DOF task): FK, error, log, gains, cap,
//                               DLS, limits; position_damp_all: the 3-DOF position task
//   EigenJacobiSvdStep          Jacobian + the same DLS from Eigen's fixed-size 6×6 JacobiSVD
//   KdlWdlsCartToJnt            KDL: JntToJac + SVD (Householder) + DLS
#include <benchmark/benchmark.h>

#include <Eigen/SVD>
#include <cstdio>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <random>
#include <vector>

#include "core/ik/resolved_rate_ik.h"
#include "tests/bench/shipped_chain.h"

namespace teleop {
namespace {

constexpr int kNumCases = 1024;
constexpr double kLambda = 0.02;
constexpr double kEps = 0.05;
const SerialChain& Chain() { return bench::ShippedChain(); }
const KDL::Chain& KdlChain() { return bench::ShippedKdlChain(); }

struct Case {
  JointVector q;
  Vector6d nu;                 ///< twist [v; ω], components uniform in [−1, 1]
  Eigen::Isometry3d X_target;  ///< the pose at another random configuration
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = [] {
    testing::RandomConfigurations configurations(Chain(), 1);
    testing::RandomConfigurations targets(Chain(), 3);
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> component(-1.0, 1.0);
    std::vector<Case> out(kNumCases);
    for (Case& c : out) {
      c.q = configurations.Next();
      for (int i = 0; i < 6; ++i) c.nu(i) = component(rng);
      c.X_target = Chain().Forward(targets.Next());
    }
    return out;
  }();
  return cases;
}

ResolvedRateIkParams Params(DampingScope scope) {
  ResolvedRateIkParams params;
  params.damping = kLambda;
  params.sigma_threshold = kEps;
  params.damping_scope = scope;
  return params;
}

void Configure(KDL::ChainIkSolverVel_wdls* solver) {
  solver->setLambda(kLambda);
  solver->setEps(kEps);
}

// The same DLS as ours with KDL's rule, from Eigen's JacobiSVD on the fixed-size Jacobian.
void JacobiSvdStep(const JointVector& q, const Vector6d& nu,
                   Eigen::JacobiSVD<Jacobian6d, Eigen::NoQRPreconditioner>* svd,
                   JointVector* qdot) {
  svd->compute(Chain().Jacobian(q), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sigma = svd->singularValues();
  const double sigma_min = sigma(5);
  const double lambda_squared =
      sigma_min < kEps ? (1 - (sigma_min / kEps) * (sigma_min / kEps)) * kLambda * kLambda : 0.0;
  Vector6d f;
  for (int i = 0; i < 6; ++i) {
    f(i) = sigma(i) < kEps ? sigma(i) / (sigma(i) * sigma(i) + lambda_squared) : 1 / sigma(i);
  }
  qdot->noalias() = svd->matrixV() * f.cwiseProduct(svd->matrixU().transpose() * nu);
}

// Our KDL-rule step against KDL's on every case; false (and a message) if any differs.
bool VerifyAgainstKdl() {
  ResolvedRateIk ik(Chain(), Params(DampingScope::kBelowThreshold));
  KDL::ChainIkSolverVel_wdls kdl(KdlChain());
  Configure(&kdl);
  Eigen::JacobiSVD<Jacobian6d, Eigen::NoQRPreconditioner> svd;
  KDL::JntArray q_kdl(6), qdot_kdl(6);
  double worst_kdl = 0.0, worst_svd = 0.0;
  int damped = 0;
  for (const Case& c : Cases()) {
    q_kdl.data = c.q;
    KDL::Twist twist;
    for (int i = 0; i < 6; ++i) twist(i) = c.nu(i);
    if (kdl.CartToJnt(q_kdl, twist, qdot_kdl) < 0) {
      std::fprintf(stderr, "KDL's solver failed\n");
      return false;
    }
    JointVector ours, reference;
    damped += ik.JointVelocity(c.q, c.nu, &ours).code == StatusCode::kNearSingular;
    JacobiSvdStep(c.q, c.nu, &svd, &reference);
    worst_kdl = std::max(worst_kdl, (ours - qdot_kdl.data).cwiseAbs().maxCoeff());
    worst_svd = std::max(worst_svd, (reference - qdot_kdl.data).cwiseAbs().maxCoeff());
  }
  std::printf(
      "check: max |q̇_ours − q̇_KDL| = %.2e, max |q̇_JacobiSVD − q̇_KDL| = %.2e rad/s over %d "
      "cases, %d of them damped (λ = %g, ε = %g)\n",
      worst_kdl, worst_svd, kNumCases, damped, kLambda, kEps);
  if (worst_kdl > 1e-9 || worst_svd > 1e-9) {
    std::fprintf(stderr, "the steps disagree by more than 1e-9 rad/s: not timing them\n");
    return false;
  }
  return true;
}

void BM_OursJointVelocity(benchmark::State& state, DampingScope scope) {
  ResolvedRateIk ik(Chain(), Params(scope));
  const auto& cases = Cases();
  JointVector qdot;
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ % kNumCases];
    benchmark::DoNotOptimize(ik.JointVelocity(c.q, c.nu, &qdot));
    benchmark::DoNotOptimize(qdot);
  }
}
BENCHMARK_CAPTURE(BM_OursJointVelocity, kdl_rule, DampingScope::kBelowThreshold);
BENCHMARK_CAPTURE(BM_OursJointVelocity, damp_all, DampingScope::kAllSingularValues);

void BM_OursSolve(benchmark::State& state, DampingScope scope, bool position_only) {
  ResolvedRateIk ik(Chain(), Params(scope));
  const auto& cases = Cases();
  IkProblem problem;
  problem.dt_s = 0.025;
  problem.position_only = position_only;
  JointVector q_goal;
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ % kNumCases];
    problem.q = c.q;
    problem.X_BE_target = c.X_target;
    benchmark::DoNotOptimize(ik.Solve(problem, &q_goal));
    benchmark::DoNotOptimize(q_goal);
  }
}
BENCHMARK_CAPTURE(BM_OursSolve, pose_kdl_rule, DampingScope::kBelowThreshold, false);
BENCHMARK_CAPTURE(BM_OursSolve, pose_damp_all, DampingScope::kAllSingularValues, false);
BENCHMARK_CAPTURE(BM_OursSolve, position_damp_all, DampingScope::kAllSingularValues, true);

void BM_EigenJacobiSvdStep(benchmark::State& state) {
  Eigen::JacobiSVD<Jacobian6d, Eigen::NoQRPreconditioner> svd;
  const auto& cases = Cases();
  JointVector qdot;
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ % kNumCases];
    JacobiSvdStep(c.q, c.nu, &svd, &qdot);
    benchmark::DoNotOptimize(qdot);
  }
}
BENCHMARK(BM_EigenJacobiSvdStep);

void BM_KdlWdlsCartToJnt(benchmark::State& state) {
  KDL::ChainIkSolverVel_wdls kdl(KdlChain());
  Configure(&kdl);
  std::vector<KDL::JntArray> q(kNumCases, KDL::JntArray(6));
  std::vector<KDL::Twist> twist(kNumCases);
  for (int k = 0; k < kNumCases; ++k) {
    q[k].data = Cases()[k].q;
    for (int i = 0; i < 6; ++i) twist[k](i) = Cases()[k].nu(i);
  }
  KDL::JntArray qdot(6);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kNumCases;
    benchmark::DoNotOptimize(kdl.CartToJnt(q[k], twist[k], qdot));
    benchmark::DoNotOptimize(qdot.data);
  }
}
BENCHMARK(BM_KdlWdlsCartToJnt);

}  // namespace
}  // namespace teleop

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!teleop::VerifyAgainstKdl()) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
