#include "core/command/command_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// haptic tick k at 1 kHz
double TickTime(int k) { return k / 1000.0; }

JointVector Joint0(double value) {
  JointVector q = JointVector::Zero();
  q[0] = value;
  return q;
}

// ViperX 300s URDF joint limits (models/vx300s/vx300s.urdf)
CommandStreamParams Vx300sParams() {
  CommandStreamParams params;
  params.lower_rad << -3.141583, -1.850049, -1.762783, -3.141583, -1.867502, -3.141583;
  params.upper_rad << 3.141583, 1.256637, 1.605703, 3.141583, 2.234021, 3.141583;
  return params;
}

bool WithinLimits(const CommandStreamParams& params, const JointVector& q) {
  return (q.array() >= params.lower_rad.array()).all() &&
         (q.array() <= params.upper_rad.array()).all();
}

TEST(CommandStreamTest, IssuesFortyCommandsPerSecondFromOneKilohertzTicks) {
  CommandStream stream;
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  int issued = 0;
  for (int k = 0; k < 1000; ++k) {
    stream.Update(TickTime(k), Joint0(0.1 * std::sin(TickTime(k))), true, &out);
    if (out.issued) {
      ++issued;
      // on the 25 ms grid: ticks 0, 25, 50, …
      EXPECT_EQ(k % 25, 0) << "k = " << k;
      EXPECT_EQ(out.t_s, TickTime(k));
    }
  }
  EXPECT_EQ(issued, 40);
  EXPECT_DOUBLE_EQ(stream.period_s(), 0.025);
}

TEST(CommandStreamTest, KeepsTheRateWithAnOffsetGridAndSlowerTicks) {
  CommandStream stream;
  JointCommand out;
  // grid starting at 3.0005 s, 1 kHz ticks built by addition
  stream.Reset(3.0005, JointVector::Zero());
  int issued = 0;
  for (int k = 0; k < 1000; ++k) {
    stream.Update(3.0005 + k * 0.001, JointVector::Zero(), true, &out);
    issued += out.issued ? 1 : 0;
  }
  EXPECT_EQ(issued, 40);
  // 100 Hz ticks: each 25 ms tick is issued at the first update at or after it, no drift
  stream.Reset(0.0, JointVector::Zero());
  issued = 0;
  for (int k = 0; k < 100; ++k) {
    stream.Update(k * 0.01, JointVector::Zero(), true, &out);
    issued += out.issued ? 1 : 0;
  }
  EXPECT_EQ(issued, 40);
}

TEST(CommandStreamTest, SkipsMissedTicksInsteadOfBursting) {
  CommandStream stream;
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  stream.Update(0.0, Joint0(0.1), true, &out);
  EXPECT_TRUE(out.issued);
  stream.Update(0.1001, Joint0(0.2), true, &out);  // four ticks late: one command
  EXPECT_TRUE(out.issued);
  stream.Update(0.1002, Joint0(0.2), true, &out);
  EXPECT_FALSE(out.issued);
  stream.Update(0.124, Joint0(0.2), true, &out);
  EXPECT_FALSE(out.issued);
  stream.Update(0.125, Joint0(0.2), true, &out);
  EXPECT_TRUE(out.issued);
}

TEST(CommandStreamTest, CommandsCarryTheProfileAndTheLastCommandBetweenTicks) {
  CommandStreamParams params;
  params.profile = TimeProfileParams{0.1, 0.08};  // accel clamped to 0.05
  CommandStream stream(params);
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  ASSERT_TRUE(stream.Update(0.0, Joint0(0.3), true, &out).ok());
  EXPECT_TRUE(out.issued);
  EXPECT_EQ(out.t_s, 0.0);
  EXPECT_EQ(out.q_goal, Joint0(0.3));
  EXPECT_EQ(out.moving_time_s, 0.1);
  EXPECT_EQ(out.accel_time_s, 0.05);
  // between command ticks out repeats the last command, marked not issued
  ASSERT_TRUE(stream.Update(0.001, Joint0(0.4), true, &out).ok());
  EXPECT_FALSE(out.issued);
  EXPECT_EQ(out.q_goal, Joint0(0.3));
  EXPECT_EQ(out.t_s, 0.0);
  EXPECT_EQ(stream.last_command().q_goal, Joint0(0.3));
  // the default is the original system's 0.15 s / 0.075 s (core/command/command_stream.h)
  CommandStream defaults;
  defaults.Update(0.0, JointVector::Zero(), true, &out);
  EXPECT_EQ(out.moving_time_s, 0.15);
  EXPECT_EQ(out.accel_time_s, 0.075);
}

