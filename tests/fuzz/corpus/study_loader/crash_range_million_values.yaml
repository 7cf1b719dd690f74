scenarios: ../box_press.yaml
grid:
  faults.latency_s: range(0, 1e300, 1e294)
