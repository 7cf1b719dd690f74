#include "core/haptics/virtual_coupling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/haptics/haptic_device_spec.h"
#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

// spring only, full force from the first tick
VirtualCouplingParams SpringOnly() {
  VirtualCouplingParams params;
  params.damping_ns_per_m = 0.0;
  params.ramp_time_s = 0.0;
  return params;
}

CouplingInput ErrorOf(const Eigen::Vector3d& e_B, double t_s = 0.0) {
  CouplingInput input;
  input.t_s = t_s;
  input.p_ref_B = Eigen::Vector3d(0.30, 0.0, 0.20);
  input.p_actual_B = input.p_ref_B + e_B;
  return input;
}

TEST(VirtualCouplingTest, DefaultsAreTheDocumentedValues) {
  const VirtualCouplingParams params;
  EXPECT_TRUE(params.Validate().empty());
  EXPECT_EQ(params.stiffness_n_per_m, 200.0);
  EXPECT_EQ(params.deadband_m, 0.004);
  EXPECT_EQ(params.damping_ns_per_m, 2.0);
  EXPECT_EQ(params.max_force_n, 3.3);  // Touch peak force (data sheet)
  EXPECT_EQ(params.force_scale, 1.0);
  EXPECT_EQ(params.ramp_time_s, 0.5);
  // touch_to_robot (core/mapping/frame_mapping.h): R = [[0,0,-1],[-1,0,0],[0,1,0]]
  Eigen::Matrix3d touch_to_robot;
  touch_to_robot << 0, 0, -1, -1, 0, 0, 0, 1, 0;
  EXPECT_EQ(params.R_BD, touch_to_robot);
  EXPECT_LE(params.max_force_n, HapticDeviceSpec{}.max_force_n);
}

TEST(VirtualCouplingTest, ValidateNamesTheBadField) {
  const auto error_of = [](auto change) {
    VirtualCouplingParams params;
    change(params);
    return params.Validate();
  };
  EXPECT_NE(error_of([](auto& p) { p.stiffness_n_per_m = -1.0; }).find("stiffness_n_per_m"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.stiffness_n_per_m = kNaN; }).find("stiffness_n_per_m"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.deadband_m = -0.001; }).find("deadband_m"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.damping_ns_per_m = 101.0; }).find("damping_ns_per_m"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.max_force_n = 0.0; }).find("max_force_n"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.max_force_n = kInf; }).find("max_force_n"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.force_scale = 0.0; }).find("force_scale"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.ramp_time_s = -0.1; }).find("ramp_time_s"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.R_BD(0, 0) = kNaN; }).find("finite"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.R_BD *= 1.001; }).find("orthonormal"), std::string::npos);
  // a reflection is orthonormal but has det −1
  EXPECT_NE(error_of([](auto& p) { p.R_BD.row(0) *= -1.0; }).find("det"), std::string::npos);
  // tolerance 1e-9: 1e-12 off passes, 1e-6 off fails
  EXPECT_TRUE(error_of([](auto& p) { p.R_BD(1, 0) += 1e-12; }).empty());
  EXPECT_FALSE(error_of([](auto& p) { p.R_BD(1, 0) += 1e-6; }).empty());
  VirtualCouplingParams bad;
  bad.deadband_m = 1.0;
  EXPECT_THROW(VirtualCoupling{bad}, std::invalid_argument);
}

TEST(VirtualCouplingTest, DeadbandIsZeroInsideAndOnTheEdge) {
  EXPECT_EQ(VirtualCoupling::Deadband(Eigen::Vector3d(0.003, 0, 0), 0.004),
            Eigen::Vector3d::Zero());
  EXPECT_EQ(VirtualCoupling::Deadband(Eigen::Vector3d(0.0024, -0.0032, 0), 0.004),
            Eigen::Vector3d::Zero());  // |e| = 0.004 exactly up to rounding
  EXPECT_EQ(VirtualCoupling::Deadband(Eigen::Vector3d(0, 0, 0.004), 0.004),
            Eigen::Vector3d::Zero());
  EXPECT_EQ(VirtualCoupling::Deadband(Eigen::Vector3d::Zero(), 0.0), Eigen::Vector3d::Zero());
}

