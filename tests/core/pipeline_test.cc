#include "core/pipeline.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/allocation_counter.h"
#include "tests/support/vx300s_reference.h"

namespace teleop {
namespace {

const JointVector kStart = (JointVector() << 0, -0.543559, 0.935556, 0, -0.391997, 0).finished();

RobotState StateAt(const SerialChain& chain, double t_s, const JointVector& q) {
  RobotState s;
  s.t_s = t_s;
  s.q = q;
  s.X_BE = chain.Forward(q);
  s.valid = true;
  return s;
}

StylusSample SampleAt(double t_s, const Eigen::Vector3d& p_DS) {
  StylusSample s;
  s.t_s = t_s;
  s.p_DS = p_DS;
  s.valid = true;
  return s;
}

class PipelineTest : public ::testing::Test {
 protected:
  PipelineTest() : chain_(testing::Vx300sReferenceChain()) {
    config_.servo_damping_n_m_s_per_rad = JointVector::Constant(3.0);
  }
  SerialChain chain_;
  PipelineConfig config_;
};

TEST_F(PipelineTest, AnArmThatFollowsItsServoModelFeelsNothing) {
  // the arm is exactly where the expected reference says: zero error, zero force
  TeleopPipeline pipeline(config_, chain_);
  pipeline.Reset(0.0, StateAt(chain_, 0.0, kStart));
  PipelineOutput out;
  RobotState robot = StateAt(chain_, 0.0, kStart);
  double max_force = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = 1e-3 * k;
    pipeline.Step(t, SampleAt(t, {0.02 * std::sin(t), 0.01 * t, 0}), robot, &out);
    robot = StateAt(chain_, t, out.q_expected);
    max_force = std::max(max_force, out.f_D.norm());
  }
  EXPECT_LT(max_force, 1e-9);
  // and the target moved: the arm went with it
  EXPECT_GT((out.X_BE_target.translation() - chain_.Forward(kStart).translation()).norm(), 0.03);
}

TEST_F(PipelineTest, ABlockedArmPushesTheStylusBack) {
  TeleopPipeline pipeline(config_, chain_);
  const RobotState blocked = StateAt(chain_, 0.0, kStart);
  pipeline.Reset(0.0, blocked);
  PipelineOutput out;
  // the operator pushes forward: device −Z is robot +X
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    pipeline.Step(t, SampleAt(t, {0, 0, -0.01 * t}), blocked, &out);
  }
  EXPECT_GT(out.f_D.z(), 1.0);  // toward the operator
  EXPECT_LE(out.f_D.norm(), config_.coupling.max_force_n);
  EXPECT_GT(out.f_D_raw.z(), 1.0);  // the raw law agrees here
}

TEST_F(PipelineTest, StaleInputHoldsTheArmAndZeroesTheForce) {
  TeleopPipeline pipeline(config_, chain_);
  const RobotState blocked = StateAt(chain_, 0.0, kStart);
  pipeline.Reset(0.0, blocked);
  PipelineOutput out;
  for (int k = 0; k < 1000; ++k) {
    pipeline.Step(1e-3 * k, SampleAt(1e-3 * k, {0, 0, -0.01 * k * 1e-3}), blocked, &out);
  }
  // the stylus stops answering: its last sample grows old (stale after 50 ms)
  const StylusSample last = SampleAt(0.999, {0, 0, -0.00999});
  for (int k = 1000; k < 1050; ++k) pipeline.Step(1e-3 * k, last, blocked, &out);
  EXPECT_TRUE(out.fresh);
  for (int k = 1050; k < 1100; ++k) pipeline.Step(1e-3 * k, last, blocked, &out);
  const JointVector q_ik = out.q_ik;
  for (int k = 1100; k < 1500; ++k) pipeline.Step(1e-3 * k, last, blocked, &out);
  EXPECT_FALSE(out.fresh);
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.q_ik, q_ik);  // the IK stopped: the arm holds
  EXPECT_EQ(out.coupling_status.code, StatusCode::kStaleInput);
  // an invalid robot state is stale too
  RobotState lost = blocked;
  lost.valid = false;
  pipeline.Step(1.5, SampleAt(1.5, {0, 0, -0.015}), lost, &out);
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
}

// heap allocations over 1,000 ticks of a moving target, touching something from halfway on
std::size_t AllocationsOverOneSecond(const PipelineConfig& config, const SerialChain& chain) {
  TeleopPipeline pipeline(config, chain);
  RobotState robot = StateAt(chain, 0.0, kStart);
  pipeline.Reset(0.0, robot);
  PipelineOutput out;
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const double t = 1e-3 * k;
    pipeline.Step(t, SampleAt(t, {0.01 * std::sin(3 * t), 0, 0}), robot, &out);
    robot = StateAt(chain, t, out.q_expected);
    robot.in_contact = k > 500;
    robot.f_contact_B = robot.in_contact ? Eigen::Vector3d(0, 0, 2) : Eigen::Vector3d::Zero();
  }
  return counter.count();
}

