# The components ablation (PROTOCOL.md): action-wise training, velocity limit and early
# termination switched off one by one, with the inference time per action.
# The paper's protocol: 100 demos, 40K steps, 25 episodes x 4 repeats. For a GPU or a cluster:
#   tudp-bench sweep eval/plans/paper_components.yaml --out DIR [--emit-slurm]
name: paper_components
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
  - {label: TUDP, policy: tudp, group: components}
  - {label: w/o action-wise training, policy: tudp, group: components, config: {tudp: {action_wise: false}}}
  - {label: w/o velocity limit, policy: tudp, group: components, config: {tudp: {velocity_limited: false}}}
  - {label: w/o early termination, policy: tudp, group: components, early_termination: false}
  - {label: w/o velocity limit and early termination, policy: tudp, group: components,
     config: {tudp: {velocity_limited: false}}, early_termination: false}
