find_package(GTest REQUIRED)
include(GoogleTest)

# every test's files go under this build's own folder (gtest's TempDir() reads TEST_TMPDIR), so two
# builds running their suites on one machine never share a path
set(TELEOP_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${TELEOP_TEST_TMPDIR})
set(TELEOP_TEST_ENV "TEST_TMPDIR=${TELEOP_TEST_TMPDIR}")

# a real single-node Slurm cluster (munged, slurmctld and slurmd, every file of theirs in
# build/tests/tmp/slurm: tests/support/slurm_cluster.sh), started before the first test that needs
# it and stopped after the last, also when tests fail: the ctest fixture slurm_cluster, defined
# below. It needs root and Debian's slurm-wlm and munge (scripts/setup.sh). Tests that need the
# cluster: FIXTURES_REQUIRED slurm_cluster, ENVIRONMENT SLURM_CONF=${TELEOP_SLURM_CONF}
# (and LABELS slurm).
set(TELEOP_SLURM_DIR ${TELEOP_TEST_TMPDIR}/slurm)
set(TELEOP_SLURM_CONF ${TELEOP_SLURM_DIR}/slurm.conf)

add_library(teleop_test_support STATIC
  support/allocation_counter.cc
  support/dynamixel_emulator.cc
  support/mujoco_warning_guard.cc
)
target_include_directories(teleop_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teleop_test_support PUBLIC teleop_core teleop_dynamixel_protocol
  mujoco::mujoco GTest::gtest Threads::Threads PRIVATE teleop_warnings)

# KDL, the reference implementation for kinematics (agreement tests and benchmarks)
find_package(orocos_kdl REQUIRED)
add_library(teleop_kdl_support STATIC support/kdl_chain_from_urdf.cc)
target_include_directories(teleop_kdl_support PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS}
  ${urdfdom_INCLUDE_DIRS})
target_link_libraries(teleop_kdl_support PUBLIC ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES}
  teleop_core PRIVATE teleop_warnings)

# Ipopt, the test-only oracle for the QP solver (Debian coinor-libipopt-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(teleop_ipopt_support STATIC support/ipopt_qp.cc)
target_include_directories(teleop_ipopt_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teleop_ipopt_support PUBLIC teleop_core PRIVATE PkgConfig::IPOPT
  teleop_warnings)

# core: pure unit tests, no MuJoCo
add_executable(core_tests
  core/frame_mapping_test.cc
  core/gravity_test.cc
  core/static_derivatives_test.cc
  core/operator_hand_test.cc
  core/one_euro_filter_test.cc
  core/haptic_device_spec_test.cc
  core/passivity_observer_test.cc
  core/damped_least_squares_test.cc
  core/dense_qp_test.cc
  core/resolved_rate_ik_test.cc
  core/rotation_log_test.cc
  core/pipeline_test.cc
  core/seiko_contact_switch_test.cc
  core/serial_chain_test.cc
  core/synthetic_trace_test.cc
  core/command_stream_test.cc
  core/time_profile_test.cc
  core/touch_kinematics_test.cc
  core/virtual_coupling_test.cc
)
target_link_libraries(core_tests PRIVATE teleop_core teleop_test_support GTest::gtest_main
  teleop_warnings)
gtest_discover_tests(core_tests PROPERTIES LABELS unit ENVIRONMENT "${TELEOP_TEST_ENV}"
  DISCOVERY_TIMEOUT 30)

# app: models, loaders, MuJoCo, command line
add_executable(app_tests
  app/check_command_test.cc
  app/check_compare_test.cc
  app/check_inputs_test.cc
  app/check_junit_test.cc
  app/cli_test.cc
  app/dynamixel_protocol_test.cc
  app/gravity_mujoco_test.cc
  app/static_derivatives_mujoco_test.cc
  app/filter_command_test.cc
  app/kdl_agreement_test.cc
  app/model_agreement_test.cc
  app/mujoco_robot_test.cc
  app/mujoco_world_test.cc
  app/plots_test.cc
  app/png_deflate_test.cc
  app/qp_ipopt_test.cc
  app/recorded_trace_test.cc
  app/report_test.cc
  app/html_report_test.cc
  app/series_decimation_test.cc
  app/study_report_test.cc
  app/ros2_messages_test.cc
  app/output_estimate_test.cc
  app/scenario_loader_test.cc
  app/resolved_rate_ik_kdl_test.cc
  app/scene_model_test.cc
  app/scene_test.cc
  app/world_config_test.cc
  app/session_test.cc
  app/interaction_metrics_test.cc
  app/run_metrics_test.cc
  app/seiko_ik_test.cc
  app/stylus_sources_test.cc
  app/study_expansion_test.cc
  app/study_loader_test.cc
  app/study_plots_test.cc
  app/teleop_error_test.cc
  app/urdf_chain_loader_test.cc
  app/viewer_window_test.cc
  app/yaml_fields_test.cc
)
target_include_directories(app_tests PRIVATE ${urdfdom_INCLUDE_DIRS})
find_package(ZLIB REQUIRED)  # plots_test and png_deflate_test inflate PNGs' image data
target_link_libraries(app_tests PRIVATE teleop_app teleop_test_support teleop_kdl_support
  teleop_ipopt_support GTest::gtest_main teleop_warnings
  PkgConfig::ZSTD PkgConfig::LZ4  # tests/app/mcap_test_reader.h decompresses the chunks
  ZLIB::ZLIB)
