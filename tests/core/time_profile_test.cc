#include "core/command/time_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

constexpr double kTol = 1e-12;

JointVector Joint0(double value) {
  JointVector q = JointVector::Zero();
  q[0] = value;
  return q;
}

struct Sample {
  JointVector q, qdot;
};

Sample At(const TimeProfile& profile, double t_s) {
  Sample s;
  profile.Evaluate(t_s, &s.q, &s.qdot);
  return s;
}

// the defaults of Interbotix's set_trajectory_time (interbotix_xs_modules arm.py), 2.0 s / 0.3 s
TimeProfile InterbotixDefaultProfile() { return TimeProfile(TimeProfileParams{2.0, 0.3}); }

TEST(TimeProfileTest, IsolatedMoveFollowsTheDatasheetTrapezoid) {
  // ROBOTIS e-Manual, Profile Velocity (112), time-based: Δθ = 1 rad with 2.0 s / 0.3 s → peak
  // 1/(2.0 − 0.3) = 0.588 rad/s, acceleration 1/(0.3·1.7) = 1.96 rad/s²
  const double peak = 1.0 / 1.7;           // 0.588235294117647…
  const double accel = 1.0 / (0.3 * 1.7);  // 1.960784313725490…
  EXPECT_NEAR(peak, 0.5882352941176471, 1e-15);
  EXPECT_NEAR(accel, 1.9607843137254901, 1e-15);

  TimeProfile profile = InterbotixDefaultProfile();
  const double t0 = 10.0;
  ASSERT_TRUE(profile.Reset(t0, JointVector::Zero()).ok());
  ASSERT_TRUE(profile.SetGoal(t0, Joint0(1.0)).ok());
  EXPECT_DOUBLE_EQ(profile.arrival_time_s(), t0 + 2.0);

  // start at rest
  EXPECT_NEAR(At(profile, t0).q[0], 0.0, kTol);
  EXPECT_NEAR(At(profile, t0).qdot[0], 0.0, kTol);
  // half way through the acceleration: v = a·0.15, q = a·0.15²/2
  EXPECT_NEAR(At(profile, t0 + 0.15).qdot[0], accel * 0.15, kTol);
  EXPECT_NEAR(At(profile, t0 + 0.15).q[0], accel * 0.15 * 0.15 / 2, kTol);
  // end of the acceleration, t1: q = a·t1²/2 = 0.15/1.7
  EXPECT_NEAR(At(profile, t0 + 0.3).q[0], 0.15 / 1.7, kTol);
  EXPECT_NEAR(At(profile, t0 + 0.3).qdot[0], peak, kTol);
  // mid-move: half the distance at peak speed
  EXPECT_NEAR(At(profile, t0 + 1.0).q[0], 0.5, kTol);
  EXPECT_NEAR(At(profile, t0 + 1.0).qdot[0], peak, kTol);
  // start of the deceleration, t3 − t1: q = 1 − 0.15/1.7
  EXPECT_NEAR(At(profile, t0 + 1.7).q[0], 1.55 / 1.7, kTol);
  EXPECT_NEAR(At(profile, t0 + 1.7).qdot[0], peak, kTol);
  // half way through the deceleration
  EXPECT_NEAR(At(profile, t0 + 1.85).qdot[0], accel * 0.15, kTol);
  EXPECT_NEAR(At(profile, t0 + 1.85).q[0], 1.0 - accel * 0.15 * 0.15 / 2, kTol);
  // arrival exactly at moving_time, then hold
  EXPECT_EQ(At(profile, t0 + 2.0).q[0], 1.0);
  EXPECT_EQ(At(profile, t0 + 2.0).qdot[0], 0.0);
  EXPECT_EQ(At(profile, t0 + 5.0).q[0], 1.0);
  EXPECT_EQ(At(profile, t0 + 5.0).qdot[0], 0.0);
  EXPECT_LT(At(profile, t0 + 1.999).q[0], 1.0);
  EXPECT_GT(At(profile, t0 + 1.999).qdot[0], 0.0);
  // the other joints never move
  EXPECT_TRUE(At(profile, t0 + 1.0).q.tail<5>().isZero(0.0));
}

