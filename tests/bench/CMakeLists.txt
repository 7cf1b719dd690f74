# Google Benchmark programs: built with the tests, run by hand (they measure, they do not assert).
#   build/tests/bench/kinematics_bench
#   build/tests/bench/ik_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)

add_executable(kinematics_bench kinematics_bench.cc)
target_link_libraries(kinematics_bench PRIVATE teleop_app teleop_kdl_support benchmark::benchmark
  teleop_warnings)

#   build/tests/bench/filter_bench
add_executable(filter_bench filter_bench.cc)
target_link_libraries(filter_bench PRIVATE teleop_core benchmark::benchmark teleop_warnings)
# force feedback tick (core only):  build/tests/bench/haptics_bench
add_executable(haptics_bench haptics_bench.cc)
target_link_libraries(haptics_bench PRIVATE teleop_core benchmark::benchmark teleop_warnings)
add_executable(ik_bench ik_bench.cc)
target_link_libraries(ik_bench PRIVATE teleop_app teleop_kdl_support benchmark::benchmark
