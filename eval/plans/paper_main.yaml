# The main tables of the paper (multi-view over every registered task, single-view over its
# single-view tasks): TUDP against the time-varying baseline, with the oracle and random references.
# The paper's protocol: 100 demos, 40K steps, 25 episodes x 4 repeats. For a GPU or a cluster:
#   tudp-bench sweep eval/plans/paper_main.yaml --out DIR [--emit-slurm]
name: paper_main
seed: 0
workers: 16
tasks: all
settings: [multi]
data:
  episodes: 100
  size: 256
  cameras: [front, left_shoulder, right_shoulder, wrist]
policy:
  model:
    encoder_size: 64
  train:
    steps: 40000
    batch: 32
    lr: 0.0001
    checkpoint_every: 5000
eval:
  episodes: 25
  repeats: 4
  max_steps: 25
rows:
  - {label: oracle, policy: oracle, settings: [multi, single]}
  - {label: random, policy: random, settings: [multi, single]}
  - {label: TUDP, policy: tudp, settings: [multi, single]}
  - {label: 3D Diffuser Actor (DDPM), policy: ddpm, settings: [multi, single]}