# the plots' PNG library, by path: the test binaries are not beside it (GnuplotPngLibrary)
add_dependencies(app_tests teleop_gnuplot_png)
target_compile_definitions(app_tests PRIVATE
  TELEOP_GNUPLOT_PNG_LIBRARY="$<TARGET_FILE:teleop_gnuplot_png>")
gtest_discover_tests(app_tests PROPERTIES LABELS unit ENVIRONMENT "${TELEOP_TEST_ENV}"
  DISCOVERY_TIMEOUT 30)

# the app tests that start threads, or run code that does (device threads, the log's writer,
# run.mcap's compressor, the pty emulator, study workers): a binary of their own, so that the
# ThreadSanitizer build (tests/sanitize/thread_tests.txt) compiles only these
add_executable(app_thread_tests
  app/dynamixel_bus_test.cc
  app/dynamixel_robot_test.cc
  app/dynamixel_run_test.cc
  app/latest_value_test.cc
  app/mcap_writer_test.cc
  app/run_mcap_test.cc
  app/study_launcher_test.cc
  app/study_sweep_test.cc
  app/udp_stylus_test.cc
  app/udp_telemetry_test.cc
  app/wall_clock_pacer_test.cc
  app/mouse_stylus_test.cc
  app/background_writer_test.cc
  app/csv_log_writer_test.cc
  app/live_run_test.cc
  app/worker_pool_test.cc
)
target_link_libraries(app_thread_tests PRIVATE teleop_app teleop_test_support GTest::gtest_main
  teleop_warnings PkgConfig::ZSTD PkgConfig::LZ4)
gtest_discover_tests(app_thread_tests PROPERTIES LABELS unit ENVIRONMENT "${TELEOP_TEST_ENV}"
  DISCOVERY_TIMEOUT 30)

