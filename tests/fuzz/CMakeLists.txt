# Fuzz targets: libFuzzer binaries for the decoders that read bytes from a wire and the parsers
# that read files (scenarios, --set, studies, traces) and the MCAP writer's round trip.
#
# The main build is g++, which has no libFuzzer, so each target is compiled and linked by calling
# clang++ directly (custom commands, not CMake targets of this project's compiler): the project's
# sources it needs, all instrumented (ASan + UBSan + coverage), and its driver
# tests/fuzz/<NAME>_fuzz.cc, which defines LLVMFuzzerTestOneInput; third-party libraries (yaml-cpp,
# zstd, lz4, zlib) are Debian's, linked as they are. No target links MuJoCo or OSMesa: the
# sources below are the smallest set the parsers need. Each gets a seed corpus,
# tests/fuzz/corpus/<NAME>/ (its README says where each seed came from), and a ctest
# `fuzz.<NAME>` (label fuzz) that fuzzes for TELEOP_FUZZ_SECONDS from those seeds with a fixed
# seed. The seeds are only read (-seed_inputs): inputs libFuzzer finds are not kept, so a run never
# changes the source tree. A crash, an AddressSanitizer or UndefinedBehaviorSanitizer report, an
# uncaught exception, a broken contract (the driver aborts, printing "FUZZ FINDING") or an input
# taking over a second fails the test, and the input is written to
# <build>/tests/fuzz/<NAME>/crash-* (or timeout-*).
#
#   ctest --test-dir build -L fuzz --output-on-failure
#   build/tests/fuzz/<NAME>/<NAME>_fuzz -max_total_time=300 -timeout=1 <dir> tests/fuzz/corpus/<NAME>
#                                      # longer, keeping what it finds in <dir>

find_program(TELEOP_CLANGXX NAMES clang++ clang++-14 DOC "clang++ with libFuzzer, for tests/fuzz")
if(NOT TELEOP_CLANGXX)
  message(FATAL_ERROR "clang++ not found: the fuzz targets of tests/fuzz need clang and "
    "libFuzzer's runtime (Debian: clang, libclang-rt-14-dev). Run scripts/setup.sh, or configure "
    "with -DTELEOP_BUILD_TESTS=OFF.")
endif()

set(TELEOP_FUZZ_SECONDS 3 CACHE STRING "How long each fuzz ctest fuzzes, in seconds")

