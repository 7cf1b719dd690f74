#pragma once
/// The built `teleop` binary as a child process (TELEOP_BINARY, defined by the test's CMake
/// target): for tests that signal it, or that need it to be a program of its own (a Slurm job
/// runs the binary that submitted it).

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/temp_file.h"

namespace teleop::testing {

/// Starts `teleop args...` with stdout and stderr into <dir>/stdout and <dir>/stderr; `env`
/// (NAME=value entries) is added to the environment, replacing a variable of the same name.
inline pid_t SpawnTeleop(const std::vector<std::string>& args, const std::string& dir,
                         const std::vector<std::string>& env = {}) {
  std::filesystem::create_directories(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open((dir + "/stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open((dir + "/stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    for (const std::string& e : env) {
      const std::size_t eq = e.find('=');
      setenv(e.substr(0, eq).c_str(), e.substr(eq + 1).c_str(), 1);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(TELEOP_BINARY));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(TELEOP_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

/// Its exit code, or 1000 + the signal that killed it.
inline int WaitForExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

struct ChildResult {
  int code;
  std::string out, err;
};

/// Runs `teleop args...` to its end.
inline ChildResult RunTeleopBinary(const std::vector<std::string>& args, const std::string& dir,
                                   const std::vector<std::string>& env = {}) {
  const int code = WaitForExit(SpawnTeleop(args, dir, env));
  return {code, ReadWholeFile(dir + "/stdout"), ReadWholeFile(dir + "/stderr")};
}

}  // namespace teleop::testing
