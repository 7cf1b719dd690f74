scenarios: ../box_press.yaml
seeds: 1000000
