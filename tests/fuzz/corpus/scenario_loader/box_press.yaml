# Approach the box, press its top with the gripper, retreat. The operator model is on, so the
# feedback force pushes the hand back while the arm is blocked by the box.
# Device frame D: +X right, +Y up, +Z toward the operator; robot down is device −Y (scale 2).
name: box_press
duration_s: 8.5
seed: 7
rates: {haptic_hz: 1000, command_hz: 40, physics_dt_s: 0.001}
robot:
  backend: sim
  # tool pointing down, 25 cm above the floor over the box centre (x = 0.40 m)
  q_initial: [0, 0.137814, -0.174219, 0, 1.607202, 0]
master:
  source: synthetic
  synthetic:
    kind: approach_and_press
    start_m: [0, 0, 0]
    above_m: [0, -0.05, 0]   # robot target 10 cm lower: 2.4 cm above the box top
    press_m: [0, -0.08, 0]   # another 6 cm: 3.6 cm into the box, a brisk press
    start_delay_s: 0.5
    approach_s: 1.5
    descend_s: 0.8
    hold_s: 2.0
    ascend_s: 1.5
    retreat_s: 1.0
  operator: {enabled: true, mass_kg: 0.25, stiffness_n_per_m: 300, damping_ns_per_m: 5}
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: true, min_cutoff_hz: 1.0, beta: 0.007, d_cutoff_hz: 1.0}
ik: {solver: rrmc, feedback: model, k_t_per_s: 20, k_r_per_s: 20}
command: {moving_time_s: 0.15, accel_time_s: 0.075}
# 400 N/m robot side is 200 N/m at the stylus (scale 2), well below the Touch's ~1 N/mm
haptics: {stiffness_n_per_m: 400, deadband_m: 0.003, damping_ns_per_m: 2, max_force_n: 3.3,
          reference: expected}
expect:
  contact.first_contact_s: {min: 1.0, max: 6.0}
  feedback.max_force_n: {min: 0.5, max: 3.3}
  feedback.rise_after_contact_s: {min: 0, max: 0.05}
  feedback.free_space_rms_n: {max: 0.05}
  feedback.final_n: {max: 0.01}
