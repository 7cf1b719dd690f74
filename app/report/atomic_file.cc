#include "app/report/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace teleop::app {
namespace {
constexpr std::size_t kBufferBytes = 1 << 20;
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), partial_path_(path_ + ".partial") {
  file_ = std::fopen(partial_path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw OutputError(path_ + ": cannot create (" + std::strerror(errno) + ")");
  }
  std::setvbuf(file_, nullptr, _IOFBF, kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(partial_path_.c_str());
  }
}

void AtomicFile::Write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw OutputError(path_ + ": write failed (" + std::strerror(errno) + ")");
  }
}

void AtomicFile::Commit() {
  std::FILE* file = file_;
  file_ = nullptr;
  const bool written = std::fflush(file) == 0 && !std::ferror(file);
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(partial_path_.c_str());
    throw OutputError(path_ + ": write failed (" + std::strerror(errno) + ")");
  }
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    std::remove(partial_path_.c_str());
    throw OutputError(path_ + ": cannot rename into place (" + std::strerror(errno) + ")");
  }
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.Write(text);
  file.Commit();
}

void CreateDirectories(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw OutputError(dir + ": cannot create directory (" + error.message() + ")");
}

}  // namespace teleop::app
