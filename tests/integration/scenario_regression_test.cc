// Scenario regressions: the shipped scenario files run headless in the real pipeline and
// simulation, judged on their summaries and logs. Any MuJoCo warning fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/io/time_series_csv.h"
#include "app/model/source_tree.h"
#include "app/run/figure_catalog.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/udp_receiver.h"

namespace teleop::app {
namespace {

std::string ScenarioPath(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/" + name + ".yaml";
}

std::string OutDir(const std::string& name) { return ::testing::TempDir() + "/regression/" + name; }

RunResult RunShipped(const std::string& name, const std::string& out_name = "",
                     const std::vector<std::string>& overrides = {}) {
  testing::MujocoWarningGuard guard;
  RunOptions options;
  options.out_dir = OutDir(out_name.empty() ? name : out_name);
  options.plots = name == "box_press" && out_name.empty();  // one run draws, the rest need not
  const RunResult result = RunScenario(LoadScenario(ScenarioPath(name), overrides), options);
  EXPECT_TRUE(guard.Warnings().empty()) << guard.Warnings().front();
  return result;
}

double Figure(const RunResult& r, const std::string& name) { return FigureValue(r.figures, name); }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TimeSeriesCsv ReadLog(const std::string& dir) {
  TimeSeriesCsv log;
  EXPECT_EQ(ReadTimeSeriesCsv(dir + "/log.csv", &log), "");
  return log;
}

TEST(ScenarioRegressionTest, FreeMotionNeverTouchesAndFeelsNothing) {
  const RunResult r = RunShipped("free_motion");
  EXPECT_EQ(Figure(r, "contact.ticks"), 0.0);
  EXPECT_LT(Figure(r, "feedback.free_space_rms_n"), 0.05);
  // the original raw-target law would have dragged on the hand
  EXPECT_GT(Figure(r, "feedback.raw_free_space_rms_n"), 0.5);
  EXPECT_TRUE(r.all_expectations_met);
}

TEST(ScenarioRegressionTest, BoxPressFeelsTheBoxWithinLimits) {
  const RunResult r = RunShipped("box_press");
  const double first_contact = Figure(r, "contact.first_contact_s");
  ASSERT_TRUE(std::isfinite(first_contact)) << "no contact with the box";
  EXPECT_LT(Figure(r, "feedback.rise_after_contact_s"), 0.05);
  EXPECT_LT(Figure(r, "feedback.free_space_rms_n"), 0.05);
  EXPECT_LT(Figure(r, "feedback.final_n"), 0.01);  // back to zero after the retreat

  // tick by tick from the log: never above the device limit, nothing before contact
  const TimeSeriesCsv log = ReadLog(r.out_dir);
  const int fx = log.Column("feedback/x"), fy = log.Column("feedback/y"),
            fz = log.Column("feedback/z");
  const int in = log.Column("contact/in");
  ASSERT_GE(fx, 0);
  double max_force = 0.0, before_contact = 0.0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    const double f = Eigen::Vector3d(log.at(k, fx), log.at(k, fy), log.at(k, fz)).norm();
    max_force = std::max(max_force, f);
    if (log.at(k, log.t_column) < first_contact) before_contact = std::max(before_contact, f);
    ASSERT_TRUE(log.at(k, in) == 0.0 || log.at(k, in) == 1.0);
  }
  EXPECT_LE(max_force, 3.3);
  EXPECT_GT(max_force, 0.5);
  EXPECT_LT(before_contact, 0.05);
  EXPECT_TRUE(r.all_expectations_met);
  // and the run drew its plots
  for (const char* plot : {"tracking.png", "tracking_error.png", "force.png", "joints.png"}) {
    EXPECT_GT(std::filesystem::file_size(r.out_dir + "/plots/" + plot), 1000u) << plot;
  }
}

TEST(ScenarioRegressionTest, SeikoPressRealisesTheTargetForceWithinLimitsAndInEquilibrium) {
  const RunResult r = RunShipped("seiko_press");
  EXPECT_TRUE(r.all_expectations_met);
  EXPECT_LT(Figure(r, "seiko.max_residual_n_m"), 1e-6);  // issue 6 bar
  EXPECT_LE(Figure(r, "seiko.steady_force_excess_n"), 0.0);
  EXPECT_GE(Figure(r, "seiko.steady_ticks"), 1000.0);

  // tick by tick from the log: the 0 → 5 N → 0 ramp, torques within 0.65 × the URDF effort
  // (URDF effort limits: 10, 20, 15, 2, 5, 1 N·m — models/vx300s/vx300s.urdf)
  const TimeSeriesCsv log = ReadLog(r.out_dir);
  const int target = log.Column("seiko/target_n"), measured = log.Column("seiko/measured_n");
  const int lambda_z = log.Column("seiko/lambda/z"), contact = log.Column("seiko/contact");
  ASSERT_GE(target, 0);
  ASSERT_GE(log.Column("seiko/lambda/x"), 0);
  const char* joints[] = {"waist",        "shoulder",    "elbow",
                          "forearm_roll", "wrist_angle", "wrist_rotate"};
  const double effort[] = {10, 20, 15, 2, 5, 1};
  double peak = 0.0, peak_t = 0.0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    for (int j = 0; j < 6; ++j) {
      const int c = log.Column(std::string("seiko/tau/") + joints[j]);
      ASSERT_GE(c, 0);
      ASSERT_LE(std::abs(log.at(k, c)), 0.65 * effort[j] + 1e-9) << joints[j] << " tick " << k;
    }
    ASSERT_GE(log.at(k, lambda_z), -1e-9);  // the box only pushes
    if (log.at(k, target) > peak) {
      peak = log.at(k, target);
      peak_t = log.at(k, log.t_column);
    }
  }
  EXPECT_NEAR(peak, 5.0, 1e-9);
  EXPECT_EQ(log.at(0, target), 0.0);
  EXPECT_EQ(log.at(log.rows() - 1, target), 0.0);
  EXPECT_EQ(log.at(log.rows() - 1, contact), 0.0);  // released at the end
  // one second into the plateau the box pushes back with 5 N (bar: 10 % or 0.3 N)
  const std::size_t k_hold = static_cast<std::size_t>((peak_t + 1.0) * 1000.0);
  ASSERT_LT(k_hold, log.rows());
  EXPECT_NEAR(log.at(k_hold, measured), 5.0, 0.3);
}

