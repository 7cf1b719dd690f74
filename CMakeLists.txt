cmake_minimum_required(VERSION 3.22)
project(teleop_testbed VERSION 0.1.0 LANGUAGES CXX)

# Bilateral haptic teleoperation testbed: Geomagic Touch (master) -> ViperX 300s (slave).
option(TELEOP_BUILD_TESTS "Build the GoogleTest suite and the benchmarks" ON)
option(TELEOP_STRICT "Treat compiler warnings as errors" OFF)
option(TELEOP_WITH_RENDER "Off-screen video with OSMesa and ffmpeg" ON)
option(TELEOP_WITH_VIEWER "Live viewer window with GLFW" ON)
option(TELEOP_WITH_OPENHAPTICS "Geomagic Touch backend through the OpenHaptics HD API" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include directory, which only
# exists with libqhull-dev; our code never includes qhull, so drop the path.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _mujoco_includes EXCLUDE REGEX "libqhull_r")
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_includes}")
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

# OpenHaptics (3D Systems; not in Debian): HD/hd.h and libHD, for master.source: touch
if(TELEOP_WITH_OPENHAPTICS)
  find_path(OPENHAPTICS_INCLUDE_DIR HD/hd.h HINTS ENV OH_SDK_BASE PATH_SUFFIXES include)
  find_library(OPENHAPTICS_HD_LIBRARY HD HINTS ENV OH_SDK_BASE PATH_SUFFIXES lib lib64)
  if(NOT OPENHAPTICS_INCLUDE_DIR OR NOT OPENHAPTICS_HD_LIBRARY)
    message(FATAL_ERROR
      "TELEOP_WITH_OPENHAPTICS=ON, but OpenHaptics was not found "
      "(HD/hd.h: ${OPENHAPTICS_INCLUDE_DIR}; libHD: ${OPENHAPTICS_HD_LIBRARY}). "
      "Install the OpenHaptics Developer Edition and the Touch driver from 3D Systems, or point "
      "-DOPENHAPTICS_INCLUDE_DIR=<dir with HD/hd.h> and -DOPENHAPTICS_HD_LIBRARY=<libHD> at them; "
      "or configure with -DTELEOP_WITH_OPENHAPTICS=OFF to build without the Touch.")
  endif()
  message(STATUS "OpenHaptics: ${OPENHAPTICS_INCLUDE_DIR}, ${OPENHAPTICS_HD_LIBRARY}")
endif()

# sanitizers for every target of ours (the whole suite runs instrumented in its own build folder:
# tests/sanitize/run_sanitized_suite.sh, the ctests sanitize_asan and sanitize_tsan)
set(TELEOP_SANITIZE "" CACHE STRING
  "Instrument every target: address,undefined (ASan + UBSan) or thread (TSan); empty: none")
set_property(CACHE TELEOP_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")
if(TELEOP_SANITIZE)
  if(NOT TELEOP_SANITIZE MATCHES "^(address,undefined|thread)$")
    message(FATAL_ERROR "TELEOP_SANITIZE=${TELEOP_SANITIZE}: expected address,undefined or thread")
  endif()
  # a finding stops the process (non-zero exit) instead of printing and going on
  add_compile_options(-fsanitize=${TELEOP_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TELEOP_SANITIZE})
endif()

# one warning policy for every target of ours
add_library(teleop_warnings INTERFACE)
target_compile_options(teleop_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${TELEOP_STRICT}>:-Werror>)

add_subdirectory(core)
add_subdirectory(app)

if(TELEOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
