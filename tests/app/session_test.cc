// RigModel and Session: one model, many runs. Sessions of one model start from the model's
// settled state and run byte-identically; a model holds the robot's table; the IK stage declares
// the SEIKO log columns.
#include "app/run/session.h"

#include <gtest/gtest.h>

#include "app/model/source_tree.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/run/tick_log.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

Scenario Shipped(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return LoadScenario(SourceTreeRoot() + "/scenarios/" + name + ".yaml", overrides);
}

// every log row of a run, in memory
class RowSink final : public TickSink {
 public:
  explicit RowSink(const TickLog& log) : log_(log) {}
  void OnTick(const TickView& tick) override {
    std::vector<double> row(log_.columns().size());
    log_.Fill(*tick.sample, *tick.robot, *tick.out, row.data());
    rows.push_back(std::move(row));
  }
  std::vector<std::vector<double>> rows;

 private:
  const TickLog& log_;
};

std::vector<std::vector<double>> Rows(const std::shared_ptr<const RigModel>& model) {
  Session session(model);
  const TickLog log(model->chain(), &session.pipeline().ik());
  RowSink rows(log);
  RunTicks(&session, {&rows});
  return rows.rows;
}

TEST(SessionTest, SessionsOfOneModelRunByteIdenticallyToAFreshModel) {
  const Scenario scenario = Shipped("box_press", {"duration_s=3"});
  const std::shared_ptr<const RigModel> model = RigModel::Build(scenario);
  const auto first = Rows(model);
  ASSERT_EQ(first.size(), 3000u);
  EXPECT_EQ(Rows(model), first);                      // the same model again
  EXPECT_EQ(Rows(RigModel::Build(scenario)), first);  // a model built anew
  // and the arm moved: this is not a run that holds still
  EXPECT_NE(first.front(), first.back());
}

TEST(SessionTest, ASessionStartsFromTheModelsSettledState) {
  const std::shared_ptr<const RigModel> model = RigModel::Build(Shipped("box_press"));
  Session session(model);
  const mjData& d = session.world()->data();
  ASSERT_EQ(model->settled().qpos.size(), static_cast<std::size_t>(model->mj_model()->nq));
  for (int i = 0; i < model->mj_model()->nq; ++i) EXPECT_EQ(d.qpos[i], model->settled().qpos[i]);
  EXPECT_EQ(d.time, 0.0);
  // settled under gravity: the shoulder sagged away from q_initial (models/vx300s/vx300s.xml)
  const Scenario& s = model->scenario();
  RobotState state;
  ASSERT_TRUE(session.robot().Read(0.0, &state).ok());
  EXPECT_GT(std::abs(state.q[1] - s.robot.q_initial[1]), 0.01);
  // the shared model is the one the world simulates, not a copy
  EXPECT_EQ(session.world()->shared_model(), model->mj_model());
}

TEST(SessionTest, TheModelHoldsTheRobotsTable) {
  const std::shared_ptr<const RigModel> model = RigModel::Build(Shipped("box_press"));
  const RobotTable& table = model->robot_table();
  ASSERT_EQ(table.joint_names.size(), 6u);
  EXPECT_EQ(table.joint_names[0], "waist");
  EXPECT_EQ(table.joint_names[5], "wrist_rotate");
  EXPECT_EQ(table.lower_rad, model->chain().lower_limits());
  // models/vx300s/vx300s.xml: 97.60 N·m/rad on the shoulder, 0.851 N·m·s/rad on the wrist rotate
  EXPECT_EQ(table.servo_stiffness_n_m_per_rad[1], 97.60);
  EXPECT_EQ(table.servo_damping_n_m_s_per_rad[5], 0.851);
  ASSERT_EQ(table.servos.size(), 9u);
  EXPECT_TRUE(table.servos[1].reverse);  // ID 2, the shoulder
  EXPECT_EQ(model->pipeline_config().servo_stiffness_n_m_per_rad,
            table.servo_stiffness_n_m_per_rad);
}

TEST(SessionTest, TheIkStageDeclaresItsLogColumns) {
  const auto rrmc = RigModel::Build(Shipped("free_motion", {"duration_s=0.1"}));
  const auto seiko = RigModel::Build(Shipped("free_motion", {"duration_s=0.1", "ik.solver=seiko"}));
  const std::vector<std::string>& base = rrmc->log_columns();
  const std::vector<std::string>& more = seiko->log_columns();
  ASSERT_EQ(more.size(), base.size() + 6 + 6 + 3 + 6);
  EXPECT_TRUE(std::equal(base.begin(), base.end(), more.begin()));
  EXPECT_EQ(more[base.size()], "seiko/q/waist");
  EXPECT_EQ(more.back(), "seiko/residual_n_m");
}

TEST(SessionTest, ARecordedTraceIsReadOnceAndShared) {
  const auto model = RigModel::Build(Shipped("recorded_replay", {"duration_s=0.5"}));
  ASSERT_NE(model->recorded_samples(), nullptr);
  const long uses = model->recorded_samples().use_count();
  {
    Session a(model), b(model);
    EXPECT_EQ(model->recorded_samples().use_count(), uses + 2);
  }
  EXPECT_EQ(model->recorded_samples().use_count(), uses);
}

}  // namespace
}  // namespace teleop::app