TEST(CommandStreamTest, ClampsGoalsIntoTheJointLimits) {
  const CommandStreamParams params = Vx300sParams();
  CommandStream stream(params);
  stream.Reset(0.0, JointVector::Zero());
  JointVector q_goal, expected;
  q_goal << 4.0, -2.0, 0.5, 0.0, 3.0, -4.0;
  expected << 3.141583, -1.850049, 0.5, 0.0, 2.234021, -3.141583;
  JointCommand out;
  const Status status = stream.Update(0.0, q_goal, true, &out);
  EXPECT_EQ(status.code, StatusCode::kLimited);
  EXPECT_TRUE(out.issued);
  EXPECT_EQ(out.q_goal, expected);
  JointVector q;
  stream.Evaluate(1.0, &q, nullptr);
  EXPECT_EQ(q, expected);
  // a goal within the limits is ok
  EXPECT_TRUE(stream.Update(0.025, Joint0(1.0), true, &out).ok());
  EXPECT_EQ(out.q_goal, Joint0(1.0));
}

TEST(CommandStreamTest, EvaluateStaysWithinTheLimitsWhenTheProfileOvershoots) {
  // re-issuing a far goal at 40 Hz builds up speed that the velocity-continuous re-plan carries
  // past the goal; here the goal is the upper limit
  CommandStreamParams params;
  params.lower_rad = JointVector::Constant(-1.0);
  params.upper_rad = JointVector::Constant(1.0);
  CommandStream stream(params);
  stream.Reset(0.0, Joint0(-1.0));
  JointCommand out;
  double profile_max = -kInf;
  for (int k = 0; k < 1000; ++k) {
    const double t = TickTime(k);
    stream.Update(t, Joint0(1.0), true, &out);
    JointVector q_profile, q, qdot;
    stream.profile().Evaluate(t, &q_profile, nullptr);
    stream.Evaluate(t, &q, &qdot);
    profile_max = std::max(profile_max, q_profile[0]);
    ASSERT_LE(q[0], 1.0);
    if (q_profile[0] > 1.0) {
      ASSERT_EQ(q[0], 1.0);
      ASSERT_EQ(qdot[0], 0.0);
    }
  }
  EXPECT_GT(profile_max, 1.0);  // the clamp was needed
  std::cout << "[ figures  ] 2 rad step re-issued at 40 Hz: profile overshoot " << profile_max - 1.0
            << " rad\n";
}

TEST(CommandStreamTest, RejectsNonFiniteGoalsAndHolds) {
  CommandStream stream;
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  ASSERT_TRUE(stream.Update(0.0, Joint0(0.3), true, &out).ok());
  JointVector bad = Joint0(0.5);
  for (int k = 1; k <= 60; ++k) {
    bad[3] = (k % 2 == 0) ? kNan : -kInf;
    const Status status = stream.Update(TickTime(k), bad, true, &out);
    EXPECT_EQ(status.code, StatusCode::kNonFiniteInput) << "k = " << k;
    if (out.issued) {
      EXPECT_EQ(out.q_goal, Joint0(0.3)) << "k = " << k;
    }
  }
  EXPECT_EQ(stream.last_command().t_s, 0.05);
  EXPECT_EQ(stream.last_command().q_goal, Joint0(0.3));
  // a finite goal is taken again
  EXPECT_TRUE(stream.Update(0.075, Joint0(0.4), true, &out).ok());
  EXPECT_TRUE(out.issued);
  EXPECT_EQ(out.q_goal, Joint0(0.4));
  // no goal this tick: q_goal is ignored, even if it is NaN
  EXPECT_TRUE(stream.Update(0.076, Joint0(kNan), false, &out).ok());
  // a non-finite time is rejected without issuing
  EXPECT_EQ(stream.Update(kNan, Joint0(0.4), true, &out).code, StatusCode::kNonFiniteInput);
  EXPECT_FALSE(out.issued);
}

