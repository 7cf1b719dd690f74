// Properties over seeded random scenarios: a shipped scenario's text with random --set overrides,
// every value drawn inside the loader's own ranges (app/scenario/scenario_loader.cc), loaded
// through LoadScenarioText and run for 1 s of simulated time through RunTicks with the figure
// sinks of a figures-only run (no files) and a sink of this test's own. Checked every tick: the
// pipeline's f_D is finite and |f_D| is within haptics.max_force_n (the coupling's contract,
// core/haptics/virtual_coupling.h) and the device's HapticDeviceSpec::max_force_n, so is the force
// the simulated stylus renders; every joint goal is finite and inside the chain's joint limits;
// no exception; after the run every summary figure is finite or NaN (written as null by
// app/report/json_writer.cc), never ±inf.
//
// 1000 scenarios in kShards test cases (so ctest -j spreads them); TELEOP_RANDOM_SCENARIOS=N runs
// N instead, TELEOP_RANDOM_SEED=k only seed k. A failure names the seed and writes the scenario
// (ResolvedYaml) to <test temp dir>/seed_<k>.yaml, which `teleop run` re-runs as is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/run/session.h"
#include "app/run/tick_sinks.h"
#include "app/scenario/scenario_loader.h"
#include "app/sources/simulated_stylus.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

constexpr int kShards = 10;
constexpr long kDefaultScenarios = 1000;
constexpr double kRelativeTolerance = 1e-9;

long EnvLong(const char* name, long fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::strtol(value, nullptr, 10) : fallback;
}

// draws of one scenario, written as the command line's --set assignments
class Draw {
 public:
  explicit Draw(unsigned seed) : rng_(seed) {}

  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  // log-uniform in [lo, hi], lo > 0: spreads stiffnesses and weights over their decades
  double LogUniform(double lo, double hi) { return std::exp(Uniform(std::log(lo), std::log(hi))); }
  int Integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool Coin(double p = 0.5) { return Uniform(0.0, 1.0) < p; }
  template <class T>
  const T& Pick(const std::vector<T>& choices) {
    return choices[static_cast<std::size_t>(Integer(0, static_cast<int>(choices.size()) - 1))];
  }

  void Set(const std::string& key, const std::string& value) { sets_.push_back(key + "=" + value); }
  void Set(const std::string& key, double value) { Set(key, Number(value)); }
  void SetBool(const std::string& key, bool value) { Set(key, value ? "true" : "false"); }
  void SetVector(const std::string& key, const std::vector<double>& v) {
    std::string text = "[";
    for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + Number(v[i]);
    Set(key, text + "]");
  }
  void SetPoint(const std::string& key, double half) {
    SetVector(key, {Uniform(-half, half), Uniform(-half, half), Uniform(-half, half)});
  }

  const std::vector<std::string>& sets() const { return sets_; }

 private:
  static std::string Number(double x) {
    char text[40];
    std::snprintf(text, sizeof(text), "%.17g", x);
    return text;
  }
  std::mt19937 rng_;
  std::vector<std::string> sets_;
};

// A shipped scenario the draws start from.
struct Base {
  std::string name, path, text;
  JointVector q_initial;
};

std::vector<Base> LoadBases() {
  std::vector<Base> bases;
  for (const char* name : {"box_press", "free_motion", "seiko_press"}) {
    const std::string path = SourceTreeRoot() + "/scenarios/" + name + ".yaml";
    bases.push_back({name, path, ReadScenarioFile(path), LoadScenario(path).robot.q_initial});
  }
  return bases;
}

// The shipped scenario and the overrides of `seed`.
struct RandomScenario {
  const Base* base;
  std::vector<std::string> sets;
};

