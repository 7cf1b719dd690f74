// One SEIKO step (statics and their derivatives, QP build, Goldfarb–Idnani solve) on the ViperX
// chain from the shipped URDF: in free space following a moving target, and in contact holding a
// point while the normal force follows a slow ramp; then the QP of one contact step solved alone
// by our solver and by Ipopt.
#include <benchmark/benchmark.h>

#include <cmath>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/ik/qp/dense_qp.h"
#include "core/ik/seiko_ik.h"
#include "tests/support/ipopt_qp.h"

namespace teleop {
namespace {

const JointVector kStart = (JointVector() << 0, 0.137814, -0.174219, 0, 1.607202, 0).finished();

void BM_SeikoStep(benchmark::State& state) {
  const SerialChain chain = app::LoadUrdfChain(app::DefaultUrdfPath());
  SeikoParams params;
  params.posture_rad = kStart;
  SeikoIk seiko(chain, params);
  seiko.Reset(kStart);
  const Eigen::Isometry3d X0 = chain.Forward(kStart);
  SeikoContact contact;
  contact.enabled = state.range(0) != 0;
  contact.p_BC_target = X0.translation();
  SeikoOutput out;
  long k = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(k++);
    Eigen::Isometry3d target = X0;
    if (!contact.enabled) target.translation().x() += 0.05 * std::sin(1.2 * t);
    contact.target_normal_force_n = 2.5 * (1.0 - std::cos(0.5 * t));
    benchmark::DoNotOptimize(seiko.Step(target, contact, &out));
  }
}
BENCHMARK(BM_SeikoStep)->Arg(0)->Arg(1)->ArgName("contact");

// The QP of one SEIKO contact step (2 s into the ramp), copied out once
struct CapturedQp {
  Eigen::MatrixXd H, A_eq, A_in;
  Eigen::VectorXd c, b_eq, b_in;
  QpProblem problem() const { return {H, c, A_eq, b_eq, A_in, b_in}; }
};

CapturedQp CaptureContactQp() {
  const SerialChain chain = app::LoadUrdfChain(app::DefaultUrdfPath());
  SeikoParams params;
  params.posture_rad = kStart;
  SeikoIk seiko(chain, params);
  seiko.Reset(kStart);
  SeikoContact contact;
  contact.enabled = true;
  contact.p_BC_target = chain.Forward(kStart).translation();
  SeikoOutput out;
  for (int k = 0; k < 2000; ++k) {
    contact.target_normal_force_n = 2.5 * (1.0 - std::cos(0.5e-3 * k));
    seiko.Step(chain.Forward(kStart), contact, &out);
  }
  const QpProblem p = seiko.last_problem();
  return {p.H, p.A_eq, p.A_in, p.c, p.b_eq, p.b_in};
}

// the same QP by our Goldfarb–Idnani solver alone, and by Ipopt (the test oracle)
void BM_SeikoQpDenseQp(benchmark::State& state) {
  const CapturedQp qp = CaptureContactQp();
  DenseQpSolver solver(9, 3, 36);
  Eigen::VectorXd x(9);
  for (auto _ : state) benchmark::DoNotOptimize(solver.Solve(qp.problem(), x));
}
BENCHMARK(BM_SeikoQpDenseQp);

void BM_SeikoQpIpopt(benchmark::State& state) {
  const CapturedQp qp = CaptureContactQp();
  testing::IpoptQpSolver ipopt;
  for (auto _ : state) {
    const testing::IpoptQpResult r = ipopt.Solve(qp.problem());
    if (!r.solved) state.SkipWithError("Ipopt did not solve the SEIKO QP");
    benchmark::DoNotOptimize(r.x);
  }
}
BENCHMARK(BM_SeikoQpIpopt)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
