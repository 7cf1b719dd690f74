cmake_minimum_required(VERSION 3.22)
project(teleop_testbed VERSION 0.1.0 LANGUAGES CXX)

# Bilateral haptic teleoperation testbed: Geomagic Touch (master) -> ViperX 300s (slave).
option(TELEOP_BUILD_TESTS "Build the GoogleTest suite and the benchmarks" ON)
option(TELEOP_STRICT "Treat compiler warnings as errors" OFF)
option(TELEOP_WITH_RENDER "Off-screen video with OSMesa and ffmpeg" ON)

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
