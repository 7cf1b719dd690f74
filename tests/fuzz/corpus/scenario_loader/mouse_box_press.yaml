# Teleoperate the simulated arm with the mouse, no Touch needed, until the window closes:
#   teleop run scenarios/live/mouse_box_press.yaml --view
# Ctrl + left drag moves the stylus in the camera's image plane (the blue target follows the
# pointer), Ctrl + wheel moves it in depth, C toggles the clutch. Drag the target down onto the
# orange box: the arm presses it and the orange arrow and the bar show the force a Touch would
# render. --record-trace FILE records the session for master.source: recorded.
name: mouse_box_press
duration_s: .inf
seed: 7
rates: {haptic_hz: 1000, command_hz: 40, physics_dt_s: 0.001}
robot:
  backend: sim
  # tool pointing down, 25 cm above the floor over the box centre (x = 0.40 m)
  q_initial: [0, 0.137814, -0.174219, 0, 1.607202, 0]
master:
  source: mouse
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: true, min_cutoff_hz: 1.0, beta: 0.007, d_cutoff_hz: 1.0}
ik: {solver: rrmc, feedback: model, k_t_per_s: 20, k_r_per_s: 20}
command: {moving_time_s: 0.15, accel_time_s: 0.075}
haptics: {stiffness_n_per_m: 400, deadband_m: 0.003, damping_ns_per_m: 2, max_force_n: 3.3,
          reference: expected}
