# How much tracking error and free-space drag does the command rate cost, and how much the servos'
# moving time? And does the coupling's "expected" reference remove the drag at every rate?
#
# free_motion: the stylus circles in free space (6 cm radius at the arm, 0.25 Hz), the operator's
# hand model on. The arm gets a joint command at rates.command_hz; each Dynamixel goal is reached
# along a time-based profile of command.moving_time_s (accel_time_s stays at its default 0.075 s,
# clamped to half the moving time below 0.15 s as the firmware does), so the arm lags the target
# by about the moving time. The coupling renders that lag as drag with
# haptics.reference: raw (spring to the mapped target); expected (spring to the arm position the
# commands should give) renders only what the commands cannot explain.
#
# Varied: the command rate (10–1000 Hz), the moving time (25–300 ms) and the reference. Plots:
# tracking.rmse_m (end effector against the mapped target) and feedback.free_space_rms_n (the
# force the hand feels in free space) against the moving time, a line per rate and reference, and
# both as heatmaps over command rate × moving time, a panel per reference.
#
#   build/app/teleop sweep scenarios/studies/command_rate.yaml --jobs 2
#
# 60 runs. The raw runs and the slow expected ones fail the scenario's drag bound (0.05 N) by
# design, so the sweep exits 1. Findings: README.md, "Shipped studies".
name: command_rate
scenarios: ../free_motion.yaml
grid:
  haptics.reference: [raw, expected]
  command.moving_time_s: [0.025, 0.05, 0.1, 0.15, 0.3]
  rates.command_hz: [10, 20, 40, 100, 250, 1000]
figures: [tracking.rmse_m, tracking.max_m, feedback.free_space_rms_n, feedback.raw_free_space_rms_n,
          feedback.max_force_n, haptics.energy_j]
plot:
  - {figure: tracking.rmse_m, x: command.moving_time_s}
  - {figure: feedback.free_space_rms_n, x: command.moving_time_s}
  - {figure: tracking.rmse_m, x: rates.command_hz, y: command.moving_time_s}
  - {figure: feedback.free_space_rms_n, x: rates.command_hz, y: command.moving_time_s}
