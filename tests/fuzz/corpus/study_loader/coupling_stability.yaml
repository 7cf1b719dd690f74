# Where does the force-feedback coupling go unstable as the stylus link's latency grows, and does
# the passivity observer keep it stable?
#
# box_press with a light touch: the hand aims 6 mm into the box (press_m y −0.065 instead of the
# scenario's −0.08, 36 mm in). With the deep press the arm stays pinned on the box whatever the hand
# does, the Touch's 3.3 N cap holds the rendered force constant, and the contact oscillation stays
# between 0.22 and 0.30 N in every cell of this grid, with no trend in latency: nothing to see. With the light touch the 3.3 N push moves the
# hand (300 N/m grip: 11 mm at the stylus, 22 mm at the arm) far enough to lift the arm off the box,
# so a stiff or late coupling can bounce.
#
# Varied: the coupling stiffness (robot side; half of it at the stylus), the latency of the stylus
# samples (0–150 ms; master.stale_after_s is raised so the delayed samples still count as fresh),
# the coupling's reference (raw: the mapped target, expected: the expected arm position) and the
# passivity observer. Plots: heatmaps over latency × stiffness, a panel per reference × passivity,
# of contact.force_oscillation_n (the chatter of the contact force), haptics.min_energy_j (below 0:
# the device gave the hand more energy than it took) and haptics.energy_j (at the end of the run).
#
#   build/app/teleop sweep scenarios/studies/coupling_stability.yaml --jobs 2
#
# 168 runs. box_press's own expectations were written for its deep press, so this study drops them
# (scenario_expect: false): the figures are what it reads, and the sweep exits 0. Findings:
# README.md, "Shipped studies".
name: coupling_stability
scenarios: ../box_press.yaml
scenario_expect: false
set:
  master.stale_after_s: 0.5                 # above the largest latency
  master.synthetic.press_m: [0, -0.065, 0]  # the light touch
grid:
  haptics.reference: [raw, expected]
  haptics.passivity.enabled: [false, true]
  haptics.stiffness_n_per_m: [100, 200, 400, 800, 1600, 3200]
  faults.latency_s: range(0, 0.175, 0.025)   # 0, 0.025, ..., 0.15
figures: [contact.force_oscillation_n, contact.ticks, contact.max_force_n, contact.first_contact_s,
          haptics.energy_j, haptics.min_energy_j, feedback.max_force_n, feedback.free_space_rms_n,
          feedback.saturated_fraction, tracking.rmse_m]
plot:
  - {figure: contact.force_oscillation_n, x: faults.latency_s, y: haptics.stiffness_n_per_m}
  - {figure: haptics.min_energy_j, x: faults.latency_s, y: haptics.stiffness_n_per_m}
  - {figure: haptics.energy_j, x: faults.latency_s, y: haptics.stiffness_n_per_m}