// the energy into the device from the log: Σ −f_D·v·dt with v the filtered stylus's difference
// quotient, the velocity the pipeline uses (core/pipeline.cc, step 2); one row per tick
double LogEnergy(const TimeSeriesCsv& log) {
  const int p[] = {log.Column("stylus_filtered/x"), log.Column("stylus_filtered/y"),
                   log.Column("stylus_filtered/z")};
  const int f[] = {log.Column("feedback/x"), log.Column("feedback/y"), log.Column("feedback/z")};
  double energy = 0.0;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    const double dt = log.at(k, log.t_column) - log.at(k - 1, log.t_column);
    for (int i = 0; i < 3; ++i) energy -= log.at(k, f[i]) * (log.at(k, p[i]) - log.at(k - 1, p[i]));
    EXPECT_NEAR(dt, 1e-3, 1e-12);
  }
  return energy;
}

TEST(ScenarioRegressionTest, PressesRenderTheCouplingsStiffnessLateAndNotPassively) {
  for (const std::string name : {"box_press", "seiko_press"}) {
    SCOPED_TRACE(name);
    const RunResult r = RunShipped(name, name + "_interaction");
    // the unsaturated contact ticks (the onset and the release) render the coupling's spring,
    // haptics.stiffness_n_per_m = 400 N/m, within 10 %; the cap holds most of the contact
    EXPECT_NEAR(Figure(r, "feedback.rendered_stiffness_n_per_m"), 400.0, 40.0);
    EXPECT_GT(Figure(r, "feedback.saturated_fraction"), 0.7);
    EXPECT_LT(Figure(r, "feedback.saturated_fraction"), 0.95);
    // the box pushes harder than the hand feels (the deadband and the 3.3 N cap)
    EXPECT_GT(Figure(r, "feedback.transparency"), 0.2);
    EXPECT_LT(Figure(r, "feedback.transparency"), 0.6);
    // the rendered force follows the contact force by tens of milliseconds
    EXPECT_GE(Figure(r, "feedback.force_lag_s"), 0.04);
    EXPECT_LE(Figure(r, "feedback.force_lag_s"), 0.1);
    // a lagging spring gives back more on the release than it took on the press
    const double energy = Figure(r, "haptics.energy_j");
    EXPECT_LT(Figure(r, "haptics.min_energy_j"), -0.01);
    EXPECT_GT(Figure(r, "haptics.min_energy_j"), -0.1);
    EXPECT_LE(Figure(r, "haptics.min_energy_j"), energy);
    EXPECT_NEAR(energy, LogEnergy(ReadLog(r.out_dir)), 1e-9);
    // the touch's step dominates the oscillation; the held press itself is steady
    EXPECT_GT(Figure(r, "contact.force_oscillation_n"), 0.0);
    EXPECT_LT(Figure(r, "contact.force_oscillation_n"), 0.5);
    // summary.json nests every group once, the new figures inside their groups
    const std::string summary = Slurp(r.out_dir + "/summary.json");
    for (const char* group : {"\"contact\": {", "\"feedback\": {", "\"haptics\": {"}) {
      const std::size_t at = summary.find(group);
      EXPECT_NE(at, std::string::npos) << group;
      EXPECT_EQ(summary.find(group, at + 1), std::string::npos) << group;
    }
    // in the catalog's order
    const std::vector<std::string>& catalog = FigureCatalog();
    auto next = catalog.begin();
    for (const auto& [figure, value] : r.figures) {
      next = std::find(next, catalog.end(), figure);
      ASSERT_NE(next, catalog.end()) << figure << " out of the catalog's order";
    }
  }
  // without contact only the energy is measured
  const RunResult free = RunShipped("free_motion", "free_motion_interaction");
  EXPECT_EQ(Figure(free, "haptics.energy_j"), 0.0);  // no force in free space
  for (const char* name :
       {"contact.force_oscillation_n", "feedback.rendered_stiffness_n_per_m",
        "feedback.transparency", "feedback.saturated_fraction", "feedback.force_lag_s"}) {
    EXPECT_TRUE(std::isnan(Figure(free, name))) << name;
  }
}

