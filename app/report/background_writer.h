#pragma once
/// BackgroundWriter: appends bytes to an open FILE* from a thread of its own, so that a paced
/// loop (a live run, a viewed run) never waits for the disk. A 1 MB stdio buffer flushed from
/// the loop stalls it for milliseconds at every flush; here the loop only copies its text into
/// an in-memory chunk and hands full chunks over under a short lock.
///
/// Contract
/// - One producer thread calls Append; Finish may be called from it afterwards (or the
///   destructor does). Append never performs I/O. It hands a full chunk over only if the lock is
///   free at once (try_lock: a real-time producer must not wait for a writer thread the
///   scheduler has put aside), else it goes on filling a longer chunk; it allocates only then or
///   while the writer is behind, and waits only when a chunk has grown to kMaxChunkGrowth times
///   its size or kMaxQueuedChunks (16 MB) are queued — a disk slower than the run itself (a run
///   at --speed max), where back-pressure is right and unbounded memory is not.
/// - The bytes reach the file in the order appended. Finish writes what is left, flushes the
///   stream and joins the thread; it returns false if any write failed (the rest is dropped
///   once one fails). The FILE* stays open and owned by the caller.
/// - With an Encoder, what reaches the file is each chunk as the encoder turns it into bytes, on
///   the writer thread: the producer may append raw numbers and leave their formatting to that
///   thread (CsvLogWriter). A chunk always holds whole Appends, so the encoder sees whole
///   records.

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace teleop::app {

class BackgroundWriter {
 public:
  /// Turns one chunk of appended bytes (whole Appends) into the bytes to write; runs on the
  /// writer thread. `written` is the encoder's to fill (cleared before each call).
  using Encoder =
      std::function<void(const std::vector<char>& appended, std::vector<char>* written)>;

  /// `encoder` null: the appended bytes are written as they are.
  explicit BackgroundWriter(std::FILE* file, Encoder encoder = nullptr);
  ~BackgroundWriter();
  BackgroundWriter(const BackgroundWriter&) = delete;
  BackgroundWriter& operator=(const BackgroundWriter&) = delete;

  void Append(const char* data, std::size_t size);
  /// Writes everything appended and stops the thread; false if a write failed. Idempotent.
  bool Finish();
  /// After a failed Finish: the errno of the first failed write (ENOSPC, EFBIG, ...).
  int error_number() const { return error_number_; }

 private:
  static constexpr std::size_t kChunkBytes = 256 * 1024;
  static constexpr std::size_t kMaxQueuedChunks = 64;
  static constexpr std::size_t kMaxChunkGrowth = 8;
  // queues the current chunk and takes a spare one; `lock` holds mutex_ and is released
  void HandOver(std::unique_lock<std::mutex>* lock);
  void WriteQueued();  // the writer thread

  std::FILE* file_;
  Encoder encoder_;
  std::vector<char> encoded_;  // the writer thread's
  std::vector<char> current_;  // the producer's chunk

  std::mutex mutex_;
  std::condition_variable queued_;   // the writer waits for a chunk
  std::condition_variable drained_;  // the producer waits for room
  std::deque<std::vector<char>> full_;   // guarded by mutex_
  std::vector<std::vector<char>> spare_;  // guarded by mutex_
  bool finishing_{false};                 // guarded by mutex_
  bool failed_{false};                    // guarded by mutex_
  int error_number_{0};                   // guarded by mutex_ (read after the join)
  bool finished_{false};                  // the producer's
  std::thread thread_;
};

}  // namespace teleop::app
