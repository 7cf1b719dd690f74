#include "app/report/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBufferBytes = 1 << 20;
constexpr const char* kStagingInfix = ".staging-";
constexpr const char* kLockSuffix = ".lock";
constexpr const char* kOldSuffix = ".old";

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Errno() { return std::strerror(errno); }

// `path` absolute, symbolic links resolved, without a trailing separator
fs::path FinalPathOf(const std::string& path) {
  std::error_code error;
  fs::path p = fs::absolute(path, error);
  if (!error) p = fs::weakly_canonical(p, error);
  if (error) throw OutputError(path + ": cannot resolve the folder (" + error.message() + ")");
  if (p.filename().empty()) p = p.parent_path();
  if (p == p.root_path() || p.filename() == "." || p.filename() == "..") {
    throw OutputError(path + ": the root folder cannot be replaced as a whole");
  }
  return p;
}

// "<parent>/.<name>.staging-": what every staging folder of `final_path` begins with
std::string StagingNamePrefix(const fs::path& final_path) {
  return "." + final_path.filename().string() + kStagingInfix;
}

// the open file `fd` is still the one at `path` (not unlinked and replaced meanwhile)
bool IsFileAt(int fd, const std::string& path) {
  struct stat open_file {};
  struct stat named {};
  return fstat(fd, &open_file) == 0 && stat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

// What a killed process left of its staging folder `base` (its lock, if any, is ours now): the
// earlier folder it had renamed aside goes back when nothing took its place, else it is removed;
// then the staging folder.
void RemoveDeadStaging(const std::string& base, const fs::path& final_path) {
  std::error_code error;
  const std::string old = base + kOldSuffix;
  if (fs::exists(old, error)) {
    if (!fs::exists(final_path, error)) {
      fs::rename(old, final_path, error);
    } else {
      fs::remove_all(old, error);
    }
  }
  fs::remove_all(base, error);
}

// The staging folders of `final_path` whose owner has died: their lock is free (or gone).
void RemoveDeadStagingFolders(const fs::path& final_path) {
  const std::string prefix = StagingNamePrefix(final_path);
  std::vector<std::string> locks, bases;
  std::error_code error;
  for (fs::directory_iterator it(final_path.parent_path(), error), end; !error && it != end;
       it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string path = it->path().string();
    if (EndsWith(name, kLockSuffix)) {
      locks.push_back(path);
    } else if (EndsWith(name, kOldSuffix)) {
      bases.push_back(path.substr(0, path.size() - std::strlen(kOldSuffix)));
    } else {
      bases.push_back(path);
    }
  }
  for (const std::string& lock : locks) {
    const int fd = open(lock.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) continue;
    // a lock no process holds: its owner is gone (the kernel drops a dead process's locks)
    if (flock(fd, LOCK_EX | LOCK_NB) == 0 && IsFileAt(fd, lock)) {
      RemoveDeadStaging(lock.substr(0, lock.size() - std::strlen(kLockSuffix)), final_path);
      unlink(lock.c_str());
    }
    close(fd);
  }
  // a staging folder without its lock file (an owner creates the lock first and removes it last)
  for (const std::string& base : bases) {
    if (!fs::exists(base + kLockSuffix, error)) RemoveDeadStaging(base, final_path);
  }
}

// Hard-links the entries of `from`/`relative` that `replaced` does not name and `to` lacks into
// `to`, directories recreated with their permissions. Throws OutputError naming the entry.
void CarryOver(const fs::path& from, const fs::path& to, const std::string& relative,
               const ReplacedEntries& replaced) {
  std::error_code error;
  const fs::path dir = relative.empty() ? from : from / relative;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    const std::string entry = relative.empty() ? name : relative + "/" + name;
    if (replaced(entry)) continue;
    const fs::path target = to / entry;
    const fs::file_status status = it->symlink_status(error);
    if (fs::is_directory(status)) {
      const bool created = !fs::exists(target, error);
      if (created && (mkdir(target.c_str(), 0700) != 0 ||
                      chmod(target.c_str(), static_cast<mode_t>(status.permissions())) != 0)) {
        throw OutputError((from / entry).string() + ": cannot keep it in the new folder (" +
                          Errno() + ")");
      }
      if (fs::is_directory(fs::symlink_status(target, error))) {
        CarryOver(from, to, entry, replaced);
      }
      // a folder that held only replaced entries (the earlier run's plots) is not kept
      if (created && fs::is_empty(target, error)) fs::remove(target, error);
    } else if (linkat(AT_FDCWD, it->path().c_str(), AT_FDCWD, target.c_str(), 0) != 0 &&
               errno != EEXIST) {
      throw OutputError((from / entry).string() + ": cannot keep it in the new folder (" + Errno() +
                        ")");
    }
  }
  if (error) {
    throw OutputError(dir.string() + ": cannot list it to keep its files (" + error.message() +
                      ")");
  }
}

}  // namespace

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