TEST_F(PipelineTest, StepDoesNotAllocate) {
  EXPECT_EQ(AllocationsOverOneSecond(config_, chain_), 0u);
}

// 1,000 seeded ticks with faults of every kind: nothing non-finite or out of limits leaves
void CheckPropertyNothingNonFiniteOrOutOfLimitsEverLeaves(const PipelineConfig& config,
                                                          const SerialChain& chain_,
                                                          const JointVector& kStart) {
  const PipelineConfig& config_ = config;
  TeleopPipeline pipeline(config_, chain_);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 19);
  RobotState robot = StateAt(chain_, 0.0, kStart);
  pipeline.Reset(0.0, robot);
  PipelineOutput out;
  for (int k = 0; k < 1000; ++k) {
    const double t = 1e-3 * k;
    StylusSample s = SampleAt(t, {0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)});
    s.clutch = pick(rng) == 0;
    const int fault = pick(rng);
    if (fault == 1) s.p_DS[k % 3] = NAN;
    if (fault == 2) s.p_DS[k % 3] = INFINITY;
    if (fault == 3) s.t_s = NAN;
    if (fault == 4) s.valid = false;
    if (fault == 5) s.p_DS *= 1e6;  // far out of the workspace
    robot = StateAt(chain_, t, out.q_expected.allFinite() && k > 0 ? out.q_expected : kStart);
    if (fault == 6) robot.q[k % 6] = NAN;
    if (fault == 7) robot.X_BE.translation().x() = INFINITY;
    if (fault == 8 || fault == 9) {  // touching, sometimes with a broken force reading
      robot.in_contact = true;
      robot.f_contact_B = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 2.0 + u(rng));
      if (fault == 9) robot.f_contact_B[k % 3] = NAN;
    }
    pipeline.Step(t, s, robot, &out);
    ASSERT_TRUE(out.f_D.allFinite());
    ASSERT_LE(out.f_D.norm(), config_.coupling.max_force_n + 1e-12);
    ASSERT_TRUE(out.command.q_goal.allFinite());
    ASSERT_TRUE(chain_.WithinLimits(out.command.q_goal)) << out.command.q_goal.transpose();
    ASSERT_TRUE(out.q_ik.allFinite());
    ASSERT_TRUE(out.X_BE_target.matrix().allFinite());
  }
}

TEST_F(PipelineTest, PropertyNothingNonFiniteOrOutOfLimitsEverLeaves) {
  config_.passivity_enabled = true;
  CheckPropertyNothingNonFiniteOrOutOfLimitsEverLeaves(config_, chain_, kStart);
}

TEST_F(PipelineTest, PropertyNothingNonFiniteOrOutOfLimitsEverLeavesWithSeiko) {
  config_.passivity_enabled = true;
  config_.ik_solver = IkSolverKind::kSeiko;
  CheckPropertyNothingNonFiniteOrOutOfLimitsEverLeaves(config_, chain_, kStart);
}

TEST_F(PipelineTest, SeikoStepDoesNotAllocate) {
  config_.ik_solver = IkSolverKind::kSeiko;
  EXPECT_EQ(AllocationsOverOneSecond(config_, chain_), 0u);
}

