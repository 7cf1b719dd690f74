# teleop check baseline (app/study/check.h), written by teleop check
# --update-baseline from recorded_replay/summary.json
tolerances:
  # |now - baseline| <= atol + rtol*|baseline| (app/study/check.h). The simulation is
  # deterministic: the same binary gives the same bits. The band only admits what another
  # compiler, CPU or vector width may change in the last bits of a value after thousands of ticks:
  # a -march=native -ffp-contract=fast build (AVX-512, FMA) moved 35 of the 135 figures of the
  # shipped scenarios, by at most 6.3e-13 relative and 3.5e-13 absolute (README.md, "Baselines").
  default: {rtol: 1.0e-9, atol: 1.0e-12}
runs:
  recorded_replay:
    ticks: 8500
    tracking.rmse_m: 0.014406575331185917
    tracking.max_m: 0.030046006888100153
    tracking.rmse_after_1s_m: 0.015315100727899733
    contact.first_contact_s: 2.621
    contact.max_force_n: 15.55494127550788
    contact.ticks: 3073
    contact.force_oscillation_n: 0.299152620699206
    feedback.max_force_n: 3.3
    feedback.free_space_rms_n: 0
    feedback.raw_free_space_rms_n: 2.1103922497255354
    feedback.contact_mean_n: 3.1209476402489273
    feedback.saturated_ticks: 2787
    feedback.rise_after_contact_s: 0.04499999999999993
    feedback.final_n: 0
    feedback.rendered_stiffness_n_per_m: 394.04651593899956
    feedback.transparency: 0.32326098492670896
    feedback.saturated_fraction: 0.9069313374552554
    feedback.force_lag_s: 0.072
    filter.raw_jitter_m: null
    filter.filtered_jitter_m: null
    filter.lag_s: null
    input.stale_fraction: 0
    haptics.energy_j: -0.04745261020300261
    haptics.min_energy_j: -0.04749727153790517