AtomicFolder::AtomicFolder(const std::string& path, ReplacedEntries replaced)
    : replaced_(std::move(replaced)) {
  const fs::path final_path = FinalPathOf(path);
  path_ = final_path.string();
  // RENAME_EXCHANGE swaps a file as readily as a folder: a file there is never replaced
  std::error_code error;
  if (fs::exists(fs::symlink_status(final_path, error)) && !fs::is_directory(final_path, error)) {
    throw OutputError(path + ": cannot create directory (a file of that name exists)");
  }
  RemoveDeadStagingFolders(final_path);
  const std::string prefix = (final_path.parent_path() / StagingNamePrefix(final_path)).string();
  std::random_device random;
  for (int attempt = 0; attempt < 16 && lock_fd_ < 0; ++attempt) {
    char tag[32];
    std::snprintf(tag, sizeof(tag), "%ld-%08x", static_cast<long>(getpid()),
                  static_cast<unsigned>(random()));
    const std::string base = prefix + tag;
    const std::string lock = base + kLockSuffix;
    const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      throw OutputError(path_ + ": cannot create " + lock + " (" + Errno() + ")");
    }
    // a process removing dead staging folders may have taken the new lock file first: it will
    // unlink it, so this one tries another name
    if (flock(fd, LOCK_EX | LOCK_NB) != 0 || !IsFileAt(fd, lock)) {
      close(fd);
      continue;
    }
    if (mkdir(base.c_str(), 0777) != 0) {
      const std::string reason = Errno();
      unlink(lock.c_str());
      close(fd);
      throw OutputError(path_ + ": cannot create " + base + " (" + reason + ")");
    }
    lock_fd_ = fd;
    lock_path_ = lock;
    staging_ = base;
  }
  if (lock_fd_ < 0) throw OutputError(path_ + ": cannot create a staging folder beside it");
}

AtomicFolder::~AtomicFolder() {
  if (lock_fd_ < 0) return;
  std::error_code error;
  if (!committed_) fs::remove_all(staging_, error);
  unlink(lock_path_.c_str());
  close(lock_fd_);
}

void AtomicFolder::Commit() {
  std::error_code error;
  const fs::file_status final_status = fs::symlink_status(path_, error);
  if (fs::exists(final_status) && !fs::is_directory(final_status)) {
    throw OutputError(path_ +
                      ": cannot move the new folder into place (a file of that name "
                      "exists)");
  }
  if (fs::is_directory(final_status)) {
    CarryOver(path_, staging_, "", replaced_);
    if (chmod(staging_.c_str(), static_cast<mode_t>(final_status.permissions())) != 0) {
      throw OutputError(path_ + ": cannot give the new folder its permissions (" + Errno() + ")");
    }
  }
  const auto fail = [this](const std::string& reason) {
    throw OutputError(path_ + ": cannot move the new folder into place (" + reason + ")");
  };
  // a few tries: another run may create or replace the folder between two steps
  for (int attempt = 0;; ++attempt) {
    if (attempt == 3) fail("it keeps changing");
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) == 0) {
      // the staging name now holds the earlier folder
      fs::remove_all(staging_, error);
      break;
    }
    if (errno == ENOENT) {
      // no final folder yet
      if (std::rename(staging_.c_str(), path_.c_str()) == 0) break;
      if (errno == EEXIST || errno == ENOTEMPTY) continue;
      fail(Errno());
    }
    if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP) fail(Errno());
    // no RENAME_EXCHANGE on this file system: the earlier folder aside, then the new one in
    const std::string old = staging_ + kOldSuffix;
    if (std::rename(path_.c_str(), old.c_str()) != 0) {
      if (errno == ENOENT) continue;
      fail(Errno());
    }
    if (std::rename(staging_.c_str(), path_.c_str()) != 0) {
      const std::string reason = Errno();
      std::rename(old.c_str(), path_.c_str());
      fail(reason);
    }
    fs::remove_all(old, error);
    break;
  }
  committed_ = true;
  unlink(lock_path_.c_str());
  close(lock_fd_);
  lock_fd_ = -1;
}

std::vector<std::string> StagingFolders(const std::string& path) {
  std::vector<std::string> folders;
  const fs::path final_path = FinalPathOf(path);
  const std::string prefix = StagingNamePrefix(final_path);
  std::error_code error;
  for (fs::directory_iterator it(final_path.parent_path(), error), end; !error && it != end;
       it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && !EndsWith(name, kLockSuffix) && !EndsWith(name, kOldSuffix)) {
      folders.push_back(it->path().string());
    }
  }
  std::sort(folders.begin(), folders.end());
  return folders;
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