TEST(VirtualCouplingTest, DeadbandSubtractsTheRadiusAlongTheError) {
  // |e| = 0.01, δ = 0.004: e_db = 0.6·e
  const Eigen::Vector3d e_db = VirtualCoupling::Deadband(Eigen::Vector3d(0.006, 0.008, 0), 0.004);
  EXPECT_NEAR(e_db.x(), 0.0036, 1e-18);
  EXPECT_NEAR(e_db.y(), 0.0048, 1e-18);
  EXPECT_EQ(e_db.z(), 0.0);
  // no deadband: identity
  EXPECT_EQ(VirtualCoupling::Deadband(Eigen::Vector3d(1, -2, 3), 0.0), Eigen::Vector3d(1, -2, 3));
}

TEST(VirtualCouplingTest, DeadbandIsContinuousAtTheEdge) {
  // just beyond the edge the output is |e| − δ long: no jump
  const Eigen::Vector3d direction = Eigen::Vector3d(1, -2, 2) / 3.0;
  for (const double excess : {1e-15, 1e-12, 1e-9, 1e-6}) {
    const Eigen::Vector3d e_db = VirtualCoupling::Deadband(direction * (0.004 + excess), 0.004);
    EXPECT_NEAR(e_db.norm(), excess, 1e-17) << excess;
    EXPECT_NEAR(e_db.normalized().dot(direction), 1.0, 1e-9) << excess;
  }
  // and the force follows: K·(|e| − δ) = 200·1e-9 N
  VirtualCoupling coupling(SpringOnly());
  CouplingOutput out;
  ASSERT_TRUE(coupling.Compute(ErrorOf(Eigen::Vector3d(0.004 + 1e-9, 0, 0)), &out).ok());
  EXPECT_NEAR(out.f_D.norm(), 2e-7, 1e-14);
}

TEST(VirtualCouplingTest, ZeroForceInsideTheDeadband) {
  VirtualCoupling coupling(SpringOnly());
  CouplingOutput out;
  ASSERT_TRUE(coupling.Compute(ErrorOf(Eigen::Vector3d(0.002, -0.002, 0.002)), &out).ok());
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.f_B, Eigen::Vector3d::Zero());
  // up to the rounding of p_ref_B + e − p_ref_B in the test
  EXPECT_NEAR(out.error_m, std::sqrt(12e-6), 1e-17);
}

