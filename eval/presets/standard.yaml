# The standard preset: the paper's tables at a scale a 2-core machine finishes in about 2 hours
# (tudp-bench run --preset standard), over every registered task: 10 demos and 2 val-split demos per
# task, TUDP and the baseline trained 3,000 steps, 25 test episodes per task and row, both methods at
# their default iterations, the components ablation (two more TUDP trainings) and the iteration sweep.
# A run that is cut resumes where it stopped when started again on the same directory: finished
# demos, trainings (from their last checkpoint) and recorded episodes are kept. Its figures are not
# the paper's (100 demos and 40K steps on a GPU; the paper preset has those).
name: standard
seed: 0
workers: 2
train_workers: 2       # two trainings at a time, one torch thread each (on 2 cores 1.2-1.8x faster than one
                       # after the other: results/learning round 14)
tasks: all
settings: [multi]
data:
  episodes: 10          # train demos per task
  val_episodes: 2       # val-split demos per task: training writes their keyframe errors
  size: 128
  cameras: [front, left_shoulder, right_shoulder, wrist]
policy:                 # over policy/config.h's defaults, as the quick preset
  train:
    steps: 3000
    batch: 32
    lr: 0.001
    checkpoint_every: 500
    probe_every: 1000
    shift_m: 0.1
    yaw_deg: 20
  tudp:
    phase1_fraction: 0.2
    iterations: 10
    target_loss: 1.0      # D supervised directly, also from the start distribution (results/learning
    start_fraction: 0.25  # round 11: 18-task keyframes 15.8 -> 4.8 cm, invalid_action 32 -> 7 % of val)
eval:
  episodes: 25          # test episodes per task
  repeats: 1
  max_steps: 25
  video: 2              # the first 2 episodes per task of each main row filmed, and a success and a failure
rows:
  - {label: oracle, policy: oracle}
  - {label: random, policy: random}
  - {label: TUDP, policy: tudp}
  - {label: DDPM, policy: ddpm}
  # components ablation (action_wise and velocity_limited are trained without; early termination is
  # switched off at inference)
  - {label: TUDP, policy: tudp, group: components}
  - {label: w/o action-wise training, policy: tudp, group: components, config: {tudp: {action_wise: false}}}
  - {label: w/o velocity limit, policy: tudp, group: components, config: {tudp: {velocity_limited: false}}}
  - {label: w/o early termination, policy: tudp, group: components, early_termination: false}
  - {label: w/o velocity limit and early termination, policy: tudp, group: components,
     config: {tudp: {velocity_limited: false}}, early_termination: false}
  # success against denoising iterations
  - {label: TUDP, policy: tudp, group: iterations, iterations: [1, 2, 5, 10]}
  - {label: DDPM, policy: ddpm, group: iterations, iterations: [1, 2, 5, 100]}