TEST_F(PipelineTest, SeikoGoalIsTheEquilibriumFeedForwardAndAPushBecomesAForce) {
  config_.ik_solver = IkSolverKind::kSeiko;
  config_.command.command_hz = 1000;  // every tick issues, so the command is this tick's goal
  config_.command.profile.moving_time_s = 0;
  config_.command.profile.accel_time_s = 0;
  TeleopPipeline pipeline(config_, chain_);
  RobotState robot = StateAt(chain_, 0.0, kStart);
  pipeline.Reset(0.0, robot);
  PipelineOutput out;
  // free: θ_cmd = q_d + K⁻¹·τ_d with τ_d = g(q_d)
  pipeline.Step(0.001, SampleAt(0.001, {0, 0, 0}), robot, &out);
  ASSERT_TRUE(out.ik_status.ok()) << out.ik_status.detail;
  const JointVector K = config_.servo_stiffness_n_m_per_rad;
  EXPECT_LT((out.q_goal - (out.seiko.q_d + (out.seiko.tau_d.array() / K.array()).matrix()))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_FALSE(out.seiko_contact.enabled);
  // the arm touches a surface below it; the operator pushes 2 cm down
  robot.in_contact = true;
  robot.f_contact_B = Eigen::Vector3d(0, 0, 1.0);
  double t = 0.001;
  for (int k = 0; k < 1500; ++k) {
    t += 0.001;
    const Eigen::Vector3d down_B(0, 0, -0.02 * std::min(1.0, k / 500.0));
    const Eigen::Vector3d p_D = config_.mapping.R_BD.transpose() * down_B / config_.mapping.scale;
    pipeline.Step(t, SampleAt(t, p_D), robot, &out);
    ASSERT_TRUE(out.ik_status.ok()) << out.ik_status.detail;
  }
  ASSERT_TRUE(out.seiko_contact.enabled);
  EXPECT_NEAR(out.seiko_contact.R_BC.col(2).z(), 1.0, 1e-12);  // the measured normal
  // target = k_push·(depth − δ), and with the measured force stuck at 1 N the force loop adds
  const SeikoContactSwitchParams& c = config_.seiko_contact;
  EXPECT_NEAR(out.seiko_target_n,
              c.push_stiffness_n_per_m * (out.seiko_depth_m - c.push_deadband_m), 1e-9);
  EXPECT_GT(out.seiko_depth_m, 0.015);
  EXPECT_GT(out.seiko.lambda_C.z(), out.seiko_target_n);
  // the goal carries the push: θ_cmd − q_d = K⁻¹·τ_d with τ_d = g − J_pᵀ·R_c·λ
  EXPECT_LT((out.q_goal - (out.seiko.q_d + (out.seiko.tau_d.array() / K.array()).matrix()))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_LT(out.seiko.equilibrium_residual_n_m, 1e-6);
}

TEST_F(PipelineTest, ValidateNamesTheStage) {
  PipelineConfig bad = config_;
  bad.filter.axis.min_cutoff_hz = 0;
  EXPECT_EQ(bad.Validate().rfind("filter:", 0), 0u);
  bad = config_;
  bad.servo_stiffness_n_m_per_rad[2] = 0;
  EXPECT_NE(bad.Validate().find("stiffness"), std::string::npos);
  EXPECT_THROW(TeleopPipeline(bad, chain_), std::invalid_argument);
}

TEST_F(PipelineTest, TheIkStageIsChosenOnceAndDeclaresItsLogColumns) {
  TeleopPipeline rrmc(config_, chain_);
  EXPECT_NE(dynamic_cast<const ResolvedRatePipelineIk*>(&rrmc.ik()), nullptr);
  EXPECT_TRUE(rrmc.ik().LogColumns(chain_).empty());
  PipelineConfig seiko_config = config_;
  seiko_config.ik_solver = IkSolverKind::kSeiko;
  TeleopPipeline seiko(seiko_config, chain_);
  ASSERT_NE(dynamic_cast<const SeikoPipelineIk*>(&seiko.ik()), nullptr);
  const std::vector<std::string> columns = seiko.ik().LogColumns(chain_);
  ASSERT_EQ(columns.size(), 21u);
  EXPECT_EQ(columns.front(), "seiko/q/" + chain_.joint(0).name);
  // one SEIKO tick fills exactly its columns: q_d first, the residual last
  seiko.Reset(0.0, StateAt(chain_, 0.0, kStart));
  PipelineOutput out;
  seiko.Step(1e-3, SampleAt(1e-3, Eigen::Vector3d::Zero()), StateAt(chain_, 1e-3, kStart), &out);
  std::vector<double> row(columns.size() + 1, -7.0);
  EXPECT_EQ(seiko.ik().FillLog(out, row.data()), row.data() + columns.size());
  EXPECT_EQ(row[0], out.seiko.q_d[0]);
  EXPECT_EQ(row[columns.size() - 1], out.seiko.equilibrium_residual_n_m);
  EXPECT_EQ(row.back(), -7.0);
}

TEST_F(PipelineTest, TheGoalIsTheIkStatePlusTheStagesFeedForward) {
  // the goal is q + K⁻¹·FeedForwardTorque(q) (the reference chain is massless: SEIKO's τ_d
  // would be zero too, so the check is on the resolved-rate stage)
  config_.servo_stiffness_n_m_per_rad = JointVector::Constant(50.0);
  TeleopPipeline pipeline(config_, chain_);
  pipeline.Reset(0.0, StateAt(chain_, 0.0, kStart));
  PipelineOutput out;
  pipeline.Step(1e-3, SampleAt(1e-3, Eigen::Vector3d::Zero()), StateAt(chain_, 1e-3, kStart),
                &out);
  const JointVector expected = out.q_ik + pipeline.ik().FeedForwardTorque(out.q_ik) / 50.0;
  EXPECT_TRUE(out.q_goal.isApprox(expected, 1e-12));
}

}  // namespace
}  // namespace teleop
