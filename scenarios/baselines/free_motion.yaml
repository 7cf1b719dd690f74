# teleop check baseline (app/study/check.h), written by teleop check
# --update-baseline from free_motion/summary.json
tolerances:
  # |now - baseline| <= atol + rtol*|baseline| (app/study/check.h). The simulation is
  # deterministic: the same binary gives the same bits. The band only admits what another
  # compiler, CPU or vector width may change in the last bits of a value after thousands of ticks:
  # a -march=native -ffp-contract=fast build (AVX-512, FMA) moved 35 of the 135 figures of the
  # shipped scenarios, by at most 6.3e-13 relative and 3.5e-13 absolute (README.md, "Baselines").
  default: {rtol: 1.0e-9, atol: 1.0e-12}
runs:
  free_motion:
    ticks: 8000
    tracking.rmse_m: 0.016323278378294653
    tracking.max_m: 0.017447798425248892
    tracking.rmse_after_1s_m: 0.016613438189691722
    contact.first_contact_s: null
    contact.max_force_n: 0
    contact.ticks: 0
    contact.force_oscillation_n: null
    feedback.max_force_n: 0
    feedback.free_space_rms_n: 0
    feedback.raw_free_space_rms_n: 3.2274387728433362
    feedback.contact_mean_n: null
    feedback.saturated_ticks: 0
    feedback.rise_after_contact_s: null
    feedback.final_n: 0
    feedback.rendered_stiffness_n_per_m: null
    feedback.transparency: null
    feedback.saturated_fraction: null
    feedback.force_lag_s: null
    filter.raw_jitter_m: null
    filter.filtered_jitter_m: null
    filter.lag_s: null
    input.stale_fraction: 0
    haptics.energy_j: 0
    haptics.min_energy_j: 0