TEST(VirtualCouplingTest, SpringIsRotatedIntoTheDeviceFrame) {
  // |e| = 0.014, δ = 0.004 → K·(|e| − δ) = 200·0.01 = 2 N along e in B, then f_D = R_BDᵀ·F_B with
  // R_BDᵀ = [[0,-1,0],[0,0,1],[-1,0,0]] (touch_to_robot): robot X is −Z_D, Y is −X_D, Z is +Y_D
  VirtualCoupling coupling(SpringOnly());
  CouplingOutput out;
  struct Case {
    Eigen::Vector3d e_B, f_D;
  };
  for (const Case& c : {Case{{0.014, 0, 0}, {0, 0, -2}}, Case{{0, 0.014, 0}, {-2, 0, 0}},
                        Case{{0, 0, 0.014}, {0, 2, 0}}, Case{{-0.014, 0, 0}, {0, 0, 2}}}) {
    SCOPED_TRACE(c.e_B.transpose());
    ASSERT_TRUE(coupling.Compute(ErrorOf(c.e_B), &out).ok());
    EXPECT_LT((out.f_D - c.f_D).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((out.f_B - 200.0 * 0.01 / 0.014 * c.e_B).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(out.error_m, 0.014, 1e-16);
    EXPECT_FALSE(out.saturated);
    EXPECT_EQ(out.ramp, 1.0);
  }
}

TEST(VirtualCouplingTest, BlockedForwardPushPushesTheStylusTowardTheUser) {
  // the operator pushes forward (+X_B) and the arm is stopped 2 cm short: e = −0.02 X_B,
  // F_B = −200·0.016 X_B = −3.2 N X_B, which is +3.2 N along +Z_D (toward the user)
  VirtualCoupling coupling(SpringOnly());
  CouplingInput input;
  input.p_actual_B = Eigen::Vector3d(0.40, 0.0, 0.10);
  input.p_ref_B = Eigen::Vector3d(0.42, 0.0, 0.10);
  CouplingOutput out;
  ASSERT_TRUE(coupling.Compute(input, &out).ok());
  EXPECT_NEAR(out.f_D.x(), 0.0, 1e-15);
  EXPECT_NEAR(out.f_D.y(), 0.0, 1e-15);
  EXPECT_NEAR(out.f_D.z(), 3.2, 1e-12);
}

TEST(VirtualCouplingTest, ForceScaleDividesTheSpringButNotTheDamping) {
  VirtualCouplingParams params = SpringOnly();
  params.force_scale = 4.0;  // 4 robot N per device N
  params.damping_ns_per_m = 2.0;
  VirtualCoupling coupling(params);
  CouplingInput input = ErrorOf(Eigen::Vector3d(0, 0, 0.014));
  input.v_stylus_D = Eigen::Vector3d(0, 0, 0.1);
  CouplingOutput out;
  ASSERT_TRUE(coupling.Compute(input, &out).ok());
  // spring: 2 N robot → 0.5 N along +Y_D; damping: −2·0.1 = −0.2 N along Z_D (device side)
  EXPECT_LT((out.f_D - Eigen::Vector3d(0, 0.5, -0.2)).cwiseAbs().maxCoeff(), 1e-15);
  // f_B = force_scale·R_BD·f_D: (0.8, 0, 2)
  EXPECT_LT((out.f_B - Eigen::Vector3d(0.8, 0, 2.0)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(VirtualCouplingTest, DampingOpposesTheStylusVelocity) {
  VirtualCouplingParams params = SpringOnly();
  params.damping_ns_per_m = 2.0;
  VirtualCoupling coupling(params);
  // fully engaged one deadband width past the edge (|e| = 2δ = 8 mm): f_D = −2·v, plus the
  // spring 200·0.004 N along R_BDᵀ·(0, −1, 0)/1 = (1, 0, 0)·0.8
  CouplingInput input = ErrorOf(Eigen::Vector3d(0, -0.008, 0));
  input.v_stylus_D = Eigen::Vector3d(0.1, -0.2, 0.05);
  CouplingOutput out;
  ASSERT_TRUE(coupling.Compute(input, &out).ok());
  EXPECT_LT((out.f_D - Eigen::Vector3d(0.8 - 0.2, 0.4, -0.1)).cwiseAbs().maxCoeff(), 1e-15);
  // half engaged half way (|e| = 1.5δ): spring 0.4 N, damping −1·v
  input = ErrorOf(Eigen::Vector3d(0, -0.006, 0));
  input.v_stylus_D = Eigen::Vector3d(0.1, -0.2, 0.05);
  ASSERT_TRUE(coupling.Compute(input, &out).ok());
  EXPECT_LT((out.f_D - Eigen::Vector3d(0.4 - 0.1, 0.2, -0.05)).cwiseAbs().maxCoeff(), 1e-15);
  // inside the deadband free motion is force-free: no spring, no damping
  input = ErrorOf(Eigen::Vector3d(0, 0.003, 0));
  input.v_stylus_D = Eigen::Vector3d(0.1, -0.2, 0.05);
  ASSERT_TRUE(coupling.Compute(input, &out).ok());
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
  // with a spring: the two add, f_D = (0,0,−2) − 2·v
  input = ErrorOf(Eigen::Vector3d(0.014, 0, 0));
  input.v_stylus_D = Eigen::Vector3d(0.1, -0.2, 0.05);
  ASSERT_TRUE(coupling.Compute(input, &out).ok());
  EXPECT_LT((out.f_D - Eigen::Vector3d(-0.2, 0.4, -2.1)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(VirtualCouplingTest, SaturationKeepsTheDirectionAndCapsTheNormAtMax) {
  VirtualCoupling coupling(SpringOnly());
  // |e| = 3 m: 599.2 N unsaturated; direction R_BDᵀ·(1,2,−2)/3 = (−2,−2,−1)/3 → 3.3·that
  CouplingOutput out;
  const Status status = coupling.Compute(ErrorOf(Eigen::Vector3d(1, 2, -2)), &out);
  EXPECT_EQ(status.code, StatusCode::kLimited);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.f_D.norm(), 3.3, 1e-15);
  EXPECT_LE(out.f_D.norm(), 3.3);
  EXPECT_LT((out.f_D - Eigen::Vector3d(-2.2, -2.2, -1.1)).cwiseAbs().maxCoeff(), 1e-15);
  // below the cap: untouched, 200·(0.02 − 0.004) = 3.2 N
  ASSERT_TRUE(coupling.Compute(ErrorOf(Eigen::Vector3d(0.02, 0, 0)), &out).ok());
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(out.f_D.z(), -3.2, 1e-12);
}

TEST(VirtualCouplingTest, RampsInAtStart) {
  VirtualCouplingParams params = SpringOnly();
  params.ramp_time_s = 0.5;
  VirtualCoupling coupling(params);
  CouplingOutput out;
  const Eigen::Vector3d e_B(0.014, 0, 0);  // 2 N along −Z_D at full ramp
  // the ramp starts on the first rendering tick, here t = 10 s
  for (const auto& [t_s, ramp] : {std::pair{10.0, 0.0}, {10.25, 0.5}, {10.5, 1.0}, {11.0, 1.0}}) {
    SCOPED_TRACE(t_s);
    ASSERT_TRUE(coupling.Compute(ErrorOf(e_B, t_s), &out).ok());
    EXPECT_EQ(out.ramp, ramp);
    EXPECT_NEAR(out.f_D.z(), -2.0 * ramp, 1e-14);
  }
  // the ramp scales the saturated force: half way, 0.5·3.3 N
  coupling.Reset();
  ASSERT_EQ(coupling.Compute(ErrorOf(Eigen::Vector3d(1, 0, 0), 20.0), &out).code,
            StatusCode::kLimited);
  ASSERT_EQ(coupling.Compute(ErrorOf(Eigen::Vector3d(1, 0, 0), 20.25), &out).code,
            StatusCode::kLimited);
  EXPECT_NEAR(out.f_D.norm(), 1.65, 1e-15);
}

TEST(VirtualCouplingTest, RampsInAgainAfterAClutchRelease) {
  VirtualCouplingParams params = SpringOnly();
  params.ramp_time_s = 0.5;
  VirtualCoupling coupling(params);
  CouplingOutput out;
  const Eigen::Vector3d e_B(0.014, 0, 0);
  ASSERT_TRUE(coupling.Compute(ErrorOf(e_B, 0.0), &out).ok());
  ASSERT_TRUE(coupling.Compute(ErrorOf(e_B, 1.0), &out).ok());
  EXPECT_EQ(out.ramp, 1.0);
  // held: zero, whatever the error
  CouplingInput held = ErrorOf(e_B, 1.5);
  held.clutch_held = true;
  EXPECT_TRUE(coupling.Compute(held, &out).ok());
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.ramp, 0.0);
  // released at t = 2: 0 at 2.0, half at 2.25, full at 2.5
  for (const auto& [t_s, ramp] : {std::pair{2.0, 0.0}, {2.25, 0.5}, {2.5, 1.0}}) {
    SCOPED_TRACE(t_s);
    ASSERT_TRUE(coupling.Compute(ErrorOf(e_B, t_s), &out).ok());
    EXPECT_EQ(out.ramp, ramp);
    EXPECT_NEAR(out.f_D.z(), -2.0 * ramp, 1e-14);
  }
}

TEST(VirtualCouplingTest, ClutchHeldGivesZeroForce) {
  VirtualCoupling coupling(VirtualCouplingParams{});
  CouplingInput input = ErrorOf(Eigen::Vector3d(1, 2, 3));
  input.v_stylus_D = Eigen::Vector3d(0.5, 0.5, 0.5);
  input.clutch_held = true;
  CouplingOutput out;
  for (double t_s = 0.0; t_s < 2.0; t_s += 0.25) {
    input.t_s = t_s;
    ASSERT_EQ(coupling.Compute(input, &out).code, StatusCode::kOk);
    EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
    EXPECT_EQ(out.f_B, Eigen::Vector3d::Zero());
  }
}

TEST(VirtualCouplingTest, StaleInputGivesZeroAndDoesNotRestartTheRamp) {
  VirtualCouplingParams params = SpringOnly();
  params.ramp_time_s = 0.5;
  VirtualCoupling coupling(params);
  CouplingOutput out;
  const Eigen::Vector3d e_B(0.014, 0, 0);
  // stale ticks before the first fresh one do not start the ramp
  CouplingInput stale = ErrorOf(e_B, 0.0);
  stale.input_fresh = false;
  EXPECT_EQ(coupling.Compute(stale, &out).code, StatusCode::kStaleInput);
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
  ASSERT_TRUE(coupling.Compute(ErrorOf(e_B, 1.0), &out).ok());
  EXPECT_EQ(out.ramp, 0.0);
  // stale in the middle of the ramp: zero, then the ramp goes on from its start at t = 1
  stale.t_s = 1.125;
  EXPECT_EQ(coupling.Compute(stale, &out).code, StatusCode::kStaleInput);
  EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.ramp, 0.0);
  ASSERT_TRUE(coupling.Compute(ErrorOf(e_B, 1.25), &out).ok());
  EXPECT_EQ(out.ramp, 0.5);
  EXPECT_NEAR(out.f_D.z(), -1.0, 1e-14);
}

TEST(VirtualCouplingTest, NonFiniteInputAnywhereGivesZeroAndStatus) {
  VirtualCoupling coupling(VirtualCouplingParams{});
  CouplingOutput out;
  for (const double bad : {kNaN, kInf, -kInf}) {
    // the 10 numbers of the input: t_s and three 3-vectors
    for (int k = 0; k < 10; ++k) {
      CouplingInput input = ErrorOf(Eigen::Vector3d(0.5, 0, 0), 1.0);
      input.v_stylus_D = Eigen::Vector3d(0.1, 0.1, 0.1);
      if (k == 0) input.t_s = bad;
      if (k >= 1 && k <= 3) input.p_actual_B[k - 1] = bad;
      if (k >= 4 && k <= 6) input.p_ref_B[k - 4] = bad;
      if (k >= 7) input.v_stylus_D[k - 7] = bad;
      SCOPED_TRACE(k);
      out.f_D.setConstant(1.0);
      EXPECT_EQ(coupling.Compute(input, &out).code, StatusCode::kNonFiniteInput);
      EXPECT_EQ(out.f_D, Eigen::Vector3d::Zero());
      EXPECT_EQ(out.f_B, Eigen::Vector3d::Zero());
      EXPECT_EQ(out.error_m, 0.0);
      EXPECT_EQ(out.ramp, 0.0);
    }
  }
  EXPECT_EQ(coupling.Compute(ErrorOf(Eigen::Vector3d::Zero()), nullptr).code, StatusCode::kFailed);
}

TEST(VirtualCouplingTest, MotorTorquesAreTheJacobianTransposeTimesTheForce) {
  const TouchKinematics touch;
  const Eigen::Vector3d theta(0.3, 0.5, -0.2), f_D(0.4, -1.2, 2.0);
  Eigen::Vector3d tau;
  ASSERT_TRUE(TouchMotorTorques(touch, theta, f_D, &tau).ok());
  EXPECT_EQ(tau, touch.Jacobian(theta).transpose() * f_D);
  // at θ = 0, J = diag(−l1, l1, l2) (touch_kinematics.h): τ = (−0.134·0.4, −0.134·1.2, 0.1325·2)
  ASSERT_TRUE(TouchMotorTorques(touch, Eigen::Vector3d::Zero(), f_D, &tau).ok());
  EXPECT_LT((tau - Eigen::Vector3d(-0.0536, -0.1608, 0.265)).cwiseAbs().maxCoeff(), 1e-16);
  EXPECT_EQ(TouchMotorTorques(touch, theta, Eigen::Vector3d(kNaN, 0, 0), &tau).code,
            StatusCode::kNonFiniteInput);
  EXPECT_EQ(tau, Eigen::Vector3d::Zero());
  EXPECT_EQ(TouchMotorTorques(touch, Eigen::Vector3d(0, kInf, 0), f_D, &tau).code,
            StatusCode::kNonFiniteInput);
  EXPECT_EQ(TouchMotorTorques(touch, theta, f_D, nullptr).code, StatusCode::kFailed);
}

// one random number: mostly ordinary, sometimes zero, huge, tiny or not finite
double RandomValue(std::mt19937_64& rng, double typical) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(0.0, 308.0);
  switch (kind(rng)) {
    case 0:
      return 0.0;
    case 1:
      return std::copysign(std::pow(10.0, exponent(rng)), unit(rng));  // up to 1e308
    case 2:
      return unit(rng) * std::numeric_limits<double>::max();
    case 3:
      return unit(rng) * 1e-300;
    case 4: {
      std::uniform_int_distribution<int> which(0, 19);
      const int w = which(rng);  // rarely not finite, so most inputs reach the force law
      return w == 0 ? kNaN : w == 1 ? kInf : w == 2 ? -kInf : unit(rng) * typical;
    }
    default:
      return unit(rng) * typical;
  }
}

TEST(VirtualCouplingTest, PropertyForceIsFiniteAndWithinTheCapForAnyInput) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> step(0.0, 0.05);
  std::bernoulli_distribution flag(0.15);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int rendered = 0, limited = 0;
  for (int k = 0; k < 1000; ++k) {
    VirtualCouplingParams params;
    params.stiffness_n_per_m = 1e5 * unit(rng);
    params.damping_ns_per_m = 100.0 * unit(rng);
    params.deadband_m = 0.01 * unit(rng);
    params.max_force_n = 0.1 + 5.0 * unit(rng);
    params.force_scale = std::pow(10.0, -6.0 + 12.0 * unit(rng));
    params.ramp_time_s = unit(rng);
    VirtualCoupling coupling(params);
    double t_s = 0.0;
    // a few ticks per configuration so the ramp and clutch state are exercised
    for (int tick = 0; tick < 4; ++tick) {
      CouplingInput input;
      t_s += step(rng);
      input.t_s = flag(rng) ? RandomValue(rng, 100.0) : t_s;
      for (int i = 0; i < 3; ++i) {
        input.p_actual_B[i] = RandomValue(rng, 1.0);
        input.p_ref_B[i] = RandomValue(rng, 1.0);
        input.v_stylus_D[i] = RandomValue(rng, 1.0);
      }
      input.clutch_held = flag(rng);
      input.input_fresh = !flag(rng);
      CouplingOutput out;
      const Status status = coupling.Compute(input, &out);
      SCOPED_TRACE(::testing::Message() << "k = " << k << " tick = " << tick);
      ASSERT_TRUE(out.f_D.allFinite());
      ASSERT_TRUE(out.f_B.allFinite());
      ASSERT_TRUE(std::isfinite(out.error_m));
      ASSERT_LE(out.f_D.norm(), params.max_force_n);
      ASSERT_GE(out.ramp, 0.0);
      ASSERT_LE(out.ramp, 1.0);
      ASSERT_EQ(out.saturated, status.code == StatusCode::kLimited);
      if (out.f_D.norm() > 0.0) ++rendered;
      if (out.saturated) ++limited;
    }
  }
  // the sample reaches the force law and the saturation often
  EXPECT_GT(rendered, 1000);
  EXPECT_GT(limited, 500);
}

TEST(VirtualCouplingTest, HugeErrorsSaturateAlongTheErrorDirection) {
  VirtualCoupling coupling(SpringOnly());
  CouplingOutput out;
  for (const double magnitude : {1e3, 1e150, 1e300, std::numeric_limits<double>::max()}) {
    SCOPED_TRACE(magnitude);
    CouplingInput input;
    // the difference of these two overflows for the largest magnitude
    input.p_actual_B = Eigen::Vector3d(0, 0, magnitude);
    input.p_ref_B = Eigen::Vector3d(0, 0, -magnitude);
    ASSERT_EQ(coupling.Compute(input, &out).code, StatusCode::kLimited);
    EXPECT_LT((out.f_D - Eigen::Vector3d(0, 3.3, 0)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_TRUE(std::isfinite(out.error_m));
  }
  // a huge stylus velocity saturates against it
  VirtualCouplingParams params = SpringOnly();
  params.damping_ns_per_m = 2.0;
  VirtualCoupling damped(params);
  CouplingInput input;
  input.p_actual_B = Eigen::Vector3d(0.02, 0, 0);  // engaged: |e| > 2δ
  input.v_stylus_D = Eigen::Vector3d(1e307, -1e307, 0);
  ASSERT_EQ(damped.Compute(input, &out).code, StatusCode::kLimited);
  EXPECT_LT((out.f_D - Eigen::Vector3d(-3.3, 3.3, 0) / std::sqrt(2.0)).cwiseAbs().maxCoeff(),
            1e-15);
}

TEST(VirtualCouplingTest, ComputeDoesNotAllocate) {
  VirtualCoupling coupling(VirtualCouplingParams{});
  const TouchKinematics touch;
  CouplingInput input = ErrorOf(Eigen::Vector3d(0.5, -0.2, 0.1));
  input.v_stylus_D = Eigen::Vector3d(0.1, 0.0, -0.1);
  CouplingOutput out;
  Eigen::Vector3d tau;
  Status status;
  const testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    input.t_s = 0.001 * k;
    input.clutch_held = (k % 17) == 0;
    input.input_fresh = (k % 13) != 0;
    input.p_ref_B.x() = (k % 29) == 0 ? kNaN : 0.0;
    status = coupling.Compute(input, &out);
    status = TouchMotorTorques(touch, Eigen::Vector3d(0.1, 0.2, 0.3), out.f_D, &tau);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(status.ok());
}

}  // namespace
}  // namespace teleop
