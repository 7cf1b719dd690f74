#include "app/study/slurm_launcher.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <regex>
#include <sstream>

#include "app/report/atomic_file.h"
#include "app/teleop_error.h"

extern char** environ;

namespace teleop::app {
namespace {

struct ProgramResult {
  bool started{false};
  int exit_code{-1};
  std::string output;  ///< stdout and stderr together
};

/// Runs `argv` (found on PATH), its stdout and stderr captured; stdin is /dev/null.
ProgramResult RunProgram(const std::vector<std::string>& argv) {
  ProgramResult result;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return result;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (error != 0) {
    ::close(fds[0]);
    return result;
  }
  result.started = true;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n > 0) {
      result.output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string Command(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + ShellQuote(a);
  return line;
}

/// The #SBATCH lines both scripts share: name, partition, time, memory, extras.
std::string CommonDirectives(const SlurmSpec& spec) {
  std::string text;
  if (!spec.partition.empty()) text += "#SBATCH --partition=" + spec.partition + "\n";
  if (!spec.time.empty()) text += "#SBATCH --time=" + spec.time + "\n";
  if (!spec.mem.empty()) text += "#SBATCH --mem=" + spec.mem + "\n";
  for (const std::string& extra : spec.extra_sbatch) text += "#SBATCH " + extra + "\n";
  return text;
}

/// sbatch --parsable prints "jobid" or "jobid;cluster".
std::string JobId(const std::string& output) {
  const std::string line = Trimmed(output.substr(0, output.find('\n')));
  const std::string id = line.substr(0, line.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) return "";
  return id;
}

/// Runs `sbatch ...` and returns its job id; with `wait` (sbatch --wait) also *exit_code, the
/// job's. Throws DeviceIoError if sbatch is missing or prints no job id.
std::string Submit(const std::vector<std::string>& argv, int* exit_code = nullptr) {
  const ProgramResult r = RunProgram(argv);
  if (!r.started) {
    throw DeviceIoError(
        "--launcher slurm: sbatch not found on PATH; Slurm's client commands are needed to "
        "submit (Debian slurm-client), with SLURM_CONF or /etc/slurm/slurm.conf naming the "
        "cluster");
  }
  const std::string id = JobId(r.output);
  // sbatch --wait exits with the job's code, so only a missing job id means it was refused
  if (id.empty() || (exit_code == nullptr && r.exit_code != 0)) {
    throw DeviceIoError("--launcher slurm: `" + Command(argv) + "` failed (exit " +
                        std::to_string(r.exit_code) + "): " + Trimmed(r.output));
  }
  if (exit_code != nullptr) *exit_code = r.exit_code;
  return id;
}

}  // namespace

std::string SlurmTimeError(const std::string& text) {
  // sbatch(1), --time: "minutes", "minutes:seconds", "hours:minutes:seconds", "days-hours",
  // "days-hours:minutes" and "days-hours:minutes:seconds"
  static const std::regex kTime(
      "[0-9]+|[0-9]+:[0-9]+|[0-9]+:[0-9]+:[0-9]+|[0-9]+-[0-9]+|[0-9]+-[0-9]+:[0-9]+|"
      "[0-9]+-[0-9]+:[0-9]+:[0-9]+");
  if (std::regex_match(text, kTime)) return "";
  return "expected a Slurm time limit (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS), got '" +
         text + "'";
}

std::string SlurmMemError(const std::string& text) {
  // sbatch(1), --mem: "size[units]", units K, M, G or T (default megabytes)
  if (std::regex_match(text, std::regex("[0-9]+[KMGT]?"))) return "";
  return "expected a memory size such as 2G or 500M, got '" + text + "'";
}

std::string SlurmPartitionError(const std::string& text) {
  if (!text.empty() && text.find_first_of(" \t\n") == std::string::npos) return "";
  return "expected a partition name (no spaces), got '" + text + "'";
}

std::string SbatchOptionError(const std::string& text) {
  if (text.rfind("-", 0) == 0 && text.find('\n') == std::string::npos) return "";
  return "expected an sbatch option on one line, e.g. \"--qos=short\"";
}

std::string ShellQuote(const std::string& text) {
  if (!text.empty() &&
      text.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,@"
                             "%+-") == std::string::npos) {
    return text;
  }
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

SlurmPlan PlanSlurm(const SlurmSubmission& s) {
  SlurmPlan plan;
  const std::size_t runs = std::max<std::size_t>(1, s.run_count);
  plan.runs_per_task = std::max<std::size_t>(1, static_cast<std::size_t>(s.spec.runs_per_task));
  const std::size_t max_tasks = std::max<std::size_t>(1, s.max_array_size);
  if ((runs + plan.runs_per_task - 1) / plan.runs_per_task > max_tasks) {
    plan.runs_per_task = (runs + max_tasks - 1) / max_tasks;
    plan.widened = true;
  }
  plan.tasks = (runs + plan.runs_per_task - 1) / plan.runs_per_task;
  plan.array_path = s.root + "/slurm/array.sbatch";
  plan.collect_path = s.root + "/slurm/collect.sbatch";
  const std::string logs = s.root + "/slurm/logs";
  const int cpus = std::max(1, s.spec.cpus_per_task);

  std::vector<std::string> sweep = {s.teleop, "sweep"};
  sweep.insert(sweep.end(), s.study_args.begin(), s.study_args.end());
  sweep.insert(sweep.end(), {"--out", s.root});
  const std::string tasks = std::to_string(plan.tasks);

  std::ostringstream array;
  array << "#!/bin/bash\n"
        << "#SBATCH --job-name=" << ShellQuote("teleop-" + s.study_name) << "\n"
        << "#SBATCH --array=0-" << plan.tasks - 1
        << (s.spec.max_parallel > 0 ? "%" + std::to_string(s.spec.max_parallel) : "") << "\n"
        << "#SBATCH --cpus-per-task=" << cpus << "\n"
        << "#SBATCH --output=" << logs << "/task-%A_%a.out\n"
        << CommonDirectives(s.spec) << "# Written by teleop sweep --launcher slurm for study "
        << s.study_name << ": task i of " << tasks << " runs shard i/" << tasks << " of its "
        << s.run_count << " runs (" << plan.runs_per_task
        << " at most) and records each, failed or not, in " << s.root << "/runs/.\n"
        << "exec " << Command(sweep) << " --shard \"${SLURM_ARRAY_TASK_ID}/" << tasks
        << "\" --jobs " << cpus;
  for (const std::string& a : s.task_args) array << " " << ShellQuote(a);
  array << " --quiet\n";
  plan.array_script = array.str();

  std::ostringstream collect;
  collect << "#!/bin/bash\n"
          << "#SBATCH --job-name=" << ShellQuote("teleop-" + s.study_name + "-collect") << "\n"
          << "#SBATCH --cpus-per-task=1\n"
          << "#SBATCH --output=" << logs << "/collect-%j.out\n"
          << CommonDirectives(s.spec) << "# Written by teleop sweep --launcher slurm for study "
          << s.study_name
          << ": after every task of the array has ended (afterany), merges the runs' records into\n"
          << "# results.csv and results.json and draws the plots; exits as a local study would.\n"
          << "exec " << Command(sweep) << " --collect\n";
  plan.collect_script = collect.str();
  return plan;
}

std::size_t QueryMaxArraySize() {
  const ProgramResult r = RunProgram({"scontrol", "show", "config"});
  if (!r.started || r.exit_code != 0) return 1001;
  std::smatch match;
  if (std::regex_search(r.output, match, std::regex("MaxArraySize\\s*=\\s*([0-9]+)"))) {
    const unsigned long n = std::stoul(match[1]);
    if (n >= 1) return n;
  }
  return 1001;
}

int SubmitToSlurm(const SlurmPlan& plan, bool dry_run, bool wait, std::ostream& out) {
  const std::string dir = plan.array_path.substr(0, plan.array_path.rfind('/'));
  CreateDirectories(dir + "/logs");
  WriteFileAtomically(plan.array_path, plan.array_script);
  WriteFileAtomically(plan.collect_path, plan.collect_script);
  if (plan.widened) {
    out << "slurm: " << plan.runs_per_task
        << " runs per task, so the array fits the cluster's MaxArraySize\n";
  }
  std::vector<std::string> array = {"sbatch", "--parsable", plan.array_path};
  std::vector<std::string> collect = {"sbatch", "--parsable", "--dependency=afterany:ARRAY_JOB_ID",
                                      plan.collect_path};
  if (wait) collect.insert(collect.begin() + 2, "--wait");
  if (dry_run) {
    out << "slurm: wrote " << plan.array_path << " (" << plan.tasks << " tasks) and "
        << plan.collect_path << "; to submit:\n"
        << "  " << Command(array) << "\n"
        << "  " << Command(collect) << "\n";
    return kExitOk;
  }
  const std::string array_id = Submit(array);
  collect[collect.size() - 2] = "--dependency=afterany:" + array_id;
  out << "slurm: submitted array job " << array_id << " (" << plan.tasks << " tasks)\n"
      << std::flush;
  if (!wait) {
    const std::string collect_id = Submit(collect);
    out << "slurm: submitted collect job " << collect_id << " (after the array); results when it "
        << "ends\n";
    return kExitOk;
  }
  out << "slurm: waiting for the collect job\n" << std::flush;
  int code = 0;
  const std::string collect_id = Submit(collect, &code);
  out << "slurm: collect job " << collect_id << " ended with exit code " << code << "\n";
  return code;
}

}  // namespace teleop::app
