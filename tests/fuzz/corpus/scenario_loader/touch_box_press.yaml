# A Geomagic Touch drives the simulated arm, live, until the window closes:
#   teleop run scenarios/live/touch_box_press.yaml --view
# Needs a build with OpenHaptics (-DTELEOP_WITH_OPENHAPTICS=ON) and the Touch driver; the loop
# runs on the wall clock at 1 kHz, as the Touch's servo thread does. Press the box and feel it.
# Button 1 is the indexing clutch.
name: touch_box_press
duration_s: .inf
seed: 7
rates: {haptic_hz: 1000, command_hz: 40, physics_dt_s: 0.001}
robot:
  backend: sim
  q_initial: [0, 0.137814, -0.174219, 0, 1.607202, 0]
master:
  source: touch
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: true, min_cutoff_hz: 1.0, beta: 0.007, d_cutoff_hz: 1.0}
ik: {solver: rrmc, feedback: model, k_t_per_s: 20, k_r_per_s: 20}
command: {moving_time_s: 0.15, accel_time_s: 0.075}
# 400 N/m robot side is 200 N/m at the stylus (scale 2), well below the Touch's ~1 N/mm
haptics: {stiffness_n_per_m: 400, deadband_m: 0.003, damping_ns_per_m: 2, max_force_n: 3.3,
          reference: expected}
