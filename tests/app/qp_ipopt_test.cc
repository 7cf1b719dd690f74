// DenseQpSolver against Ipopt (the test-only oracle, tests/support/ipopt_qp.h) on seeded random
// QPs of SEIKO's size (9 variables, 3 equalities, 36 inequalities: core/ik/seiko_ik.h): the
// minimizers agree to 1e-6.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/ik/qp/dense_qp.h"
#include "tests/support/ipopt_qp.h"
#include "tests/support/random_qp.h"

namespace teleop {
namespace {

using testing::IpoptQpResult;
using testing::IpoptQpSolver;
using testing::kSeikoQpEq;
using testing::kSeikoQpIn;
using testing::kSeikoQpN;
using testing::OwnedQp;
using testing::RandomSeikoQp;

// 10,000 problems in 20 shards of 500 (one ctest each, so two cores share them): one Ipopt
// solve takes about 17 ms here (Ipopt 3.11 times every task with getrusage, a slow system call in
// this VM), so a shard takes about 9 s and the whole check about 85 s of the suite's wall time.
// TELEOP_IPOPT_PROBLEMS_PER_SHARD=N solves N per shard instead (the sanitized builds take a few:
// they look for memory and undefined-behaviour errors on the solver's paths, not for the rare
// problem the 10,000 are there to find).
constexpr int kNumShards = 20;
constexpr int kProblemsPerShard = 500;

int ProblemsPerShard() {
  const char* text = std::getenv("TELEOP_IPOPT_PROBLEMS_PER_SHARD");
  if (text == nullptr || *text == '\0') return kProblemsPerShard;
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  if (*end != '\0' || n < 1 || n > 1000000) {
    ADD_FAILURE() << "TELEOP_IPOPT_PROBLEMS_PER_SHARD=" << text << ": expected a count from 1";
    return kProblemsPerShard;
  }
  return static_cast<int>(n);
}

class QpIpoptTest : public ::testing::TestWithParam<int> {};

TEST_P(QpIpoptTest, MinimizersAgreeWithIpoptOnRandomSeikoSizedQps) {
  const int num_problems = ProblemsPerShard();
  DenseQpSolver ours(kSeikoQpN, kSeikoQpEq, kSeikoQpIn);
  IpoptQpSolver ipopt;
  std::mt19937_64 rng(31337 + GetParam());
  Eigen::VectorXd x(kSeikoQpN);
  double worst = 0.0;
  long ipopt_iterations = 0;
  for (int trial = 0; trial < num_problems; ++trial) {
    const OwnedQp qp = RandomSeikoQp(rng);
    const Status status = ours.Solve(qp.problem(), x);
    ASSERT_TRUE(status.ok()) << "trial " << trial << ": " << status.detail
                             << ", Ipopt: " << ipopt.Solve(qp.problem()).status;
    const IpoptQpResult reference = ipopt.Solve(qp.problem());
    // Ipopt's Solve_Succeeded, or Solved_To_Acceptable_Level (1): either way x is compared below
    ASSERT_TRUE(reference.solved || reference.status == 1)
        << "trial " << trial << ": Ipopt status " << reference.status;
    const double error = (x - reference.x).cwiseAbs().maxCoeff();
    // on failure, the KKT residuals tell which of the two is off
    EXPECT_LT(error, 1e-6)
        << "trial " << trial << ", KKT residual: Ipopt "
        << QpKktResiduals(qp.problem(), reference.x, reference.mu, reference.lambda).Max()
        << ", ours "
        << QpKktResiduals(qp.problem(), x, ours.equality_multipliers(),
                          ours.inequality_multipliers())
               .Max();
    worst = std::max(worst, error);
    ipopt_iterations += reference.iterations;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_x_difference", text);
  std::snprintf(text, sizeof text, "%.1f", static_cast<double>(ipopt_iterations) / num_problems);
  RecordProperty("mean_ipopt_iterations", text);
}

INSTANTIATE_TEST_SUITE_P(TenThousandSeededProblems, QpIpoptTest, ::testing::Range(0, kNumShards));

}  // namespace
}  // namespace teleop
