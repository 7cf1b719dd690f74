# The stylus circles in free space in front of the arm; the gripper never reaches the box.
# The feedback must stay near zero: the "expected" reference absorbs the 40 Hz / moving_time lag
# that the original raw-target law feels as drag (reported as feedback.raw_free_space_rms_n).
name: free_motion
duration_s: 8.0
seed: 3
robot:
  # gripper level, 30 cm above the floor at x = 0.35 m
  q_initial: [0, -0.543559, 0.935556, 0, -0.391997, 0]
master:
  source: synthetic
  synthetic:
    kind: circle
    radius_m: 0.03        # 6 cm for the arm
    frequency_hz: 0.25
    axis: [0, 0, 1]       # device x-y plane: the robot's vertical y-z plane in front of it
    tremor: {amplitude_m: 0.0003, noise_m: 0.00005}
  operator: {enabled: true}
mapping: {scale: 2.0, rotation: touch_to_robot}
ik: {k_t_per_s: 20, k_r_per_s: 20}
haptics: {stiffness_n_per_m: 400, deadband_m: 0.003, damping_ns_per_m: 2, reference: expected}
expect:
  contact.ticks: {max: 0}
  feedback.free_space_rms_n: {max: 0.05}
  feedback.max_force_n: {max: 0.5}
