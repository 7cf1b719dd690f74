# The classic resolved-rate demo: the end effector draws a 5 cm radius circle at 0.2 Hz in a
# horizontal plane, from the analytic Cartesian velocity feed-forward plus feedback on the
# measured end effector, the Jacobian taken every step and integrated into joint goals. The servo
# model is the real one (time profile, sag, damping lag): the loop closes on the measured arm and
# the servo feed-forward cancels sag and damping lag. Commands go at 200 Hz with a 20 ms profile;
# the variant reports the same circle at the original 40 Hz / 0.15 s settings.
name: rrmc_circle
duration_s: 11.0
seed: 1
rates: {haptic_hz: 1000, command_hz: 200, physics_dt_s: 0.001}
robot:
  q_initial: [0, -0.543559, 0.935556, 0, -0.391997, 0]   # gripper level at (0.35, 0, 0.30)
master:
  source: synthetic
  synthetic:
    kind: circle
    radius_m: 0.025     # ×2: 5 cm for the arm
    frequency_hz: 0.2
    axis: [0, 1, 0]     # device x-z plane: the robot's horizontal plane
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: false}   # the analytic trace and its exact velocity go straight in
ik: {feedback: measured, k_t_per_s: 10, k_r_per_s: 10, gravity_compensation: true,
     velocity_compensation: true}
command: {moving_time_s: 0.02, accel_time_s: 0.01}
expect:
  tracking.rmse_after_1s_m: {max: 0.001}
variants:
  - name: original_40hz
    set: ["rates.command_hz=40", "command.moving_time_s=0.15", "command.accel_time_s=0.075"]
