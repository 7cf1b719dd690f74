#pragma once
/// Outputs that appear under their final names only when complete.
///
/// AtomicFile: one file, written to "<path>.partial" and renamed on Commit(). If the object is
/// destroyed without Commit() (an error, an exception, an interrupted run) the partial file is
/// removed, so nothing half-written ever looks finished. A process killed outright (SIGKILL) runs
/// no destructor: its "<path>.partial" stays, under that name only, until the next write of the
/// same file reuses it.
///
/// AtomicFolder: a whole folder of such files, swapped in as one, so that a reader (or a process
/// killed at any moment) sees either the earlier complete folder or the new complete one, never a
/// mix. Both are safe against the process dying, not against the machine losing power (nothing is
/// fsync'ed).

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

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

/// Which entries of a folder its new contents replace: a path relative to the folder
/// ("log.csv", "plots/force.png"). The others are kept (see AtomicFolder::Commit).
using ReplacedEntries = std::function<bool(const std::string& relative_path)>;

/// A folder that appears under its final name only whole.
///
/// The contents are written into a staging folder beside the final one (same parent, so the same
/// file system): "<parent>/.<name>.staging-<pid>-<random>". Commit() swaps the two in one step
/// with renameat2(RENAME_EXCHANGE) (Linux >= 3.15; man 2 rename), a plain rename(2) when there is
/// no final folder yet, then removes the earlier contents. On a file system without
/// RENAME_EXCHANGE (renameat2 fails with EINVAL, e.g. NFS) it renames the final folder aside to
/// "<staging>.old" and the staging folder into place: a process killed between the two renames
/// leaves no final folder, and the next AtomicFolder of that path renames the earlier one back.
///
/// Each staging folder has a lock file beside it, "<staging>.lock", held with flock(2) for the
/// object's life (the kernel drops it when the process dies, whatever kills it). Constructing an
/// AtomicFolder first removes the staging folders of `path` whose lock no process holds: what runs
/// killed before their Commit() left.
class AtomicFolder {
 public:
  /// Removes the staging folders killed processes left beside `path`, then creates this one's.
  /// `path` is made absolute and its symbolic links resolved (the folder they point to is the one
  /// replaced); its parent must exist. Throws OutputError naming `path`.
  AtomicFolder(const std::string& path, ReplacedEntries replaced);
  /// Not committed: the staging folder and what it holds are removed.
  ~AtomicFolder();
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  /// The final folder (absolute, symbolic links resolved).
  const std::string& path() const { return path_; }
  /// Where the contents are written until Commit().
  const std::string& staging() const { return staging_; }

  /// Carries the final folder's entries that the staging folder lacks and `replaced` does not
  /// name into it (hard links, so nothing is copied and the earlier folder stays intact until the
  /// swap), gives it the final folder's permissions, swaps it into place and removes the earlier
  /// contents. Throws OutputError naming the final folder; the final folder is then as it was.
  void Commit();

 private:
  std::string path_;
  ReplacedEntries replaced_;
  std::string staging_;
  std::string lock_path_;
  int lock_fd_{-1};
  bool committed_{false};
};

/// The staging folders beside `path` that exist now, sorted: a run's in progress, or those killed
/// runs left (until the next AtomicFolder of `path` removes them).
std::vector<std::string> StagingFolders(const std::string& path);

/// Writes `text` to `path` atomically (AtomicFile + Commit).
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Creates `dir` and its parents if missing. Throws OutputError.
void CreateDirectories(const std::string& dir);

}  // namespace teleop::app