TEST(TimeProfileTest, VelocityIsContinuousAndIsTheDerivativeOfPosition) {
  TimeProfile profile = InterbotixDefaultProfile();
  profile.Reset(0.0, JointVector::Zero());
  profile.SetGoal(0.0, Joint0(1.0));
  const double accel = 1.0 / (0.3 * 1.7);
  const double dt = 1e-4, h = 1e-6;
  Sample previous = At(profile, 0.0);
  double peak = 0.0;
  for (int k = 1; k <= 25000; ++k) {
    const double t = k * dt;
    const Sample s = At(profile, t);
    // |Δv| over dt never exceeds a·dt: no jumps anywhere, including t1, t3 − t1 and t3
    ASSERT_LE(std::abs(s.qdot[0] - previous.qdot[0]), accel * dt * (1 + 1e-9)) << "t = " << t;
    ASSERT_LE(std::abs(s.q[0] - previous.q[0]), 1.0 / 1.7 * dt * (1 + 1e-9)) << "t = " << t;
    const double dq = (At(profile, t + h).q[0] - At(profile, t - h).q[0]) / (2 * h);
    ASSERT_NEAR(dq, s.qdot[0], 1e-6) << "t = " << t;
    peak = std::max(peak, s.qdot[0]);
    previous = s;
  }
  EXPECT_NEAR(peak, 1.0 / 1.7, kTol);
}

TEST(TimeProfileTest, AllJointsStartAndArriveTogether) {
  TimeProfile profile = InterbotixDefaultProfile();
  JointVector q_start, delta;
  q_start << 0.1, -0.2, 0.3, 0.0, 1.0, -1.0;
  delta << 1.0, -0.5, 2.0, 0.0, 0.25, -3.0;
  profile.Reset(1.0, q_start);
  profile.SetGoal(1.0, q_start + delta);
  for (const double tau : {0.1, 0.3, 0.9, 1.7, 1.95}) {
    // every joint covers the same fraction of its travel: the fraction of joint 0
    const Sample s = At(profile, 1.0 + tau);
    const double fraction = (s.q[0] - q_start[0]) / delta[0];
    for (int i = 0; i < kNumArmJoints; ++i) {
      EXPECT_NEAR(s.q[i] - q_start[i], fraction * delta[i], kTol) << "joint " << i << " τ " << tau;
      EXPECT_NEAR(s.qdot[i], delta[i] / delta[0] * s.qdot[0], kTol) << "joint " << i;
    }
  }
  EXPECT_EQ(At(profile, 3.0).q, q_start + delta);
  EXPECT_TRUE(At(profile, 3.0).qdot.isZero(0.0));
  // just before t3 no moving joint is there yet
  const Sample before = At(profile, 2.999);
  for (int i = 0; i < kNumArmJoints; ++i) {
    if (delta[i] != 0.0) {
      EXPECT_NE(before.q[i], q_start[i] + delta[i]) << "joint " << i;
    }
  }
}

TEST(TimeProfileTest, MovingTimeZeroStepsToTheGoal) {
  // ROBOTIS e-Manual, Profile Velocity (112): Profile Velocity 0 → no profile
  TimeProfile profile(TimeProfileParams{0.0, 0.3});
  EXPECT_EQ(profile.accel_time_s(), 0.0);
  profile.Reset(1.0, JointVector::Zero());
  profile.SetGoal(1.0, Joint0(1.0));
  EXPECT_EQ(At(profile, 1.0).q, Joint0(1.0));
  EXPECT_TRUE(At(profile, 1.0).qdot.isZero(0.0));
  EXPECT_EQ(At(profile, 1.5).q, Joint0(1.0));
}

TEST(TimeProfileTest, AccelTimeZeroIsARectangularVelocityProfile) {
  // ROBOTIS e-Manual, Profile Acceleration (108): Profile Acceleration 0 → rectangle: speed Δθ/t3
  // throughout
  TimeProfile profile(TimeProfileParams{2.0, 0.0});
  profile.Reset(0.0, JointVector::Zero());
  profile.SetGoal(0.0, Joint0(1.0));
  for (const double t : {0.0, 0.01, 0.5, 1.0, 1.99}) {
    EXPECT_NEAR(At(profile, t).qdot[0], 0.5, kTol) << "t = " << t;
    EXPECT_NEAR(At(profile, t).q[0], 0.5 * t, kTol) << "t = " << t;
  }
  EXPECT_EQ(At(profile, 2.0).q[0], 1.0);
  EXPECT_EQ(At(profile, 2.0).qdot[0], 0.0);
}

