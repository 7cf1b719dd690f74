scenarios: ../rrmc_circle.yaml
grid:
  faults.latency_s: range(0, 0.15, 0.05)
  mapping.offset_m: [[0.3, 0, 0.2], [0.35, 0, 0.25]]
  rates.command_hz: range(3)
seeds: 3