RandomScenario DrawScenario(unsigned seed, const std::vector<Base>& bases) {
  Draw d(seed);
  RandomScenario r;
  r.base = &bases[static_cast<std::size_t>(d.Integer(0, static_cast<int>(bases.size()) - 1))];
  d.Set("duration_s", 1.0);
  d.Set("seed", std::to_string(d.Integer(0, 1 << 30)));
  d.Set("name", "random_" + std::to_string(seed));

  // rates: the haptic period a whole multiple of the physics step, commands at most haptic_hz
  const double haptic_hz = d.Pick<double>({250.0, 500.0, 1000.0});
  d.Set("rates.haptic_hz", haptic_hz);
  d.Set("rates.physics_dt_s", 1.0 / (haptic_hz * d.Integer(1, 2)));
  d.Set("rates.command_hz", d.Uniform(1.0, std::min(haptic_hz, 200.0)));
  d.Set("robot.settle_s", d.Uniform(0.0, 0.2));
  // the start pose: the scenario's, each joint moved by up to 0.25 rad (inside the joint limits
  // for every shipped pose)
  std::vector<double> q(6);
  for (int j = 0; j < 6; ++j) q[j] = r.base->q_initial[j] + d.Uniform(-0.25, 0.25);
  d.SetVector("robot.q_initial", q);

  // the stylus: a synthetic trace of any kind, with tremor, with or without the hand model
  const std::string m = "master.synthetic.";
  d.Set(m + "kind", d.Pick<std::string>({"hold", "line", "circle", "approach_and_press"}));
  for (const char* p : {"start_m", "end_m", "above_m", "press_m"}) d.SetPoint(m + p, 0.12);
  d.Set(m + "period_s", d.Uniform(0.1, 5.0));
  d.Set(m + "radius_m", d.Uniform(0.0, 0.1));
  d.Set(m + "frequency_hz", d.Uniform(0.0, 5.0));
  d.SetVector(m + "axis", {d.Uniform(0.1, 1.0), d.Uniform(-1.0, 1.0), d.Uniform(-1.0, 1.0)});
  d.Set(m + "start_delay_s", d.Uniform(0.0, 0.5));
  for (const char* p : {"approach_s", "descend_s", "ascend_s", "retreat_s"}) {
    d.Set(m + p, d.Uniform(0.02, 1.0));
  }
  d.Set(m + "hold_s", d.Uniform(0.0, 0.5));
  d.Set(m + "seed", std::to_string(d.Integer(0, 1 << 30)));
  d.Set(m + "tremor.amplitude_m", d.Uniform(0.0, 0.01));
  const double tremor_min = d.Uniform(0.5, 10.0);
  d.Set(m + "tremor.min_hz", tremor_min);
  d.Set(m + "tremor.max_hz", d.Uniform(tremor_min, 20.0));
  d.Set(m + "tremor.noise_m", d.Uniform(0.0, 0.002));
  d.Set("master.stale_after_s", d.Uniform(0.005, 0.5));
  d.SetBool("master.operator.enabled", d.Coin());
  d.Set("master.operator.mass_kg", d.Uniform(0.05, 1.0));
  d.Set("master.operator.stiffness_n_per_m", d.LogUniform(20.0, 2000.0));
  d.Set("master.operator.damping_ns_per_m", d.Uniform(0.0, 20.0));

  // mapping
  d.Set("mapping.scale", d.Uniform(0.5, 4.0));
  d.Set("mapping.rotation", d.Pick<std::string>({"touch_to_robot", "identity"}));
  d.SetPoint("mapping.offset_m", 0.5);
  d.Set("mapping.force_scale", d.LogUniform(0.1, 10.0));
  d.SetBool("mapping.map_orientation", d.Coin(0.3));
  d.SetVector("mapping.workspace_min_m",
              {d.Uniform(-2.0, 0.1), d.Uniform(-2.0, -0.1), d.Uniform(-2.0, 0.0)});
  d.SetVector("mapping.workspace_max_m",
              {d.Uniform(0.2, 2.0), d.Uniform(0.0, 2.0), d.Uniform(0.05, 2.0)});
  d.SetBool("mapping.anchor_at_start", d.Coin(0.8));

  // filter
  d.SetBool("filter.enabled", d.Coin(0.8));
  d.Set("filter.min_cutoff_hz", d.LogUniform(0.05, 20.0));
  d.Set("filter.beta", d.Uniform(0.0, 1.0));
  d.Set("filter.d_cutoff_hz", d.LogUniform(0.1, 20.0));
  d.Set("filter.mode", d.Pick<std::string>({"per_axis", "shared_cutoff"}));

  // ik: SEIKO is kept to the scenario that tunes it (a QP per tick costs ~10 rrmc ticks)
  d.Set("ik.feedback", d.Pick<std::string>({"model", "measured"}));
  d.SetBool("ik.position_only", d.Coin(0.3));
  d.Set("ik.k_t_per_s", d.Uniform(0.0, 100.0));
  d.Set("ik.k_r_per_s", d.Uniform(0.0, 100.0));
  d.Set("ik.damping", d.LogUniform(1e-4, 1.0));
  d.Set("ik.sigma_threshold", d.LogUniform(1e-3, 0.5));
  d.Set("ik.max_linear_m_per_s", d.LogUniform(0.01, 5.0));
  d.Set("ik.max_angular_rad_per_s", d.LogUniform(0.05, 10.0));
  d.SetBool("ik.gravity_compensation", d.Coin(0.8));
  d.SetBool("ik.velocity_compensation", d.Coin(0.3));
  if (r.base->name == "seiko_press") {
    const std::string s = "ik.seiko.";
    d.Set(s + "max_normal_force_n", d.Uniform(1.0, 50.0));
    d.Set(s + "force_rate_n_per_s", d.LogUniform(1.0, 200.0));
    d.Set(s + "torque_limit_fraction", d.Uniform(0.3, 1.0));
    d.Set(s + "friction_coefficient", d.Uniform(0.1, 1.5));
    d.Set(s + "onset_force_n", d.Uniform(0.05, 2.0));
    d.Set(s + "push_stiffness_n_per_m", d.LogUniform(50.0, 5000.0));
    d.Set(s + "push_deadband_m", d.Uniform(0.0, 0.01));
    d.Set(s + "max_target_force_n", d.Uniform(0.5, 10.0));
    d.Set(s + "release_margin_m", d.Uniform(0.0, 0.01));
    d.Set(s + "force_gain_per_s", d.Uniform(0.0, 20.0));
    d.Set(s + "max_force_correction_n", d.Uniform(0.0, 5.0));
  }

  // command stream
  const double moving = d.Coin(0.2) ? 0.0 : d.Uniform(0.0, 0.4);
  d.Set("command.moving_time_s", moving);
  d.Set("command.accel_time_s", d.Uniform(0.0, moving / 2.0));
  d.Set("command.stale_after_s", d.Uniform(0.02, 1.0));

  // haptics: the coupling over its whole range, passivity on or off
  d.Set("haptics.stiffness_n_per_m", d.Coin(0.1) ? 0.0 : d.LogUniform(1.0, 1e5));
  d.Set("haptics.deadband_m", d.Coin(0.2) ? 0.0 : d.LogUniform(1e-5, 0.1));
  d.Set("haptics.damping_ns_per_m", d.Uniform(0.0, 100.0));
  d.Set("haptics.max_force_n", d.Uniform(0.01, 3.3));  // at most the device's peak force
  d.Set("haptics.ramp_time_s", d.Coin(0.3) ? 0.0 : d.Uniform(0.0, 2.0));
  d.Set("haptics.reference", d.Pick<std::string>({"raw", "expected"}));
  d.SetBool("haptics.passivity.enabled", d.Coin(0.4));
  d.Set("haptics.passivity.alpha_max_ns_per_m", d.LogUniform(0.1, 1e4));
  d.Set("haptics.passivity.v_eps_m_per_s", d.Uniform(0.0, 0.5));

  // faults on the stylus link
  d.Set("faults.latency_s", d.Coin(0.4) ? 0.0 : d.Uniform(0.0, 0.2));
  d.Set("faults.jitter_s", d.Coin(0.4) ? 0.0 : d.Uniform(0.0, 0.05));
  d.Set("faults.drop_rate", d.Coin(0.4) ? 0.0 : d.Uniform(0.0, 1.0));
  d.Set("faults.noise_m", d.Coin(0.4) ? 0.0 : d.Uniform(0.0, 0.01));

  // the box: in front of the arm (clear of its base, x > 0.065 m), on or above the floor
  const double sx = d.Uniform(0.02, 0.3), sy = d.Uniform(0.02, 0.4), sz = d.Uniform(0.02, 0.3);
  d.SetVector("world.box.center_m", {d.Uniform(0.07 + sx / 2.0, 0.7), d.Uniform(-0.4, 0.4),
                                     sz / 2.0 + (d.Coin(0.7) ? 0.0 : d.Uniform(0.0, 0.2))});
  d.SetVector("world.box.size_m", {sx, sy, sz});
  if (d.Coin(0.5)) {
    d.Set("world.box.contact", "spring");
    d.Set("world.box.stiffness_n_per_m", d.LogUniform(100.0, 1e5));
    d.Set("world.box.damping_ns_per_m", d.Uniform(0.0, 200.0));
  }
  d.Set("world.box.friction", d.Uniform(0.0, 2.0));
  r.sets = d.sets();
  return r;
}