TEST(TimeProfileTest, AccelTimeAboveHalfTheMoveIsClampedToATriangle) {
  // ROBOTIS e-Manual, Profile Acceleration (108): t1 is clamped to ≤ 50 % of t3; clamping is not a
  // configuration error
  const TimeProfileParams params{2.0, 1.5};
  EXPECT_EQ(params.Validate(), "");
  TimeProfile profile(params);
  EXPECT_EQ(profile.accel_time_s(), 1.0);
  EXPECT_EQ(profile.params().accel_time_s, 1.5);
  profile.Reset(0.0, JointVector::Zero());
  profile.SetGoal(0.0, Joint0(1.0));
  // triangle: peak Δθ/(t3 − t1) = 1 rad/s at t = 1 s, acceleration 1/(1·1) = 1 rad/s²
  EXPECT_NEAR(At(profile, 0.5).q[0], 0.125, kTol);
  EXPECT_NEAR(At(profile, 1.0).q[0], 0.5, kTol);
  EXPECT_NEAR(At(profile, 1.0).qdot[0], 1.0, kTol);
  EXPECT_NEAR(At(profile, 1.5).q[0], 0.875, kTol);
  EXPECT_NEAR(At(profile, 1.5).qdot[0], 0.5, kTol);
  EXPECT_EQ(At(profile, 2.0).q[0], 1.0);
}

TEST(TimeProfileTest, ReplanMidMoveKeepsPositionAndVelocityContinuous) {
  TimeProfile profile = InterbotixDefaultProfile();
  profile.Reset(0.0, JointVector::Zero());
  profile.SetGoal(0.0, Joint0(1.0));
  // at 0.8 s the first move cruises: q0 = (0.15 + 0.5)/1.7, v0 = 1/1.7
  const double t_replan = 0.8;
  const Sample before = At(profile, t_replan);
  EXPECT_NEAR(before.q[0], 0.65 / 1.7, kTol);
  EXPECT_NEAR(before.qdot[0], 1.0 / 1.7, kTol);

  ASSERT_TRUE(profile.SetGoal(t_replan, Joint0(-0.5)).ok());
  const Sample after = At(profile, t_replan);
  EXPECT_NEAR(after.q[0], before.q[0], kTol);
  EXPECT_NEAR(after.qdot[0], before.qdot[0], kTol);
  EXPECT_EQ(profile.goal_time_s(), t_replan);

  // v_c = (D − v0·t1/2)/(T − t1) with D = −0.5 − 0.65/1.7
  const double v0 = 1.0 / 1.7;
  const double D = -0.5 - 0.65 / 1.7;
  const double v_cruise = (D - v0 * 0.15) / 1.7;
  EXPECT_NEAR(v_cruise, -0.5709342560553633, 1e-15);
  // accelerating linearly from v0 to v_c over t1, then cruising
  EXPECT_NEAR(At(profile, t_replan + 0.15).qdot[0], (v0 + v_cruise) / 2, kTol);
  EXPECT_NEAR(At(profile, t_replan + 0.3).qdot[0], v_cruise, kTol);
  EXPECT_NEAR(At(profile, t_replan + 1.0).qdot[0], v_cruise, kTol);
  EXPECT_NEAR(At(profile, t_replan + 0.3).q[0], before.q[0] + (v0 + v_cruise) * 0.15, kTol);

  // continuous across the re-plan on a fine grid, and arrival T after the re-plan
  Sample previous = At(profile, t_replan);
  const double dv_max = (v0 - v_cruise) / 0.3 * 1e-4 * (1 + 1e-9);
  for (int k = 1; k < 20000; ++k) {
    const Sample s = At(profile, t_replan + k * 1e-4);
    ASSERT_LE(std::abs(s.qdot[0] - previous.qdot[0]), dv_max) << "k = " << k;
    previous = s;
  }
  EXPECT_DOUBLE_EQ(profile.arrival_time_s(), t_replan + 2.0);
  EXPECT_EQ(At(profile, t_replan + 2.0).q[0], -0.5);
  EXPECT_EQ(At(profile, t_replan + 2.0).qdot[0], 0.0);
  EXPECT_LT(std::abs(At(profile, t_replan + 1.999).q[0] + 0.5), 1e-5);
}