TEST(CommandStreamTest, GoesStaleAfterStaleAfterAndHolds) {
  CommandStream stream;  // stale_after_s = 0.1
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  for (int k = 0; k <= 10; ++k) stream.Update(TickTime(k), Joint0(0.2), true, &out);
  // the last goal arrived at 0.010 s; at the 0.100 s tick it is 90 ms old, at 0.125 s 115 ms
  for (int k = 11; k <= 300; ++k) {
    const Status status = stream.Update(TickTime(k), JointVector::Zero(), false, &out);
    if (!out.issued) {
      EXPECT_TRUE(status.ok()) << "k = " << k;
      continue;
    }
    EXPECT_EQ(out.q_goal, Joint0(0.2)) << "k = " << k;
    EXPECT_EQ(status.code, k <= 100 ? StatusCode::kOk : StatusCode::kStaleInput) << "k = " << k;
  }
  // NaN goals do not refresh the goal: still stale (stale outranks non-finite)
  EXPECT_EQ(stream.Update(0.325, Joint0(kNan), true, &out).code, StatusCode::kStaleInput);
  EXPECT_TRUE(out.issued);
  // a fresh goal ends the hold
  EXPECT_TRUE(stream.Update(0.350, Joint0(0.25), true, &out).ok());
  EXPECT_EQ(out.q_goal, Joint0(0.25));
}

TEST(CommandStreamTest, StaleHoldIsTheLastIssuedGoal) {
  CommandStreamParams params;
  params.stale_after_s = 0.01;
  CommandStream stream(params);
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  stream.Update(0.0, Joint0(0.1), true, &out);    // issued
  stream.Update(0.005, Joint0(0.9), true, &out);  // arrives between ticks, then input stops
  const Status status = stream.Update(0.025, JointVector::Zero(), false, &out);
  EXPECT_EQ(status.code, StatusCode::kStaleInput);
  EXPECT_TRUE(out.issued);
  EXPECT_EQ(out.q_goal, Joint0(0.1));
  // after Reset with no goal at all, the hold is the reset position
  stream.Reset(1.0, Joint0(-0.3));
  EXPECT_TRUE(stream.Update(1.0, JointVector::Zero(), false, &out).ok());
  EXPECT_EQ(stream.Update(1.025, JointVector::Zero(), false, &out).code, StatusCode::kStaleInput);
  EXPECT_EQ(out.q_goal, Joint0(-0.3));
}

TEST(CommandStreamTest, EvaluateIsTheServoProfileOfTheIssuedCommands) {
  CommandStream stream;
  TimeProfile servo;  // the same 0.15 s / 0.075 s profile, fed by hand
  stream.Reset(0.0, Joint0(0.1));
  servo.Reset(0.0, Joint0(0.1));
  JointCommand out;
  for (int k = 0; k < 500; ++k) {
    const double t = TickTime(k);
    stream.Update(t, Joint0(0.1 + 0.4 * std::sin(3.0 * t)), true, &out);
    if (out.issued) servo.SetGoal(out.t_s, out.q_goal);
    JointVector q, qdot, q_ref, qdot_ref;
    stream.Evaluate(t + 0.0005, &q, &qdot);
    servo.Evaluate(t + 0.0005, &q_ref, &qdot_ref);
    ASSERT_EQ(q, q_ref);
    ASSERT_EQ(qdot, qdot_ref);
  }
}

struct SineResponse {
  double lag_s;
  double amplitude_ratio;
};

