scenarios: ../box_press.yaml
grid:
  faultsxxxxxxxxxxxxxxxxxxhx.laten***********************************************************cy_s: range(0, 1e299, 1e294)