TEST(ScenarioRegressionTest, WithoutDampingTheSpringIsRenderedExactlyAndTheRawLawIsPassive) {
  // what departs from K on the presses is the coupling's damping
  const RunResult undamped =
      RunShipped("box_press", "box_press_undamped", {"haptics.damping_ns_per_m=0"});
  EXPECT_NEAR(Figure(undamped, "feedback.rendered_stiffness_n_per_m"), 400.0, 1e-6);
  // a spring to the target itself (no reference moving on its own) never gives energy back net
  const RunResult raw = RunShipped("box_press", "box_press_raw", {"haptics.reference=raw"});
  EXPECT_GE(Figure(raw, "haptics.min_energy_j"), -1e-12);
  EXPECT_GT(Figure(raw, "haptics.energy_j"), 0.1);
}

TEST(ScenarioRegressionTest, SeikoInFreeSpaceTracksLikeTheResolvedRateIk) {
  const RunResult rrmc = RunShipped("free_motion", "free_motion_rrmc");
  const RunResult seiko = RunShipped("free_motion", "free_motion_seiko", {"ik.solver=seiko"});
  EXPECT_EQ(Figure(seiko, "contact.ticks"), 0.0);
  EXPECT_EQ(Figure(seiko, "seiko.contact_s"), 0.0);
  EXPECT_LT(Figure(seiko, "seiko.max_residual_n_m"), 1e-6);
  // the servo profile's lag dominates both; SEIKO stays within a millimetre of RRMC
  EXPECT_NEAR(Figure(seiko, "tracking.rmse_m"), Figure(rrmc, "tracking.rmse_m"), 1e-3);
  EXPECT_LT(Figure(seiko, "feedback.free_space_rms_n"), 0.05);
}

