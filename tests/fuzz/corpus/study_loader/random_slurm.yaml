name: random_slurm
scenarios: [../box_press.yaml, ../free_motion.yaml]
set:
  duration_s: 4
list:
  - {ik.solver: rrmc}
  - {ik.solver: seiko, ik.position_only: true}
random:
  n: 20
  seed: 1
  filter.beta: {uniform: [0, 0.02]}
  filter.min_cutoff_hz: {log_uniform: [0.1, 10]}
  haptics.reference: {choice: [raw, expected]}
seeds: [4, 8]
figures: [feedback.max_force_n, filter.filtered_jitter_m, filter.lag_s]
expect: {feedback: {max_force_n: {max: 3.3}}}
scenario_expect: false
plot:
  - {figure: filter.filtered_jitter_m, x: filter.lag_s, by: filter.beta}
slurm: {partition: short, time: "00:10:00", cpus_per_task: 1, mem: 2G, max_parallel: 50,
        runs_per_task: 10, extra_sbatch: ["--qos=short"]}
