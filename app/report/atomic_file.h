#pragma once
/// A file that appears under its final name only when complete: written to "<path>.partial" and
/// renamed on Commit(). If the object is destroyed without Commit() (an error, an exception, an
/// interrupted run) the partial file is removed, so nothing half-written ever looks finished.

#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/teleop_error.h"

namespace teleop::app {

/// Creating, writing or renaming an output file failed; the message names the file.
class OutputError : public DeviceIoError {
 public:
  using DeviceIoError::DeviceIoError;
};

class AtomicFile {
 public:
  /// Opens "<path>.partial" for writing. Throws OutputError.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The open stream (large buffer; valid until Commit()).
  std::FILE* stream() { return file_; }
  void Write(const std::string& text);
  /// Flushes, closes and renames to the final path. Throws OutputError.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string partial_path_;
  std::FILE* file_{nullptr};
};

/// Writes `text` to `path` atomically (AtomicFile + Commit).
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Creates `dir` and its parents if missing. Throws OutputError.
void CreateDirectories(const std::string& dir);

}  // namespace teleop::app
