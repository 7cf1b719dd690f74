# teleop check baseline (app/study/check.h), written by teleop check
# --update-baseline from rrmc_circle/summary.json
tolerances:
  # |now - baseline| <= atol + rtol*|baseline| (app/study/check.h). The simulation is
  # deterministic: the same binary gives the same bits. The band only admits what another
  # compiler, CPU or vector width may change in the last bits of a value after thousands of ticks:
  # a -march=native -ffp-contract=fast build (AVX-512, FMA) moved 35 of the 135 figures of the
  # shipped scenarios, by at most 6.3e-13 relative and 3.5e-13 absolute (README.md, "Baselines").
  default: {rtol: 1.0e-9, atol: 1.0e-12}
runs:
  rrmc_circle:
    ticks: 11000
    tracking.rmse_m: 0.00036565566835898425
    tracking.max_m: 0.0017779350280904506
    tracking.rmse_after_1s_m: 0.0003498361798085866
    contact.first_contact_s: null
    contact.max_force_n: 0
    contact.ticks: 0
    contact.force_oscillation_n: null
    feedback.max_force_n: 0.08957634067366867
    feedback.free_space_rms_n: 0.003137462249437975
    feedback.raw_free_space_rms_n: 0
    feedback.contact_mean_n: null
    feedback.saturated_ticks: 0
    feedback.rise_after_contact_s: null
    feedback.final_n: 0
    feedback.rendered_stiffness_n_per_m: null
    feedback.transparency: null
    feedback.saturated_fraction: null
    feedback.force_lag_s: null
    filter.raw_jitter_m: 0
    filter.filtered_jitter_m: 0
    filter.lag_s: 0
    input.stale_fraction: 0
    haptics.energy_j: -4.830961019739344e-05
    haptics.min_energy_j: -4.830961019739344e-05
    variants.original_40hz.ticks: 11000
    variants.original_40hz.tracking.rmse_m: 0.0015053468193320866
    variants.original_40hz.tracking.max_m: 0.006504157901557227
    variants.original_40hz.tracking.rmse_after_1s_m: 0.0010989946882976628
    variants.original_40hz.contact.first_contact_s: null
    variants.original_40hz.contact.max_force_n: 0
    variants.original_40hz.contact.ticks: 0
    variants.original_40hz.contact.force_oscillation_n: null
    variants.original_40hz.feedback.max_force_n: 0
    variants.original_40hz.feedback.free_space_rms_n: 0
    variants.original_40hz.feedback.raw_free_space_rms_n: 0.021980865728450667
    variants.original_40hz.feedback.contact_mean_n: null
    variants.original_40hz.feedback.saturated_ticks: 0
    variants.original_40hz.feedback.rise_after_contact_s: null
    variants.original_40hz.feedback.final_n: 0
    variants.original_40hz.feedback.rendered_stiffness_n_per_m: null
    variants.original_40hz.feedback.transparency: null
    variants.original_40hz.feedback.saturated_fraction: null
    variants.original_40hz.feedback.force_lag_s: null
    variants.original_40hz.filter.raw_jitter_m: 0
    variants.original_40hz.filter.filtered_jitter_m: 0
    variants.original_40hz.filter.lag_s: 0
    variants.original_40hz.input.stale_fraction: 0
    variants.original_40hz.haptics.energy_j: 0
    variants.original_40hz.haptics.min_energy_j: 0
