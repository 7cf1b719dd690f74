# teleop check baseline (app/study/check.h), written by teleop check
# --update-baseline from seiko_press/summary.json
tolerances:
  # |now - baseline| <= atol + rtol*|baseline| (app/study/check.h). The simulation is
  # deterministic: the same binary gives the same bits. The band only admits what another
  # compiler, CPU or vector width may change in the last bits of a value after thousands of ticks:
  # a -march=native -ffp-contract=fast build (AVX-512, FMA) moved 35 of the 135 figures of the
  # shipped scenarios, by at most 6.3e-13 relative and 3.5e-13 absolute (README.md, "Baselines").
  default: {rtol: 1.0e-9, atol: 1.0e-12}
runs:
  seiko_press:
    ticks: 9000
    tracking.rmse_m: 0.018260317858503412
    tracking.max_m: 0.029827530115057694
    tracking.rmse_after_1s_m: 0.019351353583598924
    contact.first_contact_s: 3.223
    contact.max_force_n: 5.095926866149481
    contact.ticks: 4116
    contact.force_oscillation_n: 0.09183240609437153
    feedback.max_force_n: 3.3
    feedback.free_space_rms_n: 0
    feedback.raw_free_space_rms_n: 2.0592258850884035
    feedback.contact_mean_n: 2.806249782903139
    feedback.saturated_ticks: 3214
    feedback.rise_after_contact_s: 0.0860000000000003
    feedback.final_n: 0
    feedback.rendered_stiffness_n_per_m: 398.402236546676
    feedback.transparency: 0.43031026584999726
    feedback.saturated_fraction: 0.7808551992225462
    feedback.force_lag_s: 0.069
    filter.raw_jitter_m: 0
    filter.filtered_jitter_m: 0.000621040835183793
    filter.lag_s: 0.145
    input.stale_fraction: 0
    haptics.energy_j: -0.02856176599643287
    haptics.min_energy_j: -0.02856176599643287
    seiko.max_residual_n_m: 4.854876269888565e-07
    seiko.max_torque_ratio: 0.36008784094452145
    seiko.max_effort_ratio: 0.3547129367490722
    seiko.qp_failures: 0
    seiko.contact_s: 4.0920000000000005
    seiko.max_target_n: 5
    seiko.steady_ticks: 2932
    seiko.steady_force_error_n: 0.09369017485902642
    seiko.steady_force_excess_n: -0.4063098251409736
