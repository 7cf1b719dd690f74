# teleop_core: C++17 and Eigen only. No MuJoCo, GL, YAML, files, clocks or device SDKs.
add_library(teleop_core STATIC
  dynamics/gravity.cc
  dynamics/static_derivatives.cc
  input/operator_hand.cc
  input/synthetic_trace.cc
  filter/one_euro_filter.cc
  command/command_stream.cc
  command/time_profile.cc
  haptics/haptic_device_spec.cc
  haptics/passivity_observer.cc
  haptics/virtual_coupling.cc
  ik/damped_least_squares.cc
  ik/pipeline_ik.cc
  ik/seiko_contact_switch.cc
  ik/seiko_ik.cc
  ik/qp/dense_qp.cc
  ik/resolved_rate_ik.cc
  ik/rotation_log.cc
  kinematics/serial_chain.cc
  kinematics/touch_kinematics.cc
  mapping/frame_mapping.cc
  pipeline.cc
)
target_include_directories(teleop_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teleop_core PUBLIC Eigen3::Eigen PRIVATE teleop_warnings)