TEST(ScenarioRegressionTest, SameScenarioTwiceGivesAByteIdenticalLog) {
  const RunResult a = RunShipped("box_press", "box_press_a");
  const RunResult b = RunShipped("box_press", "box_press_b");
  const std::string log_a = Slurp(a.out_dir + "/log.csv");
  EXPECT_GT(log_a.size(), 100000u);
  EXPECT_TRUE(log_a == Slurp(b.out_dir + "/log.csv"));
}

TEST(ScenarioRegressionTest, RrmcCircleTracksWithinAMillimetre) {
  const RunResult r = RunShipped("rrmc_circle");
  EXPECT_LT(Figure(r, "tracking.rmse_after_1s_m"), 0.001);
  ASSERT_EQ(r.variants.size(), 1u);
  EXPECT_EQ(r.variants[0].first, "original_40hz");
  // the original 40 Hz / 0.15 s settings track worse, but still within a few millimetres
  const double original = FigureValue(r.variants[0].second, "tracking.rmse_after_1s_m");
  EXPECT_GT(original, Figure(r, "tracking.rmse_after_1s_m"));
  EXPECT_LT(original, 0.005);
  // a variant has the interaction figures too
  EXPECT_TRUE(std::isfinite(FigureValue(r.variants[0].second, "haptics.min_energy_j")));
}

TEST(ScenarioRegressionTest, TremorIsFilteredWithLittleLag) {
  const RunResult r = RunShipped("tremor_filtering");
  EXPECT_LT(Figure(r, "filter.filtered_jitter_m"), 0.5 * Figure(r, "filter.raw_jitter_m"));
  EXPECT_LT(Figure(r, "filter.lag_s"), 0.1);
  EXPECT_TRUE(r.all_expectations_met);
}

TEST(ScenarioRegressionTest, RecordedReplayReadsTheRecordingSampleForSample) {
  const RunResult r = RunShipped("recorded_replay");
  EXPECT_TRUE(r.all_expectations_met);
  TimeSeriesCsv trace;
  ASSERT_EQ(ReadTimeSeriesCsv(SourceTreeRoot() + "/scenarios/traces/press_demo.csv", &trace), "");
  const TimeSeriesCsv log = ReadLog(r.out_dir);
  ASSERT_EQ(log.rows(), trace.rows());
  const int sx = log.Column("stylus/x"), sy = log.Column("stylus/y"), sz = log.Column("stylus/z");
  for (std::size_t k = 0; k < log.rows(); ++k) {
    ASSERT_EQ(log.at(k, sx), trace.at(k, trace.Column("x")));
    ASSERT_EQ(log.at(k, sy), trace.at(k, trace.Column("y")));
    ASSERT_EQ(log.at(k, sz), trace.at(k, trace.Column("z")));
  }
}

