# Dynamixel Protocol 2.0 packets: std only, shared by the arm backend, its emulator and fuzz targets
add_library(teleop_dynamixel_protocol STATIC hardware/dynamixel_protocol.cc)
target_include_directories(teleop_dynamixel_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teleop_dynamixel_protocol PRIVATE teleop_warnings)

# the version and the git commit the binary is built from (app/build_info.h): the script runs at
# every build and rewrites build_info.cc only when its text changes, so a new commit is picked up
# without re-running CMake and an unchanged one recompiles nothing
find_package(Git QUIET)
set(TELEOP_BUILD_INFO_CC ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
add_custom_target(teleop_build_info_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/build_info.cc.in -DOUTPUT=${TELEOP_BUILD_INFO_CC}
    -DVERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -P ${PROJECT_SOURCE_DIR}/app/write_build_info.cmake
  BYPRODUCTS ${TELEOP_BUILD_INFO_CC}
  COMMENT "Reading the git commit for app/build_info.h"
  VERBATIM)
add_library(teleop_build_info STATIC ${TELEOP_BUILD_INFO_CC})
add_dependencies(teleop_build_info teleop_build_info_source)
target_include_directories(teleop_build_info PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teleop_build_info PRIVATE teleop_warnings)

# the report pages' style and scripts and Chart.js (Debian libjs-chart.js), compiled into the
# binary (app/report/report_assets.h), so every report.html is self-contained and `teleop` needs
# no asset at run time; the generated source is remade when one of them changes
find_file(TELEOP_CHARTJS chart.min.js PATHS /usr/share/javascript/chart.js NO_DEFAULT_PATH
  DOC "Chart.js 3 (chart.min.js), inlined into run reports")
if(NOT TELEOP_CHARTJS)
  message(FATAL_ERROR "Chart.js was not found (/usr/share/javascript/chart.js/chart.min.js): "
    "install Debian's libjs-chart.js (scripts/setup.sh), or point -DTELEOP_CHARTJS=<chart.min.js> "
    "at a Chart.js 3 UMD build.")
endif()
set(TELEOP_REPORT_PAGE ${CMAKE_CURRENT_SOURCE_DIR}/report/report_page)
set(TELEOP_REPORT_ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/report_assets_data.cc)
set(_report_assets ${TELEOP_CHARTJS} ${TELEOP_REPORT_PAGE}/report.css
  ${TELEOP_REPORT_PAGE}/run_report.js ${TELEOP_REPORT_PAGE}/study_report.js)
add_custom_command(OUTPUT ${TELEOP_REPORT_ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${TELEOP_REPORT_ASSETS_CC}
    "-DASSETS=ChartJs=${TELEOP_CHARTJS}|ReportCss=${TELEOP_REPORT_PAGE}/report.css|RunReportJs=${TELEOP_REPORT_PAGE}/run_report.js|StudyReportJs=${TELEOP_REPORT_PAGE}/study_report.js"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_assets.cmake
  DEPENDS ${_report_assets} ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_assets.cmake
  COMMENT "Embedding the report pages' assets"
  VERBATIM)

# teleop_app: everything with a file, a model format, a simulator or a command line.
add_library(teleop_app STATIC
  cli/check_command.cc
  cli/cli.cc
  cli/filter_command.cc
  cli/run_command.cc
  cli/seiko_command.cc
  cli/report_exception.cc
  cli/suggest.cc
  cli/sweep_command.cc
  io/time_series_csv.cc
  sources/faulty_link.cc
  sources/recorded_trace.cc
  sources/simulated_stylus.cc
  viewer/mouse_stylus.cc
  cli/fk_command.cc
  hardware/dynamixel_bus.cc
  hardware/dynamixel_robot.cc
  hardware/serial_port.cc
  hardware/udp_stylus.cc
  hardware/udp_stylus_datagram.cc
  model/source_tree.cc
  model/urdf_chain_loader.cc
  report/atomic_file.cc
  report/background_writer.cc
  report/csv_log_writer.cc
  report/json_writer.cc
  report/junit_writer.cc
  report/markup_escape.cc
  report/mcap_writer.cc
  report/ros2_messages.cc
  report/gnuplot.cc
  report/plots.cc
  report/png_deflate.cc
  report/html_report.cc
  report/report_assets.cc
  report/series_decimation.cc
  report/udp_telemetry.cc
  # the decorations the video and the live window share: mjv_ geoms only, no OpenGL, so every
  # build has them (and their test)
  render/scene_decorations.cc
  run/interaction_metrics.cc
  run/run_metrics.cc
  run/scenario_inputs_check.cc
  run/figure_catalog.cc
  run/interrupt.cc
  run/output_estimate.cc
  run/realtime_priority.cc
  run/rig_model.cc
  run/run_mcap.cc
  run/scenario_runner.cc
  run/seiko_metrics.cc
  run/session.cc
  run/tick_log.cc
  run/tick_sinks.cc
  run/wall_clock_pacer.cc
  scenario/scenario_loader.cc
  scenario/yaml_fields.cc
  sim/mujoco_handles.cc
  sim/mujoco_log.cc
  sim/mujoco_robot.cc
  sim/mujoco_world.cc
  sim/scene_model.cc
  study/check.cc
  study/local_launcher.cc
  study/slurm_launcher.cc
  study/study_results.cc
  study/worker_pool.cc
  study/results_table.cc
  study/study_expansion.cc
  study/study_loader.cc
  study/study_plots.cc
  study/study_report.cc
  ${TELEOP_REPORT_ASSETS_CC}
)
target_include_directories(teleop_app PUBLIC ${PROJECT_SOURCE_DIR} ${urdfdom_INCLUDE_DIRS})
# the checkout's path, on the one file that answers for it: on every file it would make each
# checkout's objects differ, and a compiler cache could share none between checkouts
set_source_files_properties(model/source_tree.cc PROPERTIES
  COMPILE_DEFINITIONS TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(teleop_app
  PUBLIC teleop_core teleop_dynamixel_protocol teleop_build_info mujoco::mujoco yaml-cpp
  PRIVATE ${urdfdom_LIBRARIES} CLI11::CLI11 Threads::Threads teleop_warnings)

# run.mcap's chunk compression (app/report/mcap_writer.h): Debian's libzstd-dev and liblz4-dev;
# its CRC-32 is zlib's (zlib1g-dev)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)
target_link_libraries(teleop_app PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)

# rendering: OSMesa (software GL) for MuJoCo's off-screen buffer, ffmpeg for the video
if(TELEOP_WITH_RENDER)
  find_library(OSMESA_LIBRARY OSMesa REQUIRED)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
  target_sources(teleop_app PRIVATE
    render/offscreen_recorder.cc
    render/osmesa_context.cc
    render/video_encoder.cc
    run/video_recording.cc)
  target_include_directories(teleop_app PRIVATE ${OSMESA_INCLUDE_DIR})
  # OSMesa is dlopen()ed by render/osmesa_context.cc when a video is made, not linked
  target_link_libraries(teleop_app PRIVATE ${CMAKE_DL_LIBS})
else()
  target_sources(teleop_app PRIVATE run/video_recording_disabled.cc)
endif()

# the live window of `teleop run --view`: GLFW (Debian libglfw3-dev) and MuJoCo's renderer on the
# window's OpenGL context (MuJoCo loads the GL functions itself); without it --view is a clear error
if(TELEOP_WITH_VIEWER)
  find_package(glfw3 3.3 REQUIRED)
  target_sources(teleop_app PRIVATE viewer/viewer_window.cc)
  target_link_libraries(teleop_app PRIVATE glfw)
  target_compile_definitions(teleop_app PUBLIC TELEOP_HAVE_VIEWER=1)
else()
  target_sources(teleop_app PRIVATE viewer/viewer_window_disabled.cc)
endif()

# the Geomagic Touch through OpenHaptics; without it master.source: touch is a clear error
if(TELEOP_WITH_OPENHAPTICS)
  target_sources(teleop_app PRIVATE hardware/touch_device.cc)
  target_include_directories(teleop_app PRIVATE ${OPENHAPTICS_INCLUDE_DIR})
  target_link_libraries(teleop_app PRIVATE ${OPENHAPTICS_HD_LIBRARY})
  target_compile_definitions(teleop_app PUBLIC TELEOP_HAVE_OPENHAPTICS=1)
endif()

add_executable(teleop main.cc)
target_link_libraries(teleop PRIVATE teleop_app teleop_warnings)

# libteleop_gnuplot_png.so (app/report/gnuplot_png_preload.cc): preloaded into gnuplot by
# GnuplotProcess, it writes the image data of gnuplot's RGB PNGs itself (report/png_deflate.cc)
# and every other PNG at zlib level 3 with the None filter: the same pixels, a fraction of
# libpng's time. Found at run time beside `teleop`, so it is built with it, into the same folder.
# Never instrumented: it runs inside gnuplot, which is not (an ASan runtime must come first).
add_library(teleop_gnuplot_png MODULE report/gnuplot_png_preload.cc report/png_deflate.cc)
set_target_properties(teleop_gnuplot_png PROPERTIES PREFIX "lib" OUTPUT_NAME teleop_gnuplot_png
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} COMPILE_OPTIONS "" LINK_OPTIONS "")
target_include_directories(teleop_gnuplot_png PRIVATE ${PROJECT_SOURCE_DIR})
target_link_options(teleop_gnuplot_png PRIVATE -Wl,--as-needed)
target_link_libraries(teleop_gnuplot_png PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB teleop_warnings)
set_target_properties(teleop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(teleop teleop_gnuplot_png)