TEST(TimeProfileTest, RandomReplansStayContinuousAndArriveOnTime) {
  // 1,000 seeded re-plans at random instants of a running move, 0.15 s / 0.0375 s
  TimeProfile profile(TimeProfileParams{0.15, 0.0375});
  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> goal(-2.0, 2.0), gap(0.0, 0.2);
  profile.Reset(0.0, JointVector::Zero());
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) {
    t += gap(rng);
    JointVector q_goal;
    for (int i = 0; i < kNumArmJoints; ++i) q_goal[i] = goal(rng);
    const Sample before = At(profile, t);
    ASSERT_TRUE(profile.SetGoal(t, q_goal).ok());
    const Sample after = At(profile, t);
    ASSERT_LT((after.q - before.q).cwiseAbs().maxCoeff(), 1e-12) << "k = " << k;
    ASSERT_LT((after.qdot - before.qdot).cwiseAbs().maxCoeff(), 1e-9) << "k = " << k;
    // no jump where the phases meet, at t1 and T − t1
    for (const double t_phase : {t + 0.0375, t + 0.1125}) {
      const Sample left = At(profile, t_phase - 1e-9), right = At(profile, t_phase + 1e-9);
      ASSERT_LT((right.q - left.q).cwiseAbs().maxCoeff(), 1e-6) << "k = " << k;
      ASSERT_LT((right.qdot - left.qdot).cwiseAbs().maxCoeff(), 1e-5) << "k = " << k;
    }
    const Sample arrived = At(profile, t + 0.15);
    ASSERT_EQ(arrived.q, q_goal);
    ASSERT_TRUE(arrived.qdot.isZero(0.0));
  }
}

TEST(TimeProfileTest, RejectsNonFiniteGoalsAndKeepsTheProfile) {
  TimeProfile profile = InterbotixDefaultProfile();
  profile.Reset(0.0, JointVector::Zero());
  profile.SetGoal(0.0, Joint0(1.0));
  const Sample before = At(profile, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(profile.SetGoal(0.4, Joint0(nan)).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(profile.SetGoal(0.4, Joint0(-inf)).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(profile.SetGoal(nan, Joint0(0.2)).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(profile.Reset(inf, JointVector::Zero()).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(profile.Reset(0.0, Joint0(nan)).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(profile.goal(), Joint0(1.0));
  EXPECT_EQ(profile.goal_time_s(), 0.0);
  EXPECT_EQ(At(profile, 0.5).q, before.q);
  EXPECT_EQ(At(profile, 0.5).qdot, before.qdot);
}

TEST(TimeProfileTest, TimesBeforeTheGoalGiveTheStartState) {
  TimeProfile profile = InterbotixDefaultProfile();
  profile.Reset(0.0, JointVector::Zero());
  profile.SetGoal(1.0, Joint0(1.0));
  EXPECT_TRUE(At(profile, 0.5).q.isZero(0.0));
  EXPECT_TRUE(At(profile, std::nan("")).q.allFinite());
  // a goal stamped earlier than the last one starts at the last goal time
  profile.SetGoal(0.5, Joint0(2.0));
  EXPECT_EQ(profile.goal_time_s(), 1.0);
  EXPECT_EQ(At(profile, 3.0).q, Joint0(2.0));
}

TEST(TimeProfileTest, ValidateNamesTheBadField) {
  EXPECT_EQ(TimeProfileParams{}.Validate(), "");
  EXPECT_EQ((TimeProfileParams{0.0, 0.0}.Validate()), "");
  EXPECT_EQ((TimeProfileParams{32.737, 32.737}.Validate()), "");
  EXPECT_NE((TimeProfileParams{-0.1, 0.0}.Validate()).find("moving_time_s"), std::string::npos);
  EXPECT_NE((TimeProfileParams{32.738, 0.0}.Validate()).find("moving_time_s"), std::string::npos);
  EXPECT_NE((TimeProfileParams{std::nan(""), 0.0}.Validate()).find("moving_time_s"),
            std::string::npos);
  EXPECT_NE((TimeProfileParams{0.15, -0.01}.Validate()).find("accel_time_s"), std::string::npos);
  EXPECT_NE((TimeProfileParams{0.15, std::numeric_limits<double>::infinity()}.Validate())
                .find("accel_time_s"),
            std::string::npos);
  EXPECT_THROW(TimeProfile(TimeProfileParams{-1.0, 0.0}), std::invalid_argument);
}

TEST(TimeProfileTest, SetGoalAndEvaluateDoNotAllocate) {
  TimeProfile profile;
  profile.Reset(0.0, JointVector::Zero());
  JointVector q, qdot;
  testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    profile.SetGoal(k * 0.025, Joint0(std::sin(k * 0.1)));
    profile.Evaluate(k * 0.025 + 0.01, &q, &qdot);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace teleop