set(TELEOP_FUZZ_FLAGS -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=all -fno-omit-frame-pointer -Wall -Wextra -Wpedantic
  -I${PROJECT_SOURCE_DIR} -DTELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# teleop_add_fuzz_target(NAME SOURCES... [INCLUDES dir...] [LIBRARIES lib...] [MAX_LEN n]):
# SOURCES are files relative to the project root, all compiled by clang++ with the fuzzing and
# sanitizer flags; the driver tests/fuzz/<NAME>_fuzz.cc is added. INCLUDES are further include
# directories (-isystem: third-party headers), LIBRARIES what the link needs besides (-lyaml-cpp,
# ...: Debian's libraries, built by g++ against libstdc++ as clang++ links too, not instrumented).
# MAX_LEN caps an input's size (libFuzzer's -max_len; default: its own guess from the seeds).
# Builds <build>/tests/fuzz/<NAME>/<NAME>_fuzz (custom target fuzz_<NAME>, part of `all`) and
# registers the ctest fuzz.<NAME>: TELEOP_FUZZ_SECONDS of fuzzing, and an input that takes more
# than a second (-timeout=1) is a finding like a crash.
function(teleop_add_fuzz_target NAME)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "MAX_LEN" "INCLUDES;LIBRARIES")
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${NAME})
  set(binary ${dir}/${NAME}_fuzz)
  file(MAKE_DIRECTORY ${dir})
  set(includes)
  foreach(include IN LISTS arg_INCLUDES)
    # the compiler's own /usr/include must stay last on its search path (an -isystem of it breaks
    # libstdc++'s #include_next)
    string(REGEX REPLACE "/$" "" include "${include}")
    if(NOT include STREQUAL "/usr/include")
      list(APPEND includes -isystem ${include})
    endif()
  endforeach()
  set(objects)
  foreach(source IN LISTS arg_UNPARSED_ARGUMENTS ITEMS tests/fuzz/${NAME}_fuzz.cc)
    set(input ${PROJECT_SOURCE_DIR}/${source})
    if(NOT EXISTS ${input})
      message(FATAL_ERROR "teleop_add_fuzz_target(${NAME}): ${input} does not exist")
    endif()
    string(MAKE_C_IDENTIFIER ${source} stem)
    set(object ${dir}/${stem}.o)
    # one object per source, with clang's dependency file so that header edits rebuild it
    add_custom_command(OUTPUT ${object}
      COMMAND ${TELEOP_CLANGXX} ${TELEOP_FUZZ_FLAGS} ${includes} -MD -MF ${object}.d
        -c ${input} -o ${object}
      DEPENDS ${input}
      DEPFILE ${object}.d
      COMMENT "clang++ (libFuzzer) ${source}"
      VERBATIM)
    list(APPEND objects ${object})
  endforeach()
  add_custom_command(OUTPUT ${binary}
    COMMAND ${TELEOP_CLANGXX} ${TELEOP_FUZZ_FLAGS} ${objects} ${arg_LIBRARIES} -o ${binary}
    DEPENDS ${objects}
    COMMENT "Linking libFuzzer target ${NAME}_fuzz"
    VERBATIM)
  add_custom_target(fuzz_${NAME} ALL DEPENDS ${binary})

  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${NAME})
  file(GLOB seeds CONFIGURE_DEPENDS ${corpus}/*)
  list(FILTER seeds EXCLUDE REGEX "/README[^/]*$")
  if(NOT seeds)
    message(FATAL_ERROR "teleop_add_fuzz_target(${NAME}): no seed inputs in ${corpus}")
  endif()
  list(JOIN seeds "," seed_list)
  set(max_len)
  if(arg_MAX_LEN)
    set(max_len -max_len=${arg_MAX_LEN})
  endif()
  add_test(NAME fuzz.${NAME}
    COMMAND ${binary} -seed=1 -max_total_time=${TELEOP_FUZZ_SECONDS} -timeout=1 ${max_len}
      -print_final_stats=1 -seed_inputs=${seed_list} -artifact_prefix=${dir}/
    WORKING_DIRECTORY ${dir})
  set_tests_properties(fuzz.${NAME} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

# the UDP stylus datagrams, both directions (app/hardware/udp_stylus_datagram.h)
teleop_add_fuzz_target(udp_stylus_datagram app/hardware/udp_stylus_datagram.cc)
# the Dynamixel Protocol 2.0 decoders; seeds: packets of tests/app/dynamixel_protocol_test.cc
teleop_add_fuzz_target(dynamixel_protocol app/hardware/dynamixel_protocol.cc)

# ---- the file parsers: YAML (yaml-cpp), Eigen, the project's sources without MuJoCo ----

get_target_property(TELEOP_FUZZ_EIGEN_INCLUDES Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(TELEOP_FUZZ_YAML_INCLUDES yaml-cpp INTERFACE_INCLUDE_DIRECTORIES)
if(NOT TELEOP_FUZZ_YAML_INCLUDES)
  set(TELEOP_FUZZ_YAML_INCLUDES)
endif()
# the mujoco headers only: a few shared headers name MuJoCo types; nothing links libmujoco
get_target_property(TELEOP_FUZZ_MUJOCO_INCLUDES mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(TELEOP_FUZZ_INCLUDES ${TELEOP_FUZZ_EIGEN_INCLUDES} ${TELEOP_FUZZ_YAML_INCLUDES}
  ${TELEOP_FUZZ_MUJOCO_INCLUDES})

# what the scenario loader needs: the YAML fields, the config structs' Validate() of core, the
# figure catalog (expect:), the source tree's default files and the serial port's baud table
set(TELEOP_FUZZ_SCENARIO_SOURCES
  app/scenario/scenario_loader.cc
  app/scenario/yaml_fields.cc
  app/report/csv_log_writer.cc
  app/report/atomic_file.cc
  app/report/background_writer.cc
  app/hardware/serial_port.cc
  app/hardware/udp_stylus.cc
  app/hardware/udp_stylus_datagram.cc
  app/model/source_tree.cc
  app/run/figure_catalog.cc
  app/run/run_metrics.cc
  app/run/interaction_metrics.cc
  app/run/seiko_metrics.cc
  core/command/time_profile.cc
  core/filter/one_euro_filter.cc
  core/haptics/haptic_device_spec.cc
  core/haptics/passivity_observer.cc
  core/haptics/virtual_coupling.cc
  core/ik/seiko_contact_switch.cc
  core/ik/seiko_ik.cc
  core/ik/qp/dense_qp.cc
  core/input/operator_hand.cc
  core/input/synthetic_trace.cc
  core/mapping/frame_mapping.cc
  core/dynamics/gravity.cc
  core/dynamics/static_derivatives.cc
  core/ik/rotation_log.cc
  core/kinematics/serial_chain.cc
  core/kinematics/touch_kinematics.cc
)

# scenario files: YAML text -> a Scenario or a ScenarioError naming the line; seeds: scenarios/
teleop_add_fuzz_target(scenario_loader ${TELEOP_FUZZ_SCENARIO_SOURCES}
  INCLUDES ${TELEOP_FUZZ_INCLUDES} LIBRARIES -lyaml-cpp MAX_LEN 16384)
# --set on top of each shipped scenario
teleop_add_fuzz_target(scenario_override ${TELEOP_FUZZ_SCENARIO_SOURCES}
  INCLUDES ${TELEOP_FUZZ_INCLUDES} LIBRARIES -lyaml-cpp MAX_LEN 4096)
# study files; seeds: scenarios/studies/
teleop_add_fuzz_target(study_loader ${TELEOP_FUZZ_SCENARIO_SOURCES}
  app/study/study_loader.cc app/study/slurm_launcher.cc
  INCLUDES ${TELEOP_FUZZ_INCLUDES} LIBRARIES -lyaml-cpp MAX_LEN 16384)
# recorded stylus traces (CSV); seeds: the head of scenarios/traces/press_demo.csv and variations
teleop_add_fuzz_target(recorded_trace app/io/time_series_csv.cc app/sources/recorded_trace.cc
  core/kinematics/touch_kinematics.cc
  INCLUDES ${TELEOP_FUZZ_EIGEN_INCLUDES} MAX_LEN 16384)
# the MCAP writer, read back by tests/app/mcap_test_reader.h
teleop_add_fuzz_target(mcap_writer app/report/mcap_writer.cc app/report/atomic_file.cc
  LIBRARIES -lzstd -llz4 -lz -lpthread MAX_LEN 65536)
