# Writes OUTPUT (the build-info source) from TEMPLATE with the version and the git commit of
# SOURCE_DIR. Run at build time by the teleop_build_info_source target (app/CMakeLists.txt), so the
# commit is the one the binary is built from, not the one CMake was configured at. configure_file
# leaves OUTPUT untouched when its text would not change, so an unchanged commit recompiles nothing.
#
#   cmake -DSOURCE_DIR=... -DTEMPLATE=... -DOUTPUT=... -DVERSION=... [-DGIT_EXECUTABLE=...]
#         -P write_build_info.cmake
#
# The commit is "unknown" without git, outside a work tree (a tarball), or when SOURCE_DIR is not
# the top of the work tree git finds (a tarball unpacked inside some other repository); "-dirty"
# is appended when tracked files differ from the commit.
set(TELEOP_BUILD_COMMIT "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --show-toplevel
    WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE top_result OUTPUT_VARIABLE top
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(top_result EQUAL 0)
    get_filename_component(top "${top}" REALPATH)
    get_filename_component(source "${SOURCE_DIR}" REALPATH)
  endif()
  if(top_result EQUAL 0 AND top STREQUAL source)
    execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse HEAD
      WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE head_result OUTPUT_VARIABLE head
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(head_result EQUAL 0 AND head MATCHES "^[0-9a-f]+$")
      set(TELEOP_BUILD_COMMIT "${head}")
      # status, unlike diff-index, looks past a file that was only touched
      execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no
        WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE changes ERROR_QUIET)
      if(NOT changes STREQUAL "")
        string(APPEND TELEOP_BUILD_COMMIT "-dirty")
      endif()
    endif()
  endif()
endif()
set(TELEOP_BUILD_VERSION "${VERSION}")
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
