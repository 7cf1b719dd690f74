// The Slurm launcher against a real single-node Slurm cluster (tests/support/slurm_cluster.sh,
// started by the ctest fixture slurm_cluster, its slurm.conf compiled in as TELEOP_SLURM_CONF): a
// study submitted as a job array and a collect job gives the results the local launcher gives.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "app/model/source_tree.h"
#include "app/study/results_table.h"
#include "tests/support/child_teleop.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunTeleopBinary;

TEST(SlurmSweep, AStudyOnTheClusterGivesTheLocalLaunchersFigures) {
  ASSERT_TRUE(fs::exists(TELEOP_SLURM_CONF)) << "run through ctest (fixture slurm_cluster)";
  setenv("SLURM_CONF", TELEOP_SLURM_CONF, 1);  // sbatch and the jobs it submits read it
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/local");
  fs::remove_all(dir + "/slurm");
  const std::string study = testing::WriteTempFile("coupling.yaml",
                                                   "name: coupling\n"
                                                   "scenarios: " +
                                                       SourceTreeRoot() +
                                                       "/scenarios/box_press.yaml\n"
                                                       "grid:\n"
                                                       "  haptics.stiffness_n_per_m: [300, 600]\n"
                                                       "  faults.latency_s: [0, 0.03, 0.06]\n"
                                                       "slurm:\n"
                                                       "  runs_per_task: 2\n"
                                                       "  max_parallel: 2\n");
  const std::vector<std::string> common = {"sweep", study, "--set", "duration_s=3", "--quiet"};

  std::vector<std::string> local = common;
  local.insert(local.end(), {"--jobs", "2", "--out", dir + "/local"});
  const testing::ChildResult l = RunTeleopBinary(local, dir + "/local_run");
  ASSERT_TRUE(l.code == 0 || l.code == 1) << l.err;

  std::vector<std::string> slurm = common;
  slurm.insert(slurm.end(), {"--launcher", "slurm", "--wait", "--out", dir + "/slurm"});
  const testing::ChildResult s = RunTeleopBinary(slurm, dir + "/slurm_run");
  EXPECT_EQ(s.code, l.code) << s.out << s.err;
  EXPECT_NE(s.out.find("(3 tasks)"), std::string::npos) << s.out;

  const ResultsTable a = ReadResultsCsv(dir + "/local/results.csv");
  const ResultsTable b = ReadResultsCsv(dir + "/slurm/results.csv");
  ASSERT_EQ(a.runs.size(), 6u);
  ASSERT_EQ(b.runs.size(), 6u) << ReadWholeFile(dir + "/slurm/results.csv");
  EXPECT_EQ(a.figure_names, b.figure_names);
  EXPECT_EQ(a.varied_keys, b.varied_keys);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    const RunRecord& x = a.runs[i];
    const RunRecord& y = b.runs[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.varied, y.varied);
    EXPECT_EQ(x.status, y.status) << y.id << ": " << y.message;
    EXPECT_EQ(x.message, y.message);
    for (const NamedFigure& f : x.figures) {
      if (IsTimingFigure(f.name)) continue;
      const NamedFigure* g = y.Find(f.name);
      ASSERT_NE(g, nullptr) << f.name;
      EXPECT_EQ(f.value, g->value) << y.id << " " << f.name;
    }
  }
  // every task wrote its log; the collect job its own
  EXPECT_TRUE(fs::exists(dir + "/slurm/slurm/array.sbatch"));
  std::size_t task_logs = 0, collect_logs = 0;
  for (const auto& entry : fs::directory_iterator(dir + "/slurm/slurm/logs")) {
    const std::string name = entry.path().filename().string();
    task_logs += name.rfind("task-", 0) == 0;
    collect_logs += name.rfind("collect-", 0) == 0;
  }
  EXPECT_EQ(task_logs, 3u);
  EXPECT_EQ(collect_logs, 1u);
}

}  // namespace
}  // namespace teleop::app
