scenarios: ../box_press.yaml
grid:
  faults.latency_s: range(1e-2147483648, 1, 1)
