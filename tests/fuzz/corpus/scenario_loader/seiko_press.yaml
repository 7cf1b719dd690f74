# SEIKO presses the box top: the operator's push beyond the surface becomes a target normal force
# (k_push·(depth − δ), capped at 5 N), so the descend, hold and ascend of the stylus make a
# 0 → 5 N → 0 ramp. SEIKO solves the posture, the joint torques and the contact force together;
# the servos get θ_cmd = q_d + K⁻¹·τ_d. The stylus trace is kinematic (no operator model), so the
# target is the same on every run.
# Device frame D: +X right, +Y up, +Z toward the operator; robot down is device −Y (scale 2).
name: seiko_press
duration_s: 9.0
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
    press_m: [0, -0.073, 0]  # 2.2 cm into the box (robot side): past the 5 N cap
    start_delay_s: 0.5
    approach_s: 1.5
    descend_s: 2.0
    hold_s: 2.0
    ascend_s: 2.0
    retreat_s: 1.0
  operator: {enabled: false}
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: true, min_cutoff_hz: 1.0, beta: 0.007, d_cutoff_hz: 1.0}
ik:
  solver: seiko
  seiko:
    posture_rad: [0, 0.137814, -0.174219, 0, 1.607202, 0]
    force_rate_n_per_s: 20
    max_normal_force_n: 20
    torque_limit_fraction: 0.65
    onset_force_n: 0.5
    push_stiffness_n_per_m: 400   # the coupling's stiffness and deadband: the push the
    push_deadband_m: 0.003        # operator feels through the raw law is the target force
    max_target_force_n: 5
command: {moving_time_s: 0.15, accel_time_s: 0.075}
haptics: {stiffness_n_per_m: 400, deadband_m: 0.003, damping_ns_per_m: 2, max_force_n: 3.3,
          reference: expected}
expect:
  contact.first_contact_s: {min: 2.0, max: 5.0}
  seiko.max_target_n: {min: 4.99, max: 5.01}          # the ramp reaches its 5 N cap
  seiko.max_residual_n_m: {max: 1.0e-6}               # issue bar
  seiko.steady_ticks: {min: 1000}                     # at least a second of steady pressing
  seiko.steady_force_excess_n: {max: 0}               # within 10 % or 0.3 N of the target
  seiko.max_torque_ratio: {max: 1}                    # τ_d within 0.65 × the URDF effort
  seiko.max_effort_ratio: {max: 1}                    # measured torques within the URDF effort
  seiko.qp_failures: {max: 0}
  feedback.final_n: {max: 0.01}