# the Touch backend (app/hardware/touch_device.cc) compiled against an emulator of the OpenHaptics
# HD API, always, so CI checks the real backend code without OpenHaptics installed
add_library(openhaptics_emulator STATIC support/openhaptics_emulator/hd_emulator.cc)
target_include_directories(openhaptics_emulator PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/support/openhaptics_emulator)
target_link_libraries(openhaptics_emulator PUBLIC Threads::Threads PRIVATE teleop_warnings)
add_executable(touch_tests
  app/touch_device_test.cc
  ${PROJECT_SOURCE_DIR}/app/hardware/touch_device.cc
)
target_include_directories(touch_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(touch_tests PRIVATE openhaptics_emulator teleop_core teleop_test_support
  GTest::gtest_main teleop_warnings)
gtest_discover_tests(touch_tests PROPERTIES LABELS unit ENVIRONMENT "${TELEOP_TEST_ENV}"
  DISCOVERY_TIMEOUT 30)

# integration: the shipped scenarios run headless, judged on summary and log
add_executable(integration_tests
  integration/baseline_test.cc
  integration/crash_safety_test.cc
  integration/interrupt_test.cc
  integration/run_outcome_test.cc
  integration/resource_bounds_test.cc
  integration/run_report_test.cc
  integration/run_plots_test.cc
  integration/sweep_test.cc
  integration/scenario_regression_test.cc
  integration/random_scenarios_test.cc
)
target_link_libraries(integration_tests PRIVATE teleop_app teleop_test_support GTest::gtest_main
  teleop_warnings)
# the interrupt tests signal a child `teleop run`: the built binary
add_dependencies(integration_tests teleop)
target_compile_definitions(integration_tests PRIVATE TELEOP_BINARY="$<TARGET_FILE:teleop>"
  $<$<BOOL:${TELEOP_WITH_RENDER}>:TELEOP_WITH_RENDER>)
gtest_discover_tests(integration_tests PROPERTIES LABELS integration ENVIRONMENT "${TELEOP_TEST_ENV}"
  DISCOVERY_TIMEOUT 30)
# soak (label soak): a minute of `teleop run --backend hardware` on a noisy emulated bus with a
# servo restart (tests/soak/soak.sh runs it longer)
add_executable(soak_tests soak/dynamixel_soak_test.cc)
target_link_libraries(soak_tests PRIVATE teleop_test_support GTest::gtest_main teleop_warnings)
add_dependencies(soak_tests teleop)
target_compile_definitions(soak_tests PRIVATE TELEOP_BINARY="$<TARGET_FILE:teleop>")
gtest_discover_tests(soak_tests PROPERTIES LABELS soak TIMEOUT 150
  ENVIRONMENT "${TELEOP_TEST_ENV}" DISCOVERY_TIMEOUT 30)

# the viewer (label viewer): `teleop run --view` under a private Xvfb each test starts and stops
# (tests/support/x_display.h), driven by xdotool; serial, as the real-time figures are measured
if(TELEOP_WITH_VIEWER)
  find_package(X11 REQUIRED)
  add_executable(viewer_tests viewer/viewer_test.cc support/x_display.cc)
  target_include_directories(viewer_tests PRIVATE ${X11_INCLUDE_DIR})
  target_link_libraries(viewer_tests PRIVATE teleop_app teleop_test_support GTest::gtest_main
    ${X11_LIBRARIES} teleop_warnings)
  add_dependencies(viewer_tests teleop)
  target_compile_definitions(viewer_tests PRIVATE TELEOP_BINARY="$<TARGET_FILE:teleop>")
  gtest_discover_tests(viewer_tests PROPERTIES LABELS viewer RUN_SERIAL TRUE TIMEOUT 120
    ENVIRONMENT "${TELEOP_TEST_ENV}" DISCOVERY_TIMEOUT 30)
endif()

# the live scenarios (scenarios/live/: a mouse or a Touch, until stopped) load and check in full
add_test(NAME shipped_live_scenarios
  COMMAND teleop validate ${PROJECT_SOURCE_DIR}/scenarios/live/mouse_box_press.yaml
    ${PROJECT_SOURCE_DIR}/scenarios/live/touch_box_press.yaml)
set_tests_properties(shipped_live_scenarios PROPERTIES LABELS unit TIMEOUT 60)

# the shipped studies (scenarios/studies/) load, expand and pass every run's check, with the
# number of runs their README findings are about
foreach(study IN ITEMS "coupling_stability 168" "command_rate 60" "filter_tuning 42")
  separate_arguments(study)
  list(GET study 0 name)
  list(GET study 1 runs)
  add_test(NAME shipped_study_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/study_dry_run_test.sh $<TARGET_FILE:teleop>
      ${PROJECT_SOURCE_DIR}/scenarios/studies/${name}.yaml ${name} ${runs}
      ${TELEOP_TEST_TMPDIR}/shipped_study_${name})
  set_tests_properties(shipped_study_${name} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

# the reports in a real browser: headless Chromium (Debian's chromium) driven by Node over the
# DevTools protocol (tests/js/browser_check.mjs); the video case needs a build that renders
find_program(TELEOP_CHROMIUM chromium)
find_program(TELEOP_NODE node)
if(TELEOP_CHROMIUM AND TELEOP_NODE)
  set(_browser_cases seiko study)
  if(TELEOP_WITH_RENDER)
    list(APPEND _browser_cases box_press)
  endif()
  foreach(case IN LISTS _browser_cases)
    add_test(NAME browser_report_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/js/browser_report_test.sh $<TARGET_FILE:teleop>
        ${PROJECT_SOURCE_DIR} ${TELEOP_TEST_TMPDIR}/browser_report_${case} ${case})
    set_tests_properties(browser_report_${case} PROPERTIES LABELS browser TIMEOUT 120
      ENVIRONMENT "CHROMIUM=${TELEOP_CHROMIUM}")
  endforeach()
else()
  message(STATUS "chromium or node not found: the browser tests of the reports are off")
endif()

# render: off-screen frames and video, only in builds that can render
if(TELEOP_WITH_RENDER)
  add_executable(render_tests render/render_test.cc render/arm_silhouette_test.cc)
  target_link_libraries(render_tests PRIVATE teleop_app teleop_test_support GTest::gtest_main
    teleop_warnings)
  gtest_discover_tests(render_tests PROPERTIES LABELS render ENVIRONMENT "${TELEOP_TEST_ENV}"
  DISCOVERY_TIMEOUT 30)
endif()

# slurm: the fixture slurm_cluster (its variables are set at the top of this file)
add_test(NAME slurm_cluster_start
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/slurm_cluster.sh start ${TELEOP_SLURM_DIR})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS slurm
  TIMEOUT 150)
add_test(NAME slurm_cluster_stop
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/slurm_cluster.sh stop ${TELEOP_SLURM_DIR})
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm
  TIMEOUT 60)
