# Replays a recorded stylus trace exactly, sample for sample: traces/press_demo.csv was recorded
# from box_press (synthetic press with the operator-hand model) with
#   teleop run scenarios/box_press.yaml --record-trace scenarios/traces/press_demo.csv
# The recording already holds the operator's reaction to the force, so the replay runs open loop.
name: recorded_replay
duration_s: 8.5
seed: 7
robot:
  q_initial: [0, 0.137814, -0.174219, 0, 1.607202, 0]
master:
  source: recorded
  recorded: {file: traces/press_demo.csv}
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: true, min_cutoff_hz: 1.0, beta: 0.007, d_cutoff_hz: 1.0}
ik: {k_t_per_s: 20, k_r_per_s: 20}
haptics: {stiffness_n_per_m: 400, deadband_m: 0.003, damping_ns_per_m: 2, max_force_n: 3.3}
expect:
  contact.first_contact_s: {min: 1.0, max: 6.0}
  feedback.max_force_n: {min: 0.5, max: 3.3}
  feedback.free_space_rms_n: {max: 0.05}
  feedback.final_n: {max: 0.01}
