# Success against the number of denoising iterations, TUDP and the time-varying baseline.
# The paper's protocol: 100 demos, 40K steps, 25 episodes x 4 repeats. For a GPU or a cluster:
#   tudp-bench sweep eval/plans/paper_iterations.yaml --out DIR [--emit-slurm]
name: paper_iterations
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
  - {label: TUDP, policy: tudp, group: iterations, iterations: [1, 2, 3, 5, 10, 25, 50, 100]}
  - {label: 3D Diffuser Actor (DDPM), policy: ddpm, group: iterations, iterations: [1, 2, 3, 5, 10, 25, 50, 100]}
