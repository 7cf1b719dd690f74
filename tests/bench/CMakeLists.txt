# Google Benchmark programs: built with the tests, run by hand (they measure, they do not assert).
# Each prints medians with: --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)

# FK and Jacobian against KDL:  build/tests/bench/kinematics_bench
add_executable(kinematics_bench kinematics_bench.cc)
target_link_libraries(kinematics_bench PRIVATE teleop_app teleop_kdl_support benchmark::benchmark
  teleop_warnings)

# the 1€ filter:  build/tests/bench/filter_bench
add_executable(filter_bench filter_bench.cc)
target_link_libraries(filter_bench PRIVATE teleop_core benchmark::benchmark teleop_warnings)

# force feedback tick (core only):  build/tests/bench/haptics_bench
add_executable(haptics_bench haptics_bench.cc)
target_link_libraries(haptics_bench PRIVATE teleop_core benchmark::benchmark teleop_warnings)

# Jacobian + DLS step against KDL's ChainIkSolverVel_wdls:  build/tests/bench/ik_bench
add_executable(ik_bench ik_bench.cc)
target_link_libraries(ik_bench PRIVATE teleop_app teleop_kdl_support benchmark::benchmark
  teleop_warnings)

# one pipeline tick (issue bar: median <= 5 us):  build/tests/bench/pipeline_bench
add_executable(pipeline_bench pipeline_bench.cc)
target_link_libraries(pipeline_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# frames per second of render + encode vs MuJoCo's record.cc approach:  build/tests/bench/render_bench
if(TELEOP_WITH_RENDER)
  add_executable(render_bench render_bench.cc)
  target_link_libraries(render_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)
endif()

# one live-telemetry datagram of the full log row:  build/tests/bench/telemetry_bench
add_executable(telemetry_bench telemetry_bench.cc)
target_link_libraries(telemetry_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# g, G = dg/dq and K_F, the static terms of a SEIKO tick:  build/tests/bench/gravity_bench
add_executable(gravity_bench gravity_bench.cc)
target_link_libraries(gravity_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# one SEIKO step (issue bar: median <= 25 us):  build/tests/bench/seiko_bench
add_executable(seiko_bench seiko_bench.cc)
target_link_libraries(seiko_bench PRIVATE teleop_app teleop_ipopt_support benchmark::benchmark
  teleop_warnings)

# one SEIKO-sized QP (9 vars, 3 eq, 36 ineq): ours vs Ipopt:  build/tests/bench/qp_bench
add_executable(qp_bench qp_bench.cc)
target_link_libraries(qp_bench PRIVATE teleop_core teleop_ipopt_support benchmark::benchmark
  teleop_warnings)

# a run's Session from a loaded RigModel (issue bar: <= 1 ms) vs building the model:
#   build/tests/bench/session_bench
add_executable(session_bench session_bench.cc)
target_link_libraries(session_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# one tick of the interaction figures (haptics, oscillation, stiffness, lag):
#   build/tests/bench/interaction_bench
add_executable(interaction_bench interaction_bench.cc)
target_link_libraries(interaction_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# a 10,000-run study expanded and checked (issue bar: in seconds):  build/tests/bench/study_bench
add_executable(study_bench study_bench.cc)
target_link_libraries(study_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# the latency from the Touch's servo callback to its rendered force, the real backend against the
# OpenHaptics emulator with the simulated arm in the loop:  build/tests/bench/touch_latency_bench
add_executable(touch_latency_bench touch_latency_bench.cc
  ${PROJECT_SOURCE_DIR}/app/hardware/touch_device.cc)
target_link_libraries(touch_latency_bench PRIVATE teleop_app openhaptics_emulator teleop_warnings)

# writing a run's report.html (box_press as shipped):  build/tests/bench/html_report_bench
add_executable(html_report_bench html_report_bench.cc)
target_link_libraries(html_report_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# a whole box_press tick against bare mj_step on the same scene, and the sinks' share of it
# (issue bar: the tick <= 1.5x mj_step):  build/tests/bench/tick_bench
add_executable(tick_bench tick_bench.cc)
target_link_libraries(tick_bench PRIVATE teleop_app benchmark::benchmark teleop_warnings)

# compressing a run's four plots: PngDeflate against zlib's levels 1 and 3:
#   build/tests/bench/png_deflate_bench
find_package(ZLIB REQUIRED)
add_executable(png_deflate_bench png_deflate_bench.cc)
target_link_libraries(png_deflate_bench PRIVATE teleop_app benchmark::benchmark ZLIB::ZLIB
  teleop_warnings)
add_dependencies(png_deflate_bench teleop_gnuplot_png)
target_compile_definitions(png_deflate_bench PRIVATE
  TELEOP_GNUPLOT_PNG_LIBRARY="$<TARGET_FILE:teleop_gnuplot_png>")
