# A plan small enough for ctest: two tasks, two demos each, 20 training steps, one short episode per
# task and row. It exercises every stage, both settings, a shared training job and an iteration sweep.
name: tiny
seed: 3
workers: 2
tasks: [open_drawer, turn_tap]
settings: [multi]
data:
  episodes: 2
  size: 64
  cameras: [front, left_shoulder, right_shoulder, wrist]
policy:
  model:
    encoder_size: 32
  train:
    steps: 20
    batch: 8
    checkpoint_every: 10
    log_every: 5
eval:
  episodes: 1
  repeats: 1
  max_steps: 3
rows:
  - {label: oracle, policy: oracle}
  - {label: random, policy: random}
  - {label: TUDP, policy: tudp, settings: [multi, single]}
  - {label: DDPM, policy: ddpm}
  - {label: TUDP, policy: tudp, group: iterations, iterations: [1, 2]}
