name: perturbed
tasks: [open_drawer, turn_tap]
data: {episodes: 10, val_episodes: 2, size: 64, perturb: 0.03, perturb_label: intended, approaches: 5}
eval: {episodes: 2}
rows:
  - {label: oracle, policy: oracle}
  - {label: TUDP, policy: tudp}
