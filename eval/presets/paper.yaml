# The paper's protocol (TUDP.md, PROTOCOL.md): 100 demos per task, 40K training steps, 25 test
# episodes x 4 repeats; multi-view over every registered task and single-view over its single-view
# tasks; the components, radius and variance ablations and the iteration sweep. Meant for a GPU or a
# cluster (tudp-bench sweep eval/presets/paper.yaml --out DIR --emit-slurm).
name: paper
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
  # main tables, both settings
  - {label: oracle, policy: oracle, settings: [multi, single]}
  - {label: random, policy: random, settings: [multi, single]}
  - {label: TUDP, policy: tudp, settings: [multi, single]}
  - {label: 3D Diffuser Actor (DDPM), policy: ddpm, settings: [multi, single]}
  # components ablation (params action_wise, velocity_limit, early_termination come from the config)
  - {label: TUDP, policy: tudp, group: components}
  - {label: w/o action-wise training, policy: tudp, group: components, config: {tudp: {action_wise: false}}}
  - {label: w/o velocity limit, policy: tudp, group: components, config: {tudp: {velocity_limited: false}}}
  - {label: w/o early termination, policy: tudp, group: components, early_termination: false}
  - {label: w/o velocity limit and early termination, policy: tudp, group: components,
     config: {tudp: {velocity_limited: false}}, early_termination: false}
  # neighbourhood radius l and Gaussian variance sigma
  - {label: TUDP, policy: tudp, group: radius, vary: {param: radius, key: tudp.radius, symbol: l, values: [0.4, 0.2, 0.1, 0.05]}}
  - {label: TUDP, policy: tudp, group: variance, vary: {param: sigma, key: tudp.sigma, symbol: σ, values: [1.0, 0.5, 0.25, 0.15, 0.05]}}
  # success against denoising iterations
  - {label: TUDP, policy: tudp, group: iterations, iterations: [1, 2, 3, 5, 10, 25, 50, 100]}
  - {label: 3D Diffuser Actor (DDPM), policy: ddpm, group: iterations, iterations: [1, 2, 3, 5, 10, 25, 50, 100]}
