# A slow stylus sweep with 8–12 Hz hand tremor and sensor noise added. The summary compares the
# raw and the 1€-filtered stylus against the intended motion (filter.raw_jitter_m,
# filter.filtered_jitter_m) and the delay the filter adds (filter.lag_s).
name: tremor_filtering
duration_s: 8.0
seed: 5
robot:
  q_initial: [0, -0.543559, 0.935556, 0, -0.391997, 0]
master:
  source: synthetic
  synthetic:
    kind: line
    start_m: [-0.015, 0, 0]
    end_m: [0.015, 0, 0]      # 3 cm across, there and back every 4 s
    period_s: 4.0
    tremor: {amplitude_m: 0.001, min_hz: 8, max_hz: 12, noise_m: 0.0002}
mapping: {scale: 2.0, rotation: touch_to_robot}
filter: {enabled: true, min_cutoff_hz: 1.0, beta: 0.5, d_cutoff_hz: 1.0}
ik: {k_t_per_s: 20, k_r_per_s: 20}
# β opens the cutoff by 0.5 Hz per m/s of filtered stylus speed. The 1€ tuning rule: lower
# min_cutoff for less jitter at rest, raise β for less lag in motion.
expect:
  filter.raw_jitter_m: {min: 0.0005}        # the tremor is there
  filter.filtered_jitter_m: {max: 0.0003}   # less than half of it is left
  filter.lag_s: {max: 0.1}
  contact.ticks: {max: 0}