// The per-tick properties; the first violation is kept (later ticks are counted only).
class PropertySink final : public TickSink {
 public:
  PropertySink(Session& session, double max_force_n, const SimulatedStylus* stylus)
      : lower_(session.model().chain().lower_limits()),
        upper_(session.model().chain().upper_limits()),
        max_force_n_(max_force_n),
        device_max_n_(session.device().spec().max_force_n),
        stylus_(stylus) {}

  void OnTick(const TickView& tick) override {
    const PipelineOutput& out = *tick.out;
    const double f = out.f_D.norm();
    if (!out.f_D.allFinite()) {
      Violation(tick, "f_D is not finite");
    } else if (f > max_force_n_ * (1.0 + kRelativeTolerance) ||
               f > device_max_n_ * (1.0 + kRelativeTolerance)) {
      Violation(tick, "|f_D| = " + std::to_string(f) +
                          " N above haptics.max_force_n = " + std::to_string(max_force_n_) +
                          " N or the device's " + std::to_string(device_max_n_) + " N");
    }
    if (stylus_ != nullptr) {
      const double rendered = stylus_->force_D().norm();
      if (!stylus_->force_D().allFinite() ||
          rendered > device_max_n_ * (1.0 + kRelativeTolerance)) {
        Violation(tick, "rendered |f_D| = " + std::to_string(rendered) +
                            " N above the device's max_force_n = " + std::to_string(device_max_n_) +
                            " N");
      }
    }
    const JointVector& q = out.command.q_goal;
    for (int j = 0; j < q.size(); ++j) {
      if (!std::isfinite(q[j]) || q[j] < lower_[j] || q[j] > upper_[j]) {
        Violation(tick, "joint " + std::to_string(j) + " goal " + std::to_string(q[j]) +
                            " rad outside [" + std::to_string(lower_[j]) + ", " +
                            std::to_string(upper_[j]) + "]");
        break;
      }
    }
  }

