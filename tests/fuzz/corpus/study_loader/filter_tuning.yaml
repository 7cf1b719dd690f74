# Which 1€ filter setting trades the stylus's hand tremor (jitter) against lag best?
#
# tremor_filtering: a slow stylus sweep (3 cm across and back every 4 s: about 1.5 cm/s) with
# 8–12 Hz hand tremor of 1 mm and 0.2 mm sensor noise. The 1€ filter (Casiez, Roussel and Vogel,
# "1€ Filter: a simple speed-based low-pass filter for noisy input in interactive systems",
# CHI 2012) low-passes the stylus at fc = min_cutoff_hz + beta·|v̂| [Hz], v̂ the filtered speed
# [m/s]: min_cutoff sets the smoothing at rest, beta how fast the cutoff opens with speed. The
# stylus moves slowly in metres per second, so beta must be large (tens) to move fc at all.
#
# Varied: min_cutoff_hz (0.5–10 Hz) and beta (0: a plain first-order low-pass, up to 100). Below
# 0.5 Hz nothing new happens (checked with 0.1 and 0.2): with beta ≥ 3 the figures stay within
# 0.03 mm and 3 ms of those at 0.5 Hz, with beta ≤ 1 they only get worse, and the plain low-pass
# lags beyond the 250 ms search with 6–9 mm of jitter, which would flatten the plot below.
# Figures: filter.filtered_jitter_m (RMS distance of the filtered stylus, delayed by its lag, to
# the intended motion), filter.lag_s (the delay that aligns them best, searched over 0–250 ms:
# 0.25 means "250 ms or more") and filter.raw_jitter_m (the same for the unfiltered stylus). Plots:
# jitter against lag, a line per beta (its points are the min_cutoff values in run order, 0.5 Hz
# first); jitter and lag as heatmaps over min_cutoff × beta.
#
#   build/app/teleop sweep scenarios/studies/filter_tuning.yaml --jobs 2
#
# 42 runs. Settings outside the scenario's bounds (jitter ≤ 0.3 mm, lag ≤ 0.1 s) fail its
# expectations, so the sweep exits 1. Findings: README.md, "Shipped studies".
name: filter_tuning
scenarios: ../tremor_filtering.yaml
grid:
  filter.beta: [0, 0.3, 1, 3, 10, 30, 100]
  filter.min_cutoff_hz: [0.5, 1, 2, 3, 5, 10]
figures: [filter.raw_jitter_m, filter.filtered_jitter_m, filter.lag_s, tracking.rmse_m]
plot:
  - {figure: filter.filtered_jitter_m, x: filter.lag_s, by: filter.beta}
  - {figure: filter.filtered_jitter_m, x: filter.min_cutoff_hz, y: filter.beta}
  - {figure: filter.lag_s, x: filter.min_cutoff_hz, y: filter.beta}
