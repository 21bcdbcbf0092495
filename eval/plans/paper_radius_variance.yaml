# The neighbourhood radius l and the Gaussian variance sigma of TUDP (TUDP.md, section 4).
# The paper's protocol: 100 demos, 40K steps, 25 episodes x 4 repeats. For a GPU or a cluster:
#   tudp-bench sweep eval/plans/paper_radius_variance.yaml --out DIR [--emit-slurm]
name: paper_radius_variance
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
  - {label: TUDP, policy: tudp, group: radius, vary: {param: radius, key: tudp.radius, symbol: l, values: [0.4, 0.2, 0.1, 0.05]}}
  - {label: TUDP, policy: tudp, group: variance, vary: {param: sigma, key: tudp.sigma, symbol: σ, values: [1.0, 0.5, 0.25, 0.15, 0.05]}}
