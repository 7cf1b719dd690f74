#include "app/report/gnuplot.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace teleop::app {
namespace {

constexpr const char* kGnuplot = "gnuplot";
constexpr const char* kMarker = "teleop-plot: ";
constexpr const char* kDrawnMarker = "teleop-plot-drawn: ";
// the nice value every gnuplot runs at (at least): on this 2-core machine box_press's plots took
// 24.3 % of a whole run at gnuplot's default of 0 and 21.3 % at 10 (medians of 25 alternating
// whole runs of each), the run's loop and writers keeping the CPU gnuplot's start and drawing
// would take from them
constexpr int kGnuplotNice = 10;

// the last 12 bytes of every complete PNG: the empty IEND chunk (length 0, "IEND", its CRC)
bool EndsAsPng(const std::string& path) {
  static constexpr unsigned char kIend[12] = {0,   0,   0,    0,    'I',  'E',
                                              'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return false;
  unsigned char tail[12];
  const bool read = std::fseek(file, -12, SEEK_END) == 0 && std::fread(tail, 1, 12, file) == 12;
  std::fclose(file);
  return read && std::memcmp(tail, kIend, 12) == 0;
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// gnuplot's messages, each once, without its echo of the failing command, the caret under it
// and the "line 0: " that every line read from stdin gets (echoes start "gnuplot>", "multiplot>")
std::string GnuplotMessage(const std::string& output) {
  constexpr const char* kStdinLine = "line 0: ";
  std::string message, previous;
  std::size_t start = 0;
  while (start < output.size()) {
    std::size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    std::string line = Trim(output.substr(start, end - start));
    start = end + 1;
    if (line.rfind(kStdinLine, 0) == 0) line.erase(0, std::strlen(kStdinLine));
    if (line.empty() || line == previous || line.rfind(kMarker, 0) == 0 ||
        line.rfind(kDrawnMarker, 0) == 0 || line.rfind("gnuplot>", 0) == 0 ||
        line.rfind("multiplot>", 0) == 0 || line.find_first_not_of("^ ") == std::string::npos) {
      continue;
    }
    message += (message.empty() ? "" : "; ") + line;
    previous = line;
  }
  return message.empty() ? "no message" : message;
}

}  // namespace

std::string GnuplotQuoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

std::string GnuplotNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

std::string GnuplotFileMarker(const std::string& file) {
  return "print " + GnuplotQuoted(kMarker + file) + "\n";
}

std::string GnuplotDrawnLine(const std::string& file) { return kDrawnMarker + file; }

namespace {

// the file of the last marker in `output` (`file` before any), and `output` without the markers
std::pair<std::string, std::string> SplitMarkers(const std::string& output, std::string file) {
  std::string rest;
  for (std::size_t start = 0; start < output.size();) {
    std::size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(start, end - start);
    if (line.rfind(kMarker, 0) == 0) {
      file = line.substr(std::strlen(kMarker));
      // a marker names the file gnuplot writes, "<plot>.partial": the error names the plot
      if (file.size() > std::strlen(kPartialSuffix) &&
          file.compare(file.size() - std::strlen(kPartialSuffix), std::string::npos,
                       kPartialSuffix) == 0) {
        file.erase(file.size() - std::strlen(kPartialSuffix));
      }
    } else {
      rest += line + (end < output.size() ? "\n" : "");
    }
    start = end + 1;
  }
  return {file, rest};
}

}  // namespace

std::string GnuplotPngTerminal(int width_px, int height_px) {
  return "set encoding utf8\nset terminal pngcairo noenhanced size " + std::to_string(width_px) +
         "," + std::to_string(height_px) + " font 'Sans,10'\n";
}

const std::string& GnuplotPngLibrary() {
  static const std::string library = [] {
    std::error_code error;
    const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error) return std::string();
    const std::string path = (executable.parent_path() / "libteleop_gnuplot_png.so").string();
    if (path.find_first_of(" :") != std::string::npos) return std::string();
    return std::filesystem::is_regular_file(path, error) ? path : std::string();
  }();
  return library;
}

namespace {

// the environment gnuplot starts with: this process's, with `png_library` first in LD_PRELOAD
std::vector<std::string> GnuplotEnvironment(const std::string& png_library) {
  constexpr const char* kPreload = "LD_PRELOAD=";
  std::vector<std::string> variables;
  std::string preload = png_library;
  for (char** variable = environ; *variable != nullptr; ++variable) {
    if (std::strncmp(*variable, kPreload, std::strlen(kPreload)) == 0) {
      const char* others = *variable + std::strlen(kPreload);
      if (*others != '\0') preload += (preload.empty() ? "" : ":") + std::string(others);
    } else {
      variables.emplace_back(*variable);
    }
  }
  if (!preload.empty()) variables.push_back(kPreload + preload);
  return variables;
}

}  // namespace

// stdin, stdout and stderr are one socket: writing with MSG_NOSIGNAL cannot raise SIGPIPE if
// gnuplot dies early, and polling the one descriptor cannot deadlock on a full pipe.
GnuplotProcess::GnuplotProcess(std::string file, const std::string& preamble,
                               const std::string& png_library)
    : file_(std::move(file)) {
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    error_ = std::string("cannot run gnuplot (socketpair: ") + std::strerror(errno) + ")";
    return;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  for (int target = 0; target <= 2; ++target) {
    posix_spawn_file_actions_adddup2(&actions, fds[1], target);
  }
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  std::vector<std::string> environment = GnuplotEnvironment(png_library);
  std::vector<char*> envp;
  for (std::string& variable : environment) envp.push_back(variable.data());
  envp.push_back(nullptr);
  const int spawn_error = posix_spawnp(&pid_, kGnuplot, &actions, nullptr, argv, envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (spawn_error != 0) {
    close(fds[0]);
    pid_ = -1;
    error_ = std::string("cannot run gnuplot (") + std::strerror(spawn_error) +
             "); expected gnuplot on PATH (Debian package gnuplot-nox, scripts/setup.sh)";
    return;
  }
  // gnuplot yields the CPU to the process that draws with it: on a busy machine the run's loop
  // and its writers come first (a lower priority only; a failure leaves gnuplot as it is)
  if (getpriority(PRIO_PROCESS, static_cast<id_t>(pid_)) < kGnuplotNice) {
    setpriority(PRIO_PROCESS, static_cast<id_t>(pid_), kGnuplotNice);
  }
  fd_ = fds[0];
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
  Send(preamble);
}

GnuplotProcess::~GnuplotProcess() {
  if (fd_ >= 0) close(fd_);
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void GnuplotProcess::Send(const std::string& text) {
  if (fd_ < 0 || stdin_closed_) return;
  pending_ += text;
  // what the socket takes now; Finish sends the rest
  while (!pending_.empty()) {
    const ssize_t n = send(fd_, pending_.data(), pending_.size(), MSG_NOSIGNAL);
    if (n <= 0) break;
    pending_.erase(0, static_cast<std::size_t>(n));
  }
}

bool GnuplotProcess::Pump(const std::string& line, const std::function<bool()>& cancelled) {
  for (;;) {
    // a complete line printed since the last search: `line` found, or searched past
    for (std::size_t end;
         !line.empty() && (end = output_.find('\n', searched_)) != std::string::npos;) {
      const bool found = output_.compare(searched_, end - searched_, line) == 0;
      searched_ = end + 1;
      if (found) return true;
    }
    // while awaiting a line, stdin stays open once all is sent; for the end it is closed then
    const bool sending = !stdin_closed_ && (!pending_.empty() || line.empty());
    pollfd p{fd_, static_cast<short>(POLLIN | (sending ? POLLOUT : 0)), 0};
    const int ready = poll(&p, 1, cancelled ? 20 : -1);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (cancelled && cancelled()) {
      kill(pid_, SIGKILL);
      close(fd_);
      fd_ = -1;
      int status = 0;
      while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      pid_ = -1;
      throw PlotsCancelled(SplitMarkers(output_, file_).first + ": cancelled");
    }
    if (ready == 0) continue;
    if (sending && (p.revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t n = pending_.empty()
                            ? 0
                            : send(fd_, pending_.data(), pending_.size(), MSG_NOSIGNAL);
      if (n > 0) pending_.erase(0, static_cast<std::size_t>(n));
      // gnuplot is gone (EPIPE): stop writing, its exit status tells the rest
      if (n < 0 && errno != EAGAIN && errno != EINTR) pending_.clear();
      if (pending_.empty() && line.empty()) {
        shutdown(fd_, SHUT_WR);
        stdin_closed_ = true;
      }
    }
    if (p.revents & (POLLIN | POLLERR | POLLHUP)) {
      char buffer[4096];
      const ssize_t n = read(fd_, buffer, sizeof(buffer));
      if (n > 0) {
        output_.append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        return false;
      }
    }
  }
}

std::string GnuplotProcess::Reap() {
  close(fd_);
  fd_ = -1;
  const auto [failed, rest] = SplitMarkers(output_, file_);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) {
      pid_ = -1;
      throw OutputError(failed + ": gnuplot lost (" + std::strerror(errno) + ")");
    }
  }
  pid_ = -1;
  if (WIFSIGNALED(status)) {
    throw OutputError(failed + ": gnuplot killed by signal " + std::to_string(WTERMSIG(status)) +
                      ": " + GnuplotMessage(rest));
  }
  if (WEXITSTATUS(status) != 0) {
    throw OutputError(failed + ": gnuplot failed (exit status " +
                      std::to_string(WEXITSTATUS(status)) + "): " + GnuplotMessage(rest));
  }
  return rest;
}

void GnuplotProcess::SendAndAwait(const std::string& text, const std::string& line,
                                  const std::function<bool()>& cancelled) {
  if (!error_.empty()) throw OutputError(file_ + ": " + error_);
  if (fd_ < 0 || stdin_closed_) throw std::logic_error("GnuplotProcess: awaited after Finish");
  pending_ += text;
  if (Pump(line, cancelled)) return;
  // gnuplot ended before printing the line: its exit status and messages say why
  Reap();
  throw OutputError(SplitMarkers(output_, file_).first + ": gnuplot ended before '" + line + "'");
}

std::string GnuplotProcess::Finish(const std::string& script,
                                   const std::function<bool()>& cancelled) {
  if (!error_.empty()) throw OutputError(file_ + ": " + error_);
  pending_ += script;
  Pump("", cancelled);
  return Reap();
}

std::string RunGnuplot(const std::string& script, const std::string& file,
                       const std::function<bool()>& cancelled) {
  return GnuplotProcess(file).Finish(script, cancelled);
}

void RenamePartialsIntoPlace(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    if (!std::filesystem::exists(path + kPartialSuffix)) {
      throw OutputError(path + ": gnuplot wrote nothing");
    }
    // gnuplot exits 0 when its output cannot be written (a full disk, a file-size limit): the
    // PNG is then cut short, without the IEND chunk that ends every PNG (RFC 2083, 4.1.4)
    if (path.size() > 4 && path.compare(path.size() - 4, 4, ".png") == 0 &&
        !EndsAsPng(path + kPartialSuffix)) {
      throw OutputError(path + ": write failed (gnuplot's PNG is cut short: is the disk full?)");
    }
  }
  for (const std::string& path : paths) {
    if (std::rename((path + kPartialSuffix).c_str(), path.c_str()) != 0) {
      throw OutputError(path + ": cannot rename into place (" + std::strerror(errno) + ")");
    }
  }
}

PartialFiles::~PartialFiles() {
  for (const std::string& path : paths_) std::remove(path.c_str());
}

}  // namespace teleop::app