  const std::string& first() const { return first_; }
  long violations() const { return violations_; }

 private:
  void Violation(const TickView& tick, const std::string& what) {
    if (violations_++ == 0) {
      first_ = "tick " + std::to_string(tick.index) + " (t = " + std::to_string(tick.t_s) +
               " s): " + what;
    }
  }

  JointVector lower_, upper_;
  double max_force_n_, device_max_n_;
  const SimulatedStylus* stylus_;
  std::string first_;
  long violations_{0};
};

// "" if every property held for `seed`, else what failed
std::string CheckSeed(unsigned seed, const std::vector<Base>& bases, std::string* yaml) {
  const RandomScenario drawn = DrawScenario(seed, bases);
  Scenario scenario;
  try {
    std::vector<SourcedOverride> sets;
    for (const std::string& s : drawn.sets) sets.push_back({s, "--set "});
    scenario = LoadScenarioText(drawn.base->path, drawn.base->text, sets);
  } catch (const std::exception& e) {
    std::string all;
    for (const std::string& s : drawn.sets) all += " --set '" + s + "'";
    return std::string("the generator drew a scenario the loader refuses: ") + e.what() +
           "\n  teleop run scenarios/" + drawn.base->name + ".yaml" + all;
  }
  *yaml = ResolvedYaml(scenario);
  try {
    const std::shared_ptr<const RigModel> model = RigModel::Build(scenario);
    Session session(model);
    const Scenario& s = model->scenario();
    PropertySink properties(session, s.haptics.coupling.max_force_n,
                            dynamic_cast<const SimulatedStylus*>(&session.device()));
    const RunReport report = RunFiguresOnly(&session, {&properties});
    if (properties.violations() > 0) {
      return std::to_string(properties.violations()) + " violations, the first at " +
             properties.first();
    }
    const long expected_ticks = std::lround(s.duration_s * s.rates.haptic_hz);
    if (report.ticks_run != expected_ticks) {
      return "ran " + std::to_string(report.ticks_run) + " ticks of " +
             std::to_string(expected_ticks);
    }
    for (const auto& [name, value] : report.figures) {
      if (std::isinf(value)) return "figure " + name + " = " + std::to_string(value);
    }
  } catch (const std::exception& e) {
    return std::string("exception: ") + e.what();
  }
  return "";
}

class RandomScenariosTest : public ::testing::TestWithParam<int> {};

TEST_P(RandomScenariosTest, PropertiesHoldOnEveryTick) {
  const std::vector<Base> bases = LoadBases();
  const long total = EnvLong("TELEOP_RANDOM_SCENARIOS", kDefaultScenarios);
  const long only = EnvLong("TELEOP_RANDOM_SEED", -1);
  const int shard = GetParam();
  long checked = 0;
  for (long seed = shard; seed < total; seed += kShards) {
    if (only >= 0 && seed != only) continue;
    std::string yaml;
    const std::string failure = CheckSeed(static_cast<unsigned>(seed), bases, &yaml);
    ++checked;
    if (failure.empty()) continue;
    const std::string file = yaml.empty() ? ""
                                          : teleop::testing::WriteTempFile(
                                                "seed_" + std::to_string(seed) + ".yaml", yaml);
    ADD_FAILURE() << "seed " << seed << ": " << failure
                  << (file.empty() ? "" : "\n  the scenario: " + file + "\n") << yaml;
  }
  if (only < 0) {
    EXPECT_GT(checked, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Shards, RandomScenariosTest, ::testing::Range(0, kShards));

}  // namespace
}  // namespace teleop::app