TEST(ScenarioRegressionTest, OutputsAreCompleteAndTheResolvedScenarioReloads) {
  const RunResult r = RunShipped("free_motion", "free_motion_outputs");
  for (const char* file : {"log.csv", "run.mcap", "summary.json", "scenario.resolved.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(r.out_dir + "/" + file)) << file;
    EXPECT_FALSE(std::filesystem::exists(r.out_dir + "/" + file + ".partial")) << file;
  }
  const std::string summary = Slurp(r.out_dir + "/summary.json");
  for (const char* key : {"\"scenario\": \"free_motion\"", "\"real_time_factor\"", "\"tracking\"",
                          "\"contact\"", "\"feedback\"", "\"timing\"", "\"expectations\""}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  }
  const std::string resolved = Slurp(r.out_dir + "/scenario.resolved.yaml");
  const Scenario reloaded = LoadScenario(r.out_dir + "/scenario.resolved.yaml");
  EXPECT_EQ(ResolvedYaml(reloaded), resolved);
}

TEST(ScenarioRegressionTest, AFailedRunLeavesTheEarlierResultAsItWas) {
  // a first, good run fills the directory; a second one that fails must neither leave its own
  // outputs nor delete the earlier, complete result
  RunShipped("free_motion", "failing");
  const std::string dir = OutDir("failing");
  ASSERT_TRUE(std::filesystem::exists(dir + "/summary.json"));
  const std::string summary = Slurp(dir + "/summary.json"), log = Slurp(dir + "/log.csv");
  Scenario scenario = LoadScenario(ScenarioPath("free_motion"));
  scenario.robot.backend = RobotBackendKind::kHardware;  // no arm at this path: fails after the
  scenario.robot.port = dir + "/no_such_tty";           // output directory is set up
  RunOptions options;
  options.out_dir = dir;
  options.plots = false;
  EXPECT_ANY_THROW(RunScenario(scenario, options));
  EXPECT_EQ(Slurp(dir + "/summary.json"), summary);
  EXPECT_EQ(Slurp(dir + "/log.csv"), log);
  for (const char* file : {"log.csv", "run.mcap", "summary.json", "scenario.resolved.yaml"}) {
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + file + ".partial")) << file;
  }
}

TEST(ScenarioRegressionTest, AFailedRunRemovesTheOutputFolderItCreated) {
  Scenario scenario = LoadScenario(ScenarioPath("free_motion"));
  scenario.robot.backend = RobotBackendKind::kHardware;
  const std::string parent = OutDir("created_by_a_failed_run");
  scenario.robot.port = ::testing::TempDir() + "/no_such_tty";
  RunOptions options;
  options.out_dir = parent + "/nested/out";
  options.plots = false;
  EXPECT_ANY_THROW(RunScenario(scenario, options));
  EXPECT_FALSE(std::filesystem::exists(parent));
}

TEST(ScenarioRegressionTest, RecordTraceCreatesItsParentFoldersAndReplays) {
  RunOptions options;
  options.write_outputs = false;
  options.trace_path = OutDir("trace_parents") + "/a/b/trace.csv";
  RunScenario(LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.2"}), options);
  TimeSeriesCsv trace;
  ASSERT_EQ(ReadTimeSeriesCsv(options.trace_path, &trace), "");
  EXPECT_EQ(trace.rows(), 200u);
}

TEST(ScenarioRegressionTest, ARunRemovesTheEarlierOutputsItDoesNotProduce) {
  const std::string dir = OutDir("stale_plots");
  RunOptions options;
  options.out_dir = dir;
  options.plots = true;
  RunScenario(LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.3"}), options);
  ASSERT_TRUE(std::filesystem::exists(dir + "/plots/force.png"));
  options.plots = false;
  RunScenario(LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.3"}), options);
  EXPECT_FALSE(std::filesystem::exists(dir + "/plots/force.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
}

TEST(ScenarioRegressionTest, LiveTelemetryArrivesOnLoopbackWhileTheRunGoesOn) {
  testing::Receiver receiver;
  RunOptions options;
  options.write_outputs = false;
  options.telemetry_url = receiver.url();
  options.telemetry_every = 10;
  const RunResult r =
      RunScenario(LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.1"}), options);
  EXPECT_EQ(FigureValue(r.figures, "telemetry.sent"), 10.0);  // 100 ticks, one in ten
  const std::string first = receiver.Receive();
  EXPECT_EQ(first.rfind("{\"timestamp\":0,\"stylus\":{\"x\":", 0), 0u) << first;
  EXPECT_NE(first.find("\"q\":{\"waist\":"), std::string::npos) << first;
  EXPECT_EQ(receiver.Receive().rfind("{\"timestamp\":0.01,", 0), 0u);
}

}  // namespace
}  // namespace teleop::app
