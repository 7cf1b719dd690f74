#pragma once
/// What this binary is: the project version (CMakeLists.txt, `project(... VERSION ...)`) and the
/// git commit it was built from. The commit is read at build time (cmake/write_build_info.cmake),
/// so a rebuild after a commit reports the new one.

namespace teleop::app {

/// The project version, e.g. "0.1.0".
const char* BuildVersion();

/// The full commit hash of the sources, with "-dirty" appended when tracked files differed from it
/// at build time; "unknown" when built without git (e.g. from a tarball).
const char* BuildCommit();

}  // namespace teleop::app
