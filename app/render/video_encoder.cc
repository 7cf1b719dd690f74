#include "app/render/video_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/render/osmesa_context.h"

extern char** environ;

namespace teleop::app {
namespace {

constexpr std::size_t kQueueFrames = 8;

}  // namespace

VideoEncoder::VideoEncoder(std::string path, int width, int height, double fps)
    : path_(std::move(path)), frame_bytes_(static_cast<std::size_t>(width) * height * 3) {
  if (width % 2 != 0 || height % 2 != 0) {
    throw RenderError("video size " + std::to_string(width) + "x" + std::to_string(height) +
                      " must be even for yuv420p");
  }
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw RenderError("cannot create a pipe to ffmpeg");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  const std::string partial = path_ + ".partial";
  // -xerror: ffmpeg 5.1 otherwise exits 0 when it cannot write the file's end ("Error writing
  // trailer": a full disk), leaving a video cut short
  const char* argv[] = {"ffmpeg",   "-hide_banner", "-loglevel",     "error",      "-y",
                        "-xerror",  "-f",           "rawvideo",      "-pix_fmt",   "rgb24",
                        "-s",       size.c_str(),   "-framerate",    rate.c_str(), "-i",
                        "pipe:0",   "-an",          "-c:v",          "libx264",    "-preset",
                        "veryfast", "-pix_fmt",     "yuv420p",       "-movflags",  "+faststart",
                        "-f",       "mp4",          partial.c_str(), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  pid_t pid = -1;
  const int error =
      posix_spawnp(&pid, "ffmpeg", &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (error != 0) {
    close(fds[1]);
    throw RenderError("cannot start ffmpeg (is it installed? scripts/setup.sh installs it)");
  }
  pid_ = pid;
  pipe_fd_ = fds[1];
  writer_ = std::thread(&VideoEncoder::WriterLoop, this);
}

VideoEncoder::~VideoEncoder() {
  if (!finished_) Abort();
}

void VideoEncoder::Push(std::vector<unsigned char> frame) {
  // ffmpeg reads a raw stream of fixed-size frames: one short frame would shift every later one
  if (frame.size() != frame_bytes_) {
    throw std::invalid_argument(path_ + ": a frame of " + std::to_string(frame.size()) +
                                " bytes, expected " + std::to_string(frame_bytes_));
  }
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < kQueueFrames || write_failed_; });
  if (write_failed_) throw RenderError(path_ + ": ffmpeg stopped reading frames");
  queue_.push_back(std::move(frame));
  ++frames_;
  changed_.notify_all();
}

std::vector<unsigned char> VideoEncoder::TakeBuffer() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (spare_.empty()) return {};
  std::vector<unsigned char> buffer = std::move(spare_.back());
  spare_.pop_back();
  return buffer;
}

void VideoEncoder::WriterLoop() {
  for (;;) {
    std::vector<unsigned char> frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
      changed_.notify_all();
    }
    // write the whole frame; a broken pipe means ffmpeg died
    std::size_t done = 0;
    while (done < frame.size()) {
      const ssize_t n = write(pipe_fd_, frame.data() + done, frame.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        write_failed_ = true;
        changed_.notify_all();
        return;
      }
      done += static_cast<std::size_t>(n);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (spare_.size() < kQueueFrames) spare_.push_back(std::move(frame));
  }
}

void VideoEncoder::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    changed_.notify_all();
  }
  writer_.join();
  close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  finished_ = true;
  const std::string partial = path_ + ".partial";
  if (write_failed_ || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(partial.c_str());
    throw RenderError(path_ + ": ffmpeg failed to encode the video");
  }
  if (std::rename(partial.c_str(), path_.c_str()) != 0) {
    std::remove(partial.c_str());
    throw RenderError(path_ + ": cannot rename the video into place");
  }
}

void VideoEncoder::Abort() noexcept {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    queue_.clear();
    changed_.notify_all();
  }
  if (pid_ > 0) kill(pid_, SIGTERM);
  if (writer_.joinable()) writer_.join();
  if (pipe_fd_ >= 0) close(pipe_fd_);
  if (pid_ > 0) {
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  finished_ = true;
  std::remove((path_ + ".partial").c_str());
}

}  // namespace teleop::app