# a job array and an afterany job on it, as the Slurm launcher submits them
add_test(NAME slurm_cluster_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/slurm_smoke_test.sh
    ${TELEOP_TEST_TMPDIR}/slurm_smoke)
set_tests_properties(slurm_cluster_smoke PROPERTIES FIXTURES_REQUIRED slurm_cluster LABELS slurm
  ENVIRONMENT "SLURM_CONF=${TELEOP_SLURM_CONF}" TIMEOUT 180)
# the Slurm launcher: a study on the cluster against the local launcher (the jobs run the built
# binary that submitted them)
add_executable(slurm_tests slurm/slurm_launcher_test.cc)
target_link_libraries(slurm_tests PRIVATE teleop_app teleop_test_support GTest::gtest_main
  teleop_warnings)
add_dependencies(slurm_tests teleop)
# (the cluster's slurm.conf is compiled in: one ENVIRONMENT list of two entries does not survive
# gtest_discover_tests' PROPERTIES)
target_compile_definitions(slurm_tests PRIVATE TELEOP_BINARY="$<TARGET_FILE:teleop>"
  TELEOP_SLURM_CONF="${TELEOP_SLURM_CONF}")
gtest_discover_tests(slurm_tests PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster
  ENVIRONMENT "${TELEOP_TEST_ENV}" TIMEOUT 300 DISCOVERY_TIMEOUT 30)

if(NOT TELEOP_SANITIZE)
  add_subdirectory(bench)

  # fuzz: libFuzzer targets built with clang++, each fuzzed briefly by ctest (label fuzz)
  add_subdirectory(fuzz)

  # sanitizers (labels asan, tsan): the project built again with clang++ and -fsanitize in
  # build/sanitize/<kind>, and its tests run there (tests/sanitize/run_sanitized_suite.sh). ASan +
  # UBSan take the whole suite but the benchmarks and fuzz targets (already instrumented); TSan the
  # suites of tests/sanitize/thread_tests.txt. Each uses both cores, so it runs alone.
  set(_sanitized_options -DTELEOP_WITH_RENDER=${TELEOP_WITH_RENDER}
    -DTELEOP_WITH_VIEWER=${TELEOP_WITH_VIEWER} -DTELEOP_STRICT=${TELEOP_STRICT})
  set(_tsan_targets teleop app_thread_tests integration_tests touch_tests)
  if(TELEOP_WITH_RENDER)
    list(APPEND _tsan_targets render_tests)
  endif()
  if(TELEOP_WITH_VIEWER)
    list(APPEND _tsan_targets viewer_tests)
  endif()
  list(JOIN _tsan_targets "," _tsan_targets)
  foreach(kind IN ITEMS asan tsan)
    if(kind STREQUAL "asan")
      set(_targets all)
    else()
      set(_targets ${_tsan_targets})
    endif()
    add_test(NAME sanitize_${kind}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized_suite.sh ${kind}
        ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sanitize/${kind} ${TELEOP_CLANGXX}
        ${CMAKE_GENERATOR} ${_targets} ${_sanitized_options})
    set_tests_properties(sanitize_${kind} PROPERTIES LABELS ${kind} RUN_SERIAL TRUE TIMEOUT 2400)
  endforeach()
endif()

# run.mcap read by independent readers: Node.js with Foxglove's @mcap/core, @foxglove/rosmsg and
# @foxglove/rosmsg2-serialization (tests/js: package.json and its lock file, installed by
# scripts/setup.sh) validate a run's file and decode every message against its log.csv
find_program(TELEOP_NODE node)
if(TELEOP_NODE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/js/node_modules/@mcap/core)
  foreach(check IN ITEMS "box_press_zstd box_press zstd" "box_press_lz4 box_press lz4"
                         "seiko_press_zstd seiko_press zstd")
    separate_arguments(check)
    list(GET check 0 name)
    list(GET check 1 scenario)
    list(GET check 2 compression)
    add_test(NAME mcap_${name}
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/js/mcap_check.sh $<TARGET_FILE:teleop> ${TELEOP_NODE}
        ${TELEOP_TEST_TMPDIR}/mcap_${name} ${PROJECT_SOURCE_DIR}/scenarios/${scenario}.yaml
        ${compression} --set duration_s=1)
    set_tests_properties(mcap_${name} PROPERTIES LABELS mcap TIMEOUT 120)
  endforeach()
else()
  message(STATUS "node or tests/js/node_modules missing (scripts/setup.sh): no mcap tests")
endif()