// Streams q_goal = A·sin(2πf·t) on joint 0 at 1 kHz, lets it settle, then projects the setpoint
// onto sin and cos over whole periods: y ≈ R·sin(ωt − φ) gives lag φ/ω and ratio R/A.
SineResponse MeasureSineResponse(const CommandStreamParams& params, double frequency_hz,
                                 double amplitude_rad, int settle_periods, int periods) {
  CommandStream stream(params);
  stream.Reset(0.0, JointVector::Zero());
  const double omega = 2 * M_PI * frequency_hz;
  const int ticks_per_period = static_cast<int>(std::lround(1000.0 / frequency_hz));
  const int first = settle_periods * ticks_per_period;
  const int end = first + periods * ticks_per_period;
  double in_phase = 0.0, quadrature = 0.0;
  JointCommand out;
  for (int k = 0; k < end; ++k) {
    const double t = TickTime(k);
    stream.Update(t, Joint0(amplitude_rad * std::sin(omega * t)), true, &out);
    JointVector q;
    stream.Evaluate(t, &q, nullptr);
    if (k >= first) {
      in_phase += q[0] * std::sin(omega * t);
      quadrature += q[0] * std::cos(omega * t);
    }
  }
  const double n = end - first;
  const double a = 2.0 * in_phase / n;    // R·cos φ
  const double b = 2.0 * quadrature / n;  // −R·sin φ
  return {std::atan2(-b, a) / omega, std::hypot(a, b) / amplitude_rad};
}

TEST(CommandStreamTest, FortyHertzStreamLagsASineByMoreThanHalfTheMovingTime) {
  // an independent simulation of the same model (0.5 Hz sine, 40 Hz goals, T = 0.15 s, trapezoid
  // with velocity kept continuous) gave lag 114 ms, amplitude ratio 0.993 (t_a = 0.075 s); expect
  // 0.11–0.16 s, not T/2
  const SineResponse response = MeasureSineResponse(CommandStreamParams{}, 0.5, 0.5, 1, 3);
  ::testing::Test::RecordProperty("lag_s", std::to_string(response.lag_s));
  ::testing::Test::RecordProperty("amplitude_ratio", std::to_string(response.amplitude_ratio));
  std::cout << "[ figures  ] 0.5 Hz sine, 40 Hz, 0.15 s / 0.075 s: lag " << response.lag_s
            << " s, amplitude ratio " << response.amplitude_ratio << "\n";
  EXPECT_GE(response.lag_s, 0.11);
  EXPECT_LE(response.lag_s, 0.16);
  EXPECT_NEAR(response.lag_s, 0.114, 0.002);
  EXPECT_NEAR(response.amplitude_ratio, 0.993, 0.002);
}

TEST(CommandStreamTest, ShorterAccelTimeLagsMore) {
  // the same simulation with t_a = 0.0375 s: lag 129 ms, amplitude ratio 0.959
  CommandStreamParams params;
  params.profile.accel_time_s = 0.0375;
  const SineResponse response = MeasureSineResponse(params, 0.5, 0.5, 1, 3);
  std::cout << "[ figures  ] 0.5 Hz sine, 40 Hz, 0.15 s / 0.0375 s: lag " << response.lag_s
            << " s, amplitude ratio " << response.amplitude_ratio << "\n";
  EXPECT_NEAR(response.lag_s, 0.129, 0.002);
  EXPECT_NEAR(response.amplitude_ratio, 0.959, 0.002);
}

