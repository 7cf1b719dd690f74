#include "app/report/background_writer.h"

#include <cerrno>
#include <cstring>
#include <utility>

namespace teleop::app {

BackgroundWriter::BackgroundWriter(std::FILE* file, Encoder encoder)
    : file_(file), encoder_(std::move(encoder)) {
  current_.reserve(kChunkBytes);
  thread_ = std::thread([this] { WriteQueued(); });
}

BackgroundWriter::~BackgroundWriter() { Finish(); }

void BackgroundWriter::Append(const char* data, std::size_t size) {
  if (current_.size() + size > kChunkBytes && !current_.empty()) {
    // the writer thread may hold the lock while the scheduler runs something else: a real-time
    // producer that waited for it would inherit that wait (priority inversion), so it tries and
    // goes on filling a longer chunk instead; only a chunk grown far past its size insists
    const bool insist = current_.size() + size > kMaxChunkGrowth * kChunkBytes;
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    if (insist) {
      lock.lock();
    } else {
      lock.try_lock();
    }
    if (lock.owns_lock()) HandOver(&lock);
  }
  current_.insert(current_.end(), data, data + size);
}

void BackgroundWriter::HandOver(std::unique_lock<std::mutex>* lock) {
  std::vector<char> next;
  drained_.wait(*lock, [this] { return full_.size() < kMaxQueuedChunks; });
  full_.push_back(std::move(current_));
  if (!spare_.empty()) {
    next = std::move(spare_.back());
    spare_.pop_back();
  }
  lock->unlock();
  queued_.notify_one();
  next.clear();
  if (next.capacity() < kChunkBytes) next.reserve(kChunkBytes);
  current_ = std::move(next);
}

void BackgroundWriter::WriteQueued() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    queued_.wait(lock, [this] { return !full_.empty() || finishing_; });
    if (full_.empty()) return;  // finishing, and nothing left
    std::vector<char> chunk = std::move(full_.front());
    full_.pop_front();
    const bool skip = failed_;
    lock.unlock();
    // encoded and written outside the lock: the producer can hand over meanwhile
    const std::vector<char>* out = &chunk;
    if (encoder_ && !skip) {
      encoded_.clear();
      encoder_(chunk, &encoded_);
      out = &encoded_;
    }
    const bool ok = skip || std::fwrite(out->data(), 1, out->size(), file_) == out->size();
    const int error = errno;
    lock.lock();
    if (!ok && !failed_) error_number_ = error;
    if (!ok) failed_ = true;
    spare_.push_back(std::move(chunk));
    drained_.notify_one();
  }
}

bool BackgroundWriter::Finish() {
  if (!finished_) {
    finished_ = true;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!current_.empty()) {
        HandOver(&lock);
        lock.lock();
      }
      finishing_ = true;
    }
    queued_.notify_one();
    thread_.join();
    if (std::fflush(file_) != 0 && !failed_) {
      error_number_ = errno;
      failed_ = true;
    }
  }
  return !failed_;
}

}  // namespace teleop::app
