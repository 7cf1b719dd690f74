#pragma once
/// VideoEncoder: H.264 / yuv420p MP4 through an ffmpeg process fed raw RGB frames on a pipe. A
/// writer thread drains a small queue into the pipe, so rendering the next frame overlaps with
/// encoding the previous ones; Push blocks only when the queue is full. The file is written as
/// "<path>.partial" and renamed on Finish(); destroyed unfinished, the encoder stops ffmpeg and
/// removes the partial file.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace teleop::app {

class VideoEncoder {
 public:
  /// Starts ffmpeg. Width and height must be even (yuv420p). Throws RenderError if ffmpeg cannot
  /// be started.
  VideoEncoder(std::string path, int width, int height, double fps);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// A buffer for the next frame: one the writer has finished with if there is one (so frames
  /// reuse a few buffers instead of allocating and faulting in a new one each), else an empty one.
  std::vector<unsigned char> TakeBuffer();
  /// Queues one frame of width·height·3 bytes, top row first; another size is
  /// std::invalid_argument.
  void Push(std::vector<unsigned char> frame);
  /// Flushes, waits for ffmpeg and renames the file into place. Throws RenderError if ffmpeg
  /// failed.
  void Finish();

  int frames() const { return frames_; }

 private:
  void WriterLoop();
  void Abort() noexcept;

  std::string path_;
  std::size_t frame_bytes_;
  int pipe_fd_{-1};
  int pid_{-1};
  int frames_{0};
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<unsigned char>> queue_;
  std::vector<std::vector<unsigned char>> spare_;  // written frames' buffers, for TakeBuffer
  bool closing_{false};
  bool write_failed_{false};
  bool finished_{false};
};

}  // namespace teleop::app
