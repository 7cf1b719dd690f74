#include "core/haptics/passivity_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

PassivityObserverParams WithAlphaMax(double alpha_max_ns_per_m) {
  PassivityObserverParams params;
  params.alpha_max_ns_per_m = alpha_max_ns_per_m;
  return params;
}

TEST(PassivityObserverTest, DefaultsAndValidate) {
  const PassivityObserverParams params;
  EXPECT_TRUE(params.Validate().empty());
  EXPECT_EQ(params.max_force_n, 3.3);  // Touch peak force (data sheet)
  const auto error_of = [](auto change) {
    PassivityObserverParams p;
    change(p);
    return p.Validate();
  };
  EXPECT_NE(error_of([](auto& p) { p.alpha_max_ns_per_m = 0.0; }).find("alpha_max_ns_per_m"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.v_eps_m_per_s = -1e-3; }).find("v_eps_m_per_s"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.max_force_n = kNaN; }).find("max_force_n"), std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.max_speed_m_per_s = kInf; }).find("max_speed_m_per_s"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& p) { p.max_gap_s = 0.0; }).find("max_gap_s"), std::string::npos);
  EXPECT_THROW(PassivityObserver(WithAlphaMax(-1.0)), std::invalid_argument);
}

TEST(PassivityObserverTest, FollowsTheObserverAndControllerEquations) {
  // Hannaford & Ryu's observer and controller (passivity_observer.h) by hand, ΔT = 1 ms, α_max high
  // enough not to bind
  PassivityObserver observer(WithAlphaMax(100.0));
  Eigen::Vector3d f_D(0.5, 0, 0);
  const Eigen::Vector3d v_D(0.1, 0, 0);
  // n = 0: no interval yet, the force passes
  ASSERT_TRUE(observer.Apply(0.0, v_D, &f_D).ok());
  EXPECT_EQ(f_D, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(observer.energy_j(), 0.0);
  EXPECT_EQ(observer.alpha_ns_per_m(), 0.0);
  // n = 1: the device pushes along the motion, P = −0.05 W: E_obs = −5e-5 J,
  // α = 5e-5 / (1e-3 · 0.01) = 5 N·s/m, F = 0.5 − 5·0.1 = 0
  ASSERT_TRUE(observer.Apply(0.001, v_D, &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), -5e-5, 1e-17);
  EXPECT_NEAR(observer.alpha_ns_per_m(), 5.0, 1e-11);
  EXPECT_LT(f_D.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(observer.corrected_energy_j(), 0.0, 1e-17);
  // n = 2: passive push (−1 N against 0.2 m/s):
  // E_obs = −5e-5 + 1e-3·0.2 + 1e-3·5·0.1² = 2e-4 J ≥ 0 → α = 0, force untouched
  f_D = Eigen::Vector3d(-1.0, 0, 0);
  ASSERT_TRUE(observer.Apply(0.002, Eigen::Vector3d(0.2, 0, 0), &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), 2e-4, 1e-16);
  EXPECT_EQ(observer.alpha_ns_per_m(), 0.0);
  EXPECT_EQ(f_D, Eigen::Vector3d(-1.0, 0, 0));
  EXPECT_EQ(observer.corrected_energy_j(), observer.energy_j());
}

TEST(PassivityObserverTest, AlphaIsBoundedByAlphaMax) {
  PassivityObserver observer(WithAlphaMax(3.0));
  const Eigen::Vector3d v_D(0.1, 0, 0);
  Eigen::Vector3d f_D(0.5, 0, 0);
  ASSERT_TRUE(observer.Apply(0.0, v_D, &f_D).ok());
  // needs α = 5, gets 3: F = 0.5 − 0.3 = 0.2 N, 3e-5 J of the 5e-5 J deficit dissipated
  f_D = Eigen::Vector3d(0.5, 0, 0);
  EXPECT_EQ(observer.Apply(0.001, v_D, &f_D).code, StatusCode::kLimited);
  EXPECT_NEAR(observer.alpha_ns_per_m(), 3.0, 1e-15);
  EXPECT_NEAR(f_D.x(), 0.2, 1e-15);
  EXPECT_NEAR(observer.corrected_energy_j(), -2e-5, 1e-17);
  // the rest is carried: E_obs = −2e-5 − 5e-5 = −7e-5, α still 3
  f_D = Eigen::Vector3d(0.5, 0, 0);
  EXPECT_EQ(observer.Apply(0.002, v_D, &f_D).code, StatusCode::kLimited);
  EXPECT_NEAR(observer.energy_j(), -7e-5, 1e-17);
  EXPECT_NEAR(observer.alpha_ns_per_m(), 3.0, 1e-15);
}

TEST(PassivityObserverTest, NoDampingBelowTheVelocityThreshold) {
  PassivityObserver observer;  // v_eps = 1e-3 m/s
  const Eigen::Vector3d v_D(0.0005, 0, 0);
  Eigen::Vector3d f_D(2.0, 0, 0);
  ASSERT_TRUE(observer.Apply(0.0, v_D, &f_D).ok());
  ASSERT_TRUE(observer.Apply(0.001, v_D, &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), -1e-6, 1e-20);
  EXPECT_EQ(observer.alpha_ns_per_m(), 0.0);
  EXPECT_EQ(f_D, Eigen::Vector3d(2.0, 0, 0));
}

// hand motion x(t) = A·sin(ωt) on X with a phase-shifted copy on Y; ω = 2π rad/s, A = 1 cm
struct Motion {
  Eigen::Vector3d x, v;
};
Motion SineMotion(double t_s) {
  const double a = 0.01, w = 2.0 * M_PI;
  return {a * Eigen::Vector3d(std::sin(w * t_s), std::sin(w * t_s + 1.0), 0.0),
          a * w * Eigen::Vector3d(std::cos(w * t_s), std::cos(w * t_s + 1.0), 0.0)};
}

TEST(PassivityObserverTest, PassiveSpringDamperLeavesAlphaZero) {
  // the device renders a spring-damper on the hand, F = −k·x − b·v: passive, so the controller
  // never acts, and after one period the observed energy is b·∫|v|² = b·A²ω² (two axes, ½ each)
  const double k = 200.0, b = 2.0;
  PassivityObserver observer;
  for (int n = 0; n <= 1000; ++n) {
    const double t_s = 0.001 * n;
    const Motion m = SineMotion(t_s);
    Eigen::Vector3d f_D = -k * m.x - b * m.v;
    const Eigen::Vector3d f_sent = f_D;
    ASSERT_TRUE(observer.Apply(t_s, m.v, &f_D).ok()) << n;
    ASSERT_EQ(observer.alpha_ns_per_m(), 0.0) << n;
    ASSERT_EQ(f_D, f_sent) << n;
    ASSERT_GE(observer.energy_j(), 0.0) << n;
  }
  // the sampled sum over a whole period of a trigonometric polynomial is exact
  EXPECT_NEAR(observer.energy_j(), b * 0.01 * 0.01 * 4.0 * M_PI * M_PI, 1e-15);
}

TEST(PassivityObserverTest, ActiveSequenceIsDampedAndEnergyStaysNonNegative) {
  // a negative damper, F = +b·v, pumps energy into the hand; uncorrected it would reach −b·A²ω²
  const double b = 3.0;
  PassivityObserver observer(WithAlphaMax(1e4));
  const double v_eps = observer.params().v_eps_m_per_s;
  double uncorrected_j = 0.0, t_previous_s = 0.0;
  // energy that may be missing: what the active force did on slow ticks (|v| ≤ v_eps) since the
  // controller last caught up
  double allowed_deficit_j = 0.0;
  int damped_ticks = 0;
  for (int n = 0; n <= 2000; ++n) {
    const double t_s = 0.001 * n;
    const Motion m = SineMotion(t_s);
    Eigen::Vector3d f_D = b * m.v;
    if (n > 0) uncorrected_j += (t_s - t_previous_s) * (-f_D.dot(m.v));
    if (m.v.norm() <= v_eps) {
      allowed_deficit_j += (t_s - t_previous_s) * std::abs(f_D.dot(m.v));
    } else {
      allowed_deficit_j = 0.0;
    }
    t_previous_s = t_s;
    ASSERT_TRUE(observer.Apply(t_s, m.v, &f_D).ok()) << n;
    if (observer.alpha_ns_per_m() > 0.0) ++damped_ticks;
    ASSERT_GE(observer.corrected_energy_j(), -allowed_deficit_j - 1e-15) << n;
    ASSERT_LE(observer.alpha_ns_per_m(), 1e4);
  }
  EXPECT_NEAR(uncorrected_j, -2.0 * b * 0.01 * 0.01 * 4.0 * M_PI * M_PI, 1e-15);
  EXPECT_GT(damped_ticks, 1900);
}

TEST(PassivityObserverTest, CorrectedForceIsResaturatedAndTheEnergyCountsWhatWasSent) {
  PassivityObserver observer(WithAlphaMax(1000.0));
  // ΔT = 1 s so that a slow active tick leaves a 1 mJ deficit
  Eigen::Vector3d f_D(2.0, 0, 0);
  ASSERT_TRUE(observer.Apply(0.0, Eigen::Vector3d(0.0005, 0, 0), &f_D).ok());
  f_D = Eigen::Vector3d(2.0, 0, 0);
  ASSERT_TRUE(observer.Apply(1.0, Eigen::Vector3d(0.0005, 0, 0), &f_D).ok());  // below v_eps
  EXPECT_NEAR(observer.corrected_energy_j(), -1e-3, 1e-18);
  // α = 1e-3 / (1 · 0.002²) = 250: F = (0, 3.3, 0) − 250·(−0.002, 0, 0) = (0.5, 3.3, 0),
  // |F| = √11.14 > 3.3 → capped at 3.3 along (0.5, 3.3, 0)
  const Eigen::Vector3d v_D(-0.002, 0, 0);
  f_D = Eigen::Vector3d(0, 3.3, 0);
  EXPECT_EQ(observer.Apply(2.0, v_D, &f_D).code, StatusCode::kLimited);
  EXPECT_NEAR(observer.alpha_ns_per_m(), 250.0, 1e-10);
  EXPECT_NEAR(f_D.norm(), 3.3, 1e-15);
  EXPECT_LE(f_D.norm(), 3.3);
  const Eigen::Vector3d expected = Eigen::Vector3d(0.5, 3.3, 0) * (3.3 / std::sqrt(11.14));
  EXPECT_LT((f_D - expected).cwiseAbs().maxCoeff(), 1e-15);
  // only ΔT·(−(F_out − F)·v) = 0.002·F_out,x was dissipated, not the full 1 mJ
  const double corrected_j = -1e-3 + 0.002 * expected.x();
  EXPECT_NEAR(observer.corrected_energy_j(), corrected_j, 1e-17);
  // and the observer carries exactly that into the next tick (no power: F ⟂ v)
  f_D = Eigen::Vector3d(0, 1.0, 0);
  observer.Apply(3.0, v_D, &f_D);
  EXPECT_NEAR(observer.energy_j(), corrected_j, 1e-17);
}

TEST(PassivityObserverTest, IncomingForceAboveTheCapIsSaturatedFirst) {
  PassivityObserver observer;
  Eigen::Vector3d f_D(0, -30.0, 40.0);  // 50 N
  EXPECT_EQ(observer.Apply(0.0, Eigen::Vector3d::Zero(), &f_D).code, StatusCode::kLimited);
  EXPECT_LT((f_D - Eigen::Vector3d(0, -1.98, 2.64)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(PassivityObserverTest, RejectsNonFiniteInputWithZeroForceAndKeepsItsState) {
  PassivityObserver observer(WithAlphaMax(100.0));
  const Eigen::Vector3d v_D(0.1, 0, 0);
  Eigen::Vector3d f_D(0.5, 0, 0);
  ASSERT_TRUE(observer.Apply(0.0, v_D, &f_D).ok());
  for (const double bad : {kNaN, kInf, -kInf}) {
    for (int k = 0; k < 7; ++k) {
      double t_s = 0.0005;
      Eigen::Vector3d v = v_D, f(0.5, 0, 0);
      if (k == 0) t_s = bad;
      if (k >= 1 && k <= 3) v[k - 1] = bad;
      if (k >= 4) f[k - 4] = bad;
      SCOPED_TRACE(k);
      EXPECT_EQ(observer.Apply(t_s, v, &f).code, StatusCode::kNonFiniteInput);
      EXPECT_EQ(f, Eigen::Vector3d::Zero());
    }
  }
  EXPECT_EQ(observer.Apply(0.001, v_D, nullptr).code, StatusCode::kFailed);
  // the next good tick integrates from t = 0 as if nothing happened
  f_D = Eigen::Vector3d(0.5, 0, 0);
  ASSERT_TRUE(observer.Apply(0.001, v_D, &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), -5e-5, 1e-17);
}

TEST(PassivityObserverTest, RejectsTimeThatDoesNotAdvanceAndImpossibleSpeeds) {
  PassivityObserver observer;
  const Eigen::Vector3d v_D(0.1, 0, 0);
  Eigen::Vector3d f_D(-0.5, 0, 0);
  ASSERT_TRUE(observer.Apply(1.0, v_D, &f_D).ok());
  f_D = Eigen::Vector3d(-0.5, 0, 0);
  EXPECT_EQ(observer.Apply(1.0, v_D, &f_D).code, StatusCode::kFailed);
  EXPECT_EQ(f_D, Eigen::Vector3d::Zero());
  f_D = Eigen::Vector3d(-0.5, 0, 0);
  EXPECT_EQ(observer.Apply(0.5, v_D, &f_D).code, StatusCode::kFailed);
  EXPECT_EQ(f_D, Eigen::Vector3d::Zero());
  f_D = Eigen::Vector3d(-0.5, 0, 0);
  EXPECT_EQ(observer.Apply(1.001, Eigen::Vector3d(0, 10.5, 0), &f_D).code, StatusCode::kFailed);
  EXPECT_EQ(f_D, Eigen::Vector3d::Zero());
  EXPECT_EQ(observer.energy_j(), 0.0);
  // still integrating from t = 1: 1e-3 · 0.05 W
  f_D = Eigen::Vector3d(-0.5, 0, 0);
  ASSERT_TRUE(observer.Apply(1.001, v_D, &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), 5e-5, 1e-16);
}

TEST(PassivityObserverTest, AGapLongerThanMaxGapIsNotIntegrated) {
  PassivityObserver observer;  // max_gap_s = 1
  const Eigen::Vector3d v_D(0.1, 0, 0);
  Eigen::Vector3d f_D(-0.5, 0, 0);
  ASSERT_TRUE(observer.Apply(0.0, v_D, &f_D).ok());
  ASSERT_TRUE(observer.Apply(0.001, v_D, &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), 5e-5, 1e-17);
  f_D = Eigen::Vector3d(0.5, 0, 0);  // active, but over a 5 s pause: not observed
  EXPECT_EQ(observer.Apply(5.001, v_D, &f_D).code, StatusCode::kStaleInput);
  EXPECT_EQ(f_D, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_NEAR(observer.energy_j(), 5e-5, 1e-17);
  EXPECT_EQ(observer.alpha_ns_per_m(), 0.0);
  // observation resumes from t = 5.001
  ASSERT_TRUE(observer.Apply(5.002, v_D, &f_D).ok());
  EXPECT_NEAR(observer.energy_j(), 0.0, 1e-15);
  observer.Reset();
  EXPECT_EQ(observer.energy_j(), 0.0);
  EXPECT_EQ(observer.corrected_energy_j(), 0.0);
}

double RandomValue(std::mt19937_64& rng, double typical) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(0.0, 308.0);
  switch (kind(rng)) {
    case 0:
      return 0.0;
    case 1:
      return std::copysign(std::pow(10.0, exponent(rng)), unit(rng));
    case 2:
      return unit(rng) * 1e-300;
    case 3: {
      std::uniform_int_distribution<int> which(0, 19);
      const int w = which(rng);
      return w == 0 ? kNaN : w == 1 ? kInf : w == 2 ? -kInf : unit(rng) * typical;
    }
    default:
      return unit(rng) * typical;
  }
}

TEST(PassivityObserverTest, PropertyOutputIsFiniteAndWithinTheCapForAnyInput) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> step(-0.0005, 0.003);  // some steps go back
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PassivityObserverParams params;
  params.alpha_max_ns_per_m = 50.0;
  PassivityObserver observer(params);
  double t_s = 0.0;
  int damped = 0, accepted = 0;
  for (int k = 0; k < 1000; ++k) {
    t_s += unit(rng) < 0.01 ? 2.0 : step(rng);  // occasional pauses beyond max_gap_s
    Eigen::Vector3d v_D, f_D;
    for (int i = 0; i < 3; ++i) {
      v_D[i] = RandomValue(rng, 0.5);
      f_D[i] = RandomValue(rng, 5.0);
    }
    const Status status = observer.Apply(unit(rng) < 0.02 ? kNaN : t_s, v_D, &f_D);
    SCOPED_TRACE(k);
    ASSERT_TRUE(f_D.allFinite());
    ASSERT_LE(f_D.norm(), params.max_force_n);
    ASSERT_TRUE(std::isfinite(observer.energy_j()));
    ASSERT_TRUE(std::isfinite(observer.corrected_energy_j()));
    ASSERT_GE(observer.alpha_ns_per_m(), 0.0);
    ASSERT_LE(observer.alpha_ns_per_m(), params.alpha_max_ns_per_m);
    if (status.ok() || status.code == StatusCode::kLimited) ++accepted;
    if (observer.alpha_ns_per_m() > 0.0) ++damped;
  }
  // the sample reaches the observer and the controller (560 and 48 ticks with this seed)
  EXPECT_GT(accepted, 300);
  EXPECT_GT(damped, 20);
}

TEST(PassivityObserverTest, ApplyDoesNotAllocate) {
  PassivityObserver observer;
  Status status;
  const testing::AllocationCounter counter;
  for (int n = 0; n < 100; ++n) {
    const Motion m = SineMotion(0.001 * n);
    Eigen::Vector3d f_D = 3.0 * m.v;
    status = observer.Apply(0.001 * n, m.v, &f_D);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(status.ok());
}

}  // namespace
}  // namespace teleop