TEST(CommandStreamTest, RandomGoalSequencesAlwaysGiveFiniteCommandsWithinTheLimits) {
  // 1,000 seeded sequences of goals with NaN, inf, out-of-range values, missing goals, gaps and
  // jittered ticks, over random rates and profiles
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0), wide(-10.0, 10.0);
  const CommandStreamParams limits = Vx300sParams();
  constexpr double kRates_hz[] = {20.0, 40.0, 100.0};
  for (int sequence = 0; sequence < 1000; ++sequence) {
    CommandStreamParams params = limits;
    params.command_hz = kRates_hz[sequence % 3];
    params.profile.moving_time_s = 0.3 * unit(rng);
    params.profile.accel_time_s = 0.2 * unit(rng);
    params.stale_after_s = 0.01 + 0.2 * unit(rng);
    CommandStream stream(params);
    ASSERT_EQ(stream.Reset(0.0, JointVector::Zero()).code, StatusCode::kOk);
    double t = 0.0;
    JointVector q_goal = JointVector::Zero();
    JointCommand out;
    for (int k = 0; k < 200; ++k) {
      t += unit(rng) < 0.02 ? 0.3 * unit(rng) : 0.0005 + 0.0025 * unit(rng);
      for (int i = 0; i < kNumArmJoints; ++i) {
        const double r = unit(rng);
        if (r < 0.05) {
          q_goal[i] = kNan;
        } else if (r < 0.08) {
          q_goal[i] = (r < 0.065) ? kInf : -kInf;
        } else if (r < 0.3) {
          q_goal[i] = wide(rng);  // mostly out of range
        } else if (r < 0.5) {
          q_goal[i] = limits.lower_rad[i] + unit(rng) * (limits.upper_rad[i] - limits.lower_rad[i]);
        }  // else keep the previous value
      }
      const bool goal_valid = unit(rng) < 0.9;
      const Status status = stream.Update(t, q_goal, goal_valid, &out);
      ASSERT_TRUE(out.q_goal.allFinite()) << "sequence " << sequence << " k " << k;
      ASSERT_TRUE(WithinLimits(params, out.q_goal)) << "sequence " << sequence << " k " << k;
      if (goal_valid && !q_goal.allFinite()) {
        ASSERT_TRUE(status.code == StatusCode::kNonFiniteInput ||
                    status.code == StatusCode::kStaleInput);
      }
      JointVector q, qdot;
      stream.Evaluate(t, &q, &qdot);
      ASSERT_TRUE(q.allFinite() && qdot.allFinite()) << "sequence " << sequence << " k " << k;
      ASSERT_TRUE(WithinLimits(params, q)) << "sequence " << sequence << " k " << k;
      stream.Evaluate(t + 0.5 * unit(rng), &q, &qdot);
      ASSERT_TRUE(q.allFinite() && qdot.allFinite()) << "sequence " << sequence << " k " << k;
      ASSERT_TRUE(WithinLimits(params, q)) << "sequence " << sequence << " k " << k;
    }
  }
}

TEST(CommandStreamTest, UpdateAndEvaluateDoNotAllocate) {
  CommandStream stream(Vx300sParams());
  stream.Reset(0.0, JointVector::Zero());
  JointCommand out;
  JointVector q, qdot;
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const double t = TickTime(k);
    const double value = (k % 97 == 0) ? kNan : 3.0 * std::sin(t);
    stream.Update(t, Joint0(value), k % 5 != 0, &out);
    stream.Evaluate(t, &q, &qdot);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(CommandStreamTest, ValidateNamesTheBadField) {
  EXPECT_EQ(CommandStreamParams{}.Validate(), "");
  EXPECT_EQ(Vx300sParams().Validate(), "");
  CommandStreamParams params;
  params.command_hz = 0.0;
  EXPECT_NE(params.Validate().find("command_hz"), std::string::npos);
  params = {};
  params.command_hz = kNan;
  EXPECT_NE(params.Validate().find("command_hz"), std::string::npos);
  params = {};
  params.profile.moving_time_s = -1.0;
  EXPECT_NE(params.Validate().find("profile.moving_time_s"), std::string::npos);
  params = {};
  params.lower_rad[2] = 1.0;
  params.upper_rad[2] = 0.5;
  EXPECT_NE(params.Validate().find("lower_rad"), std::string::npos);
  params = {};
  params.upper_rad[0] = kInf;
  EXPECT_NE(params.Validate().find("upper_rad"), std::string::npos);
  params = {};
  params.stale_after_s = 0.0;
  EXPECT_NE(params.Validate().find("stale_after_s"), std::string::npos);
  params.stale_after_s = 0.1;
  params.lower_rad[4] = kNan;
  EXPECT_THROW(CommandStream{params}, std::invalid_argument);
}

TEST(CommandStreamTest, ResetClampsAndRejects) {
  CommandStreamParams params;
  params.lower_rad = JointVector::Constant(-1.0);
  params.upper_rad = JointVector::Constant(1.0);
  CommandStream stream(params);
  EXPECT_EQ(stream.Reset(0.0, Joint0(2.0)).code, StatusCode::kLimited);
  JointVector q;
  stream.Evaluate(0.0, &q, nullptr);
  EXPECT_EQ(q, Joint0(1.0));
  EXPECT_EQ(stream.Reset(0.0, Joint0(kNan)).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(stream.Reset(kInf, Joint0(0.0)).code, StatusCode::kNonFiniteInput);
  stream.Evaluate(0.0, &q, nullptr);
  EXPECT_EQ(q, Joint0(1.0));
}

}  // namespace
}  // namespace teleop
