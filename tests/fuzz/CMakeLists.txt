# Fuzz targets: libFuzzer binaries for the decoders that read bytes from a wire.
#
# The main build is g++, which has no libFuzzer, so each target is compiled and linked by calling
# clang++ directly (custom commands, not CMake targets of this project's compiler). A target is
# made of std-only sources (no Eigen, no project libraries) and its driver tests/fuzz/<NAME>_fuzz.cc,
# which defines LLVMFuzzerTestOneInput. Each gets a seed corpus, tests/fuzz/corpus/<NAME>/ (a few
# valid inputs as binary files), and a ctest `fuzz.<NAME>` (label fuzz) that fuzzes for
# TELEOP_FUZZ_SECONDS from those seeds with a fixed seed. The seeds are only read (-seed_inputs):
# inputs libFuzzer finds are not kept, so a run never changes the source tree. A crash, an
# AddressSanitizer report (out-of-bounds read, ...) or UndefinedBehaviorSanitizer report fails the
# test, and the input that caused it is written to <build>/tests/fuzz/<NAME>/crash-*.
#
#   ctest --test-dir build -L fuzz --output-on-failure
#   build/tests/fuzz/<NAME>/<NAME>_fuzz -max_total_time=60 <dir>   # longer, keeping a corpus

find_program(TELEOP_CLANGXX NAMES clang++ clang++-14 DOC "clang++ with libFuzzer, for tests/fuzz")
if(NOT TELEOP_CLANGXX)
  message(FATAL_ERROR "clang++ not found: the fuzz targets of tests/fuzz need clang and "
    "libFuzzer's runtime (Debian: clang, libclang-rt-14-dev). Run scripts/setup.sh, or configure "
    "with -DTELEOP_BUILD_TESTS=OFF.")
endif()

set(TELEOP_FUZZ_SECONDS 3 CACHE STRING "How long each fuzz ctest fuzzes, in seconds")

set(TELEOP_FUZZ_FLAGS -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=all -fno-omit-frame-pointer -Wall -Wextra -Wpedantic
  -I${PROJECT_SOURCE_DIR})

# teleop_add_fuzz_target(NAME SOURCES...): SOURCES are std-only files relative to the project
# root; the driver tests/fuzz/<NAME>_fuzz.cc is added. Builds <build>/tests/fuzz/<NAME>/<NAME>_fuzz
# (custom target fuzz_<NAME>, part of `all`) and registers the ctest fuzz.<NAME>.
function(teleop_add_fuzz_target NAME)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${NAME})
  set(binary ${dir}/${NAME}_fuzz)
  file(MAKE_DIRECTORY ${dir})
  set(objects)
  foreach(source IN LISTS ARGN ITEMS tests/fuzz/${NAME}_fuzz.cc)
    set(input ${PROJECT_SOURCE_DIR}/${source})
    if(NOT EXISTS ${input})
      message(FATAL_ERROR "teleop_add_fuzz_target(${NAME}): ${input} does not exist")
    endif()
    string(MAKE_C_IDENTIFIER ${source} stem)
    set(object ${dir}/${stem}.o)
    # one object per source, with clang's dependency file so that header edits rebuild it
    add_custom_command(OUTPUT ${object}
      COMMAND ${TELEOP_CLANGXX} ${TELEOP_FUZZ_FLAGS} -MD -MF ${object}.d -c ${input} -o ${object}
      DEPENDS ${input}
      DEPFILE ${object}.d
      COMMENT "clang++ (libFuzzer) ${source}"
      VERBATIM)
    list(APPEND objects ${object})
  endforeach()
  add_custom_command(OUTPUT ${binary}
    COMMAND ${TELEOP_CLANGXX} ${TELEOP_FUZZ_FLAGS} ${objects} -o ${binary}
    DEPENDS ${objects}
    COMMENT "Linking libFuzzer target ${NAME}_fuzz"
    VERBATIM)
  add_custom_target(fuzz_${NAME} ALL DEPENDS ${binary})

  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${NAME})
  file(GLOB seeds CONFIGURE_DEPENDS ${corpus}/*)
  if(NOT seeds)
    message(FATAL_ERROR "teleop_add_fuzz_target(${NAME}): no seed inputs in ${corpus}")
  endif()
  list(JOIN seeds "," seed_list)
  add_test(NAME fuzz.${NAME}
    COMMAND ${binary} -seed=1 -max_total_time=${TELEOP_FUZZ_SECONDS} -print_final_stats=1
      -seed_inputs=${seed_list} -artifact_prefix=${dir}/
    WORKING_DIRECTORY ${dir})
  set_tests_properties(fuzz.${NAME} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

# the UDP stylus datagrams, both directions (app/hardware/udp_stylus_datagram.h)
teleop_add_fuzz_target(udp_stylus_datagram app/hardware/udp_stylus_datagram.cc)
# the Dynamixel Protocol 2.0 decoders; seeds: packets of tests/app/dynamixel_protocol_test.cc
teleop_add_fuzz_target(dynamixel_protocol app/hardware/dynamixel_protocol.cc)
