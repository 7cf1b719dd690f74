// InteractionMetrics on synthetic tick sequences with known answers: the energy of a constant
// force and velocity (and PassivityObserver's own count of it), a linear spring's stiffness, a
// known delay of the rendered force, the oscillation of an alternating force, and NaN for what did
// not happen. Also AddFigures: a group is never split.
#include "app/run/interaction_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "app/run/figure_catalog.h"
#include "core/haptics/passivity_observer.h"

namespace teleop::app {
namespace {

constexpr double kHz = 1000.0;
constexpr double kDt = 1.0 / kHz;
constexpr double kPi = 3.14159265358979323846;

InteractionMetricsConfig Config(double force_scale = 1.0, double deadband_m = 0.0) {
  InteractionMetricsConfig c;
  c.haptic_hz = kHz;
  c.force_scale = force_scale;
  c.deadband_m = deadband_m;
  return c;
}

InteractionTick Free() {
  InteractionTick k;
  k.dt_s = kDt;
  return k;
}

// a contact tick: force `s` on the robot (along +Z_B), `f` sent to the stylus (along +Y_D)
InteractionTick Contact(double s, double f) {
  InteractionTick k = Free();
  k.in_contact = true;
  k.f_contact_B = Eigen::Vector3d(0, 0, s);
  k.f_D = Eigen::Vector3d(0, f, 0);
  return k;
}

double Value(const InteractionMetrics& m, const std::string& name) {
  return FigureValue(m.Finish(), name);
}

TEST(InteractionMetricsTest, NothingHappenedIsNotMeasured) {
  InteractionMetrics empty(Config());
  for (const std::string& name : InteractionMetrics::FigureNames()) {
    EXPECT_TRUE(std::isnan(Value(empty, name))) << name;
  }
  // free motion without force: no energy, and nothing about contact
  InteractionMetrics free(Config());
  for (int n = 0; n < 1000; ++n) free.Add(Free());
  const Figures figures = free.Finish();
  ASSERT_EQ(figures.size(), InteractionMetrics::FigureNames().size());
  EXPECT_EQ(FigureValue(figures, "haptics.energy_j"), 0.0);
  EXPECT_EQ(FigureValue(figures, "haptics.min_energy_j"), 0.0);
  for (const char* name :
       {"contact.force_oscillation_n", "feedback.rendered_stiffness_n_per_m",
        "feedback.transparency", "feedback.saturated_fraction", "feedback.force_lag_s"}) {
    EXPECT_TRUE(std::isnan(FigureValue(figures, name))) << name;
  }
}

TEST(InteractionMetricsTest, AForceAlongTheMotionGeneratesEnergyAndAgainstItAbsorbsIt) {
  // 1 s of 2 N along the stylus's 0.1 m/s: the device does 0.2 J of work on the hand
  InteractionMetrics active(Config());
  for (int n = 0; n < 1000; ++n) {
    InteractionTick k = Free();
    k.f_D = Eigen::Vector3d(2.0, 0, 0);
    k.v_D = Eigen::Vector3d(0.1, 0, 0);
    active.Add(k);
  }
  EXPECT_NEAR(Value(active, "haptics.energy_j"), -0.2, 1e-12);
  EXPECT_NEAR(Value(active, "haptics.min_energy_j"), -0.2, 1e-12);

  // a damper, −B·v, only absorbs: B·v²·t = 3 · 0.01 · 1 = 0.03 J, and the running value never dips
  InteractionMetrics damper(Config());
  for (int n = 0; n < 1000; ++n) {
    InteractionTick k = Free();
    k.v_D = Eigen::Vector3d(0, 0.06, -0.08);
    k.f_D = -3.0 * k.v_D;
    damper.Add(k);
  }
  EXPECT_NEAR(Value(damper, "haptics.energy_j"), 0.03, 1e-12);
  EXPECT_EQ(Value(damper, "haptics.min_energy_j"), 0.0);

  // an ideal spring pressed in and released: what it stored comes back, the minimum stays 0
  InteractionMetrics spring(Config());
  const double k_n_per_m = 200.0;
  for (int n = 0; n < 2000; ++n) {
    const double t = n * kDt;
    InteractionTick k = Free();
    k.v_D = Eigen::Vector3d(0, 0, n < 1000 ? 0.01 : -0.01);  // in for 1 s, out for 1 s
    const double x = n < 1000 ? 0.01 * (t + kDt) : 0.01 * (2.0 - t - kDt);    // after the move
    k.f_D = Eigen::Vector3d(0, 0, -k_n_per_m * (x - 0.5 * k.v_D.z() * kDt));  // midpoint rule
    spring.Add(k);
  }
  EXPECT_NEAR(Value(spring, "haptics.energy_j"), 0.0, 1e-12);
  EXPECT_GE(Value(spring, "haptics.min_energy_j"), -1e-15);
}

TEST(InteractionMetricsTest, TheEnergyIsThePassivityObserversCorrectedEnergy) {
  // the observer (Hannaford & Ryu 2002) corrects a force that pushes along the motion; what it
  // sends, integrated here, is what it says it let through
  PassivityObserverParams params;
  params.alpha_max_ns_per_m = 5.0;
  PassivityObserver observer(params);
  InteractionMetrics metrics(Config());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 3000; ++n) {
    const double t = n * kDt;
    InteractionTick k = Free();
    k.v_D = Eigen::Vector3d(0.05 * std::sin(3.0 * t), 0.02 * std::cos(5.0 * t), 0.01 * u(rng));
    Eigen::Vector3d f =
        n == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(40.0 * k.v_D.x(), u(rng), -0.5 + u(rng));
    ASSERT_NE(observer.Apply(t, k.v_D, &f).code, StatusCode::kFailed);
    k.f_D = f;
    metrics.Add(k);
  }
  EXPECT_LT(observer.corrected_energy_j(), 0.0);  // it did not manage all of it (α capped)
  EXPECT_NEAR(Value(metrics, "haptics.energy_j"), observer.corrected_energy_j(), 1e-12);
}

TEST(InteractionMetricsTest, ALinearSpringRendersItsStiffnessAndTransparency) {
  // robot side: K = 400 N/m beyond a 3 mm deadband, force scale 2 (the stylus gets half)
  const double k_n_per_m = 400.0, deadband = 0.003, scale = 2.0;
  InteractionMetrics metrics(Config(scale, deadband));
  // the ticks inside the deadband (x = 0, no force) are on the same line
  for (int n = 0; n < 1000; ++n) {
    const double e = 0.001 + 0.02 * n / 999.0;  // 1 mm (inside the deadband) to 21 mm
    InteractionTick k = Contact(0.0, k_n_per_m * std::max(0.0, e - deadband) / scale);
    k.p_ref_B = Eigen::Vector3d(0.4, 0.0, 0.1);
    k.p_actual_B = k.p_ref_B + e * Eigen::Vector3d(0.6, 0.0, 0.8);
    // the box pushes back with 0.8 × the rendered force
    k.f_contact_B = Eigen::Vector3d(0, 0, 0.8 * scale * k.f_D.norm());
    if (n % 10 == 5) k.rendering = false;  // stale or clutched: left out
    metrics.Add(k);
  }
  // saturated ticks far out: counted in the fraction, left out of the fit
  for (int n = 0; n < 100; ++n) {
    InteractionTick k = Contact(10.0, 3.3);
    k.p_actual_B = Eigen::Vector3d(0.0, 0.0, 0.05);
    k.saturated = true;
    metrics.Add(k);
  }
  const Figures figures = metrics.Finish();
  EXPECT_NEAR(FigureValue(figures, "feedback.rendered_stiffness_n_per_m"), 400.0, 1e-9);
  EXPECT_NEAR(FigureValue(figures, "feedback.transparency"), 1.0 / 0.8, 1e-12);
  EXPECT_NEAR(FigureValue(figures, "feedback.saturated_fraction"), 100.0 / 1000.0, 1e-15);
}

TEST(InteractionMetricsTest, AStiffnessNeedsAPenetrationThatVaries) {
  InteractionMetrics metrics(Config());
  for (int n = 0; n < 500; ++n) {
    InteractionTick k = Contact(2.0, 1.0);
    k.p_actual_B = Eigen::Vector3d(0, 0, 0.005);  // always 5 mm
    metrics.Add(k);
  }
  EXPECT_TRUE(std::isnan(Value(metrics, "feedback.rendered_stiffness_n_per_m")));
  EXPECT_NEAR(Value(metrics, "feedback.transparency"), 0.5, 1e-15);
  EXPECT_EQ(Value(metrics, "feedback.saturated_fraction"), 0.0);
}

TEST(InteractionMetricsTest, TheForceLagIsTheKnownDelay) {
  // a contact force 2 + sin over 4 s; the stylus gets 0.3 × it 37 ms later
  const int delay = 37;
  auto contact = [](int n) { return n < 0 ? 0.0 : 2.0 + std::sin(2.0 * kPi * 1.3 * n * kDt); };
  InteractionMetrics metrics(Config(2.0));
  for (int n = 0; n < 4000; ++n) metrics.Add(Contact(contact(n), 0.3 * contact(n - delay)));
  EXPECT_NEAR(Value(metrics, "feedback.force_lag_s"), 0.037, 1e-12);

  // a rendered force that leads is at lag 0; one beyond 250 ms at the end of the search
  InteractionMetrics leading(Config());
  for (int n = 0; n < 4000; ++n) leading.Add(Contact(contact(n), contact(n + 20)));
  EXPECT_EQ(Value(leading, "feedback.force_lag_s"), 0.0);
  InteractionMetrics late(Config());
  for (int n = 0; n < 4000; ++n) late.Add(Contact(contact(n), contact(n - 300)));
  EXPECT_NEAR(Value(late, "feedback.force_lag_s"), 0.25, 1e-12);

  // a contact with no rendered force has no lag
  InteractionMetrics silent(Config());
  for (int n = 0; n < 100; ++n) silent.Add(Contact(1.0, 0.0));
  EXPECT_TRUE(std::isnan(Value(silent, "feedback.force_lag_s")));
}

TEST(InteractionMetricsTest, TheStreamingLagEqualsTheCorrelationOverTheStoredRun) {
  // a press with noise and a gap: brute force over the stored signals, every lag
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> a, b;
  for (int n = 0; n < 3000; ++n) {
    const double t = n * kDt;
    const double press = t < 0.5 || (t > 1.4 && t < 1.6) ? 0.0 : 3.0 * std::sin(kPi * t / 3.0);
    a.push_back(std::max(0.0, press + (press > 0 ? noise(rng) : 0.0)));
  }
  for (int n = 0; n < 3000; ++n) b.push_back(n < 60 ? 0.1 : 0.45 * a[n - 60] + 0.02);
  InteractionMetrics metrics(Config());
  for (int n = 0; n < 3000; ++n) {
    InteractionTick k = Contact(a[n], b[n]);
    k.in_contact = a[n] > 0.0;
    metrics.Add(k);
  }
  double best = -1.0, lag = -1.0;
  for (int l = 0; l <= 250; ++l) {
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (int n = l; n < 3000; ++n) {
      ab += a[n - l] * b[n];
      aa += a[n - l] * a[n - l];
      bb += b[n] * b[n];
    }
    if (ab / std::sqrt(aa * bb) > best) {
      best = ab / std::sqrt(aa * bb);
      lag = l * kDt;
    }
  }
  EXPECT_NEAR(lag, 0.060, 1e-12);
  EXPECT_NEAR(Value(metrics, "feedback.force_lag_s"), lag, 1e-12);
}

TEST(InteractionMetricsTest, TheOscillationIsTheDepartureFromTheCentredAverage) {
  // a constant and a linearly rising contact force do not oscillate
  InteractionMetrics steady(Config());
  InteractionMetrics rising(Config());
  for (int n = 0; n < 1000; ++n) {
    steady.Add(Contact(4.0, 1.0));
    rising.Add(Contact(0.5 + 10.0 * n * kDt, 1.0));
  }
  EXPECT_EQ(Value(steady, "contact.force_oscillation_n"), 0.0);
  EXPECT_NEAR(Value(rising, "contact.force_oscillation_n"), 0.0, 1e-12);

  // 5 ± 1 N alternating every tick: the 51 ticks around one hold 25 of its kind and 26 of the
  // other, so the average is 5 ∓ 1/51 and the departure always ±(1 + 1/51) = ±52/51 N
  InteractionMetrics chatter(Config());
  for (int n = 0; n < 1000; ++n) chatter.Add(Contact(n % 2 ? 6.0 : 4.0, 1.0));
  EXPECT_NEAR(Value(chatter, "contact.force_oscillation_n"), 52.0 / 51.0, 1e-12);

  // only contact ticks count; free ticks (zero force) still enter the average: a tick of 5 N
  // alone in free space departs from its average by 5 − 5/51 = 250/51 N
  InteractionMetrics tap(Config());
  for (int n = 0; n < 200; ++n) tap.Add(n == 100 ? Contact(5.0, 0.0) : Free());
  EXPECT_NEAR(Value(tap, "contact.force_oscillation_n"), 250.0 / 51.0, 1e-12);
  // at the ends of the run the window is incomplete: those ticks do not count
  InteractionMetrics edge(Config());
  for (int n = 0; n < 200; ++n) edge.Add(n == 10 ? Contact(5.0, 0.0) : Free());
  EXPECT_TRUE(std::isnan(Value(edge, "contact.force_oscillation_n")));
}

TEST(InteractionMetricsTest, TheRingsFollowTheHapticRate) {
  // at 200 Hz: h = 5 ticks (a window of 11), lags up to 50 ticks of 5 ms
  InteractionMetricsConfig config = Config();
  config.haptic_hz = 200.0;
  InteractionMetrics chatter(config);
  auto contact = [](int n) { return n < 0 ? 0.0 : 2.0 + std::sin(2.0 * kPi * 0.7 * n / 200.0); };
  for (int n = 0; n < 1000; ++n) {
    InteractionTick k = Contact((n % 2 ? 6.0 : 4.0), 0.5 * contact(n - 9));
    k.dt_s = 1.0 / 200.0;
    chatter.Add(k);
  }
  EXPECT_NEAR(Value(chatter, "contact.force_oscillation_n"), 12.0 / 11.0, 1e-12);
  InteractionMetrics lagging(config);
  for (int n = 0; n < 1000; ++n) lagging.Add(Contact(contact(n), 0.5 * contact(n - 9)));
  EXPECT_NEAR(Value(lagging, "feedback.force_lag_s"), 0.045, 1e-12);
  config.haptic_hz = 0.0;
  EXPECT_THROW(InteractionMetrics{config}, std::invalid_argument);
}

TEST(AddFiguresTest, AFigureJoinsItsGroupAndANewGroupGoesLast) {
  Figures figures = {{"ticks", 1}, {"contact.a", 2}, {"contact.b", 3}, {"feedback.c", 4}};
  AddFigures({{"haptics.e", 5}, {"contact.x", 6}, {"feedback.y", 7}, {"haptics.f", 8}, {"z", 9}},
             &figures);
  const Figures expected = {{"ticks", 1},     {"contact.a", 2},  {"contact.b", 3},
                            {"contact.x", 6}, {"feedback.c", 4}, {"feedback.y", 7},
                            {"haptics.e", 5}, {"haptics.f", 8},  {"z", 9}};
  EXPECT_EQ(figures, expected);
  std::vector<std::string> names = {"a.x", "b.x"};
  AddFigureNames({"a.y", "c.x", "b.y"}, &names);
  EXPECT_EQ(names, (std::vector<std::string>{"a.x", "a.y", "b.x", "b.y", "c.x"}));
}

}  // namespace
}  // namespace teleop::app
