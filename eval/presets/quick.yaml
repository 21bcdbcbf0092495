# The quick preset: the whole pipeline on a 2-core machine in under 30 minutes, over every registered
# task: demos, TUDP and the baseline trained briefly, the references, both methods at their default
# iterations and over an iteration sweep, the report. Its figures check the pipeline end to end; they
# are not the paper's comparisons (10 demos and 2,000 steps, against 100 demos and 40K steps).
name: quick
seed: 0
workers: 2
train_workers: 2       # the two trainings at once, one torch thread each (on 2 cores 1.2-1.8x faster than one
                       # after the other: results/learning round 14)
tasks: all
settings: [multi]
data:
  episodes: 10          # train demos per task
  val_episodes: 2       # val-split demos per task: training writes their keyframe errors (probe.csv, done.json)
  size: 128
  cameras: [front, left_shoulder, right_shoulder, wrist]
policy:                 # over policy/config.h's defaults
  train:
    steps: 2000
    batch: 32
    lr: 0.001
    checkpoint_every: 500
    probe_every: 500
    shift_m: 0.1        # augmentation, as in results/learning's E10
    yaw_deg: 20
    object_yaw_deg: 20  # the task's objects alone turned and shifted at each episode's start (results/learning
    object_shift_m: 0.05  # round 15: on open_drawer's 10 scenes 51 -> 62 % of val episodes per seed)
  tudp:
    phase1_fraction: 0.2
    iterations: 10
    target_loss: 1.0      # D supervised directly, also from the start distribution (results/learning
    start_fraction: 0.25  # round 11: 18-task keyframes 15.8 -> 4.8 cm, invalid_action 32 -> 7 % of val)
eval:
  episodes: 10          # test episodes per task
  repeats: 1
  max_steps: 25
  video: 2              # the first 2 episodes per task of each main row filmed, and a success and a failure
rows:
  - {label: oracle, policy: oracle}
  - {label: random, policy: random}
  - {label: TUDP, policy: tudp}
  - {label: DDPM, policy: ddpm}
  - {label: TUDP, policy: tudp, group: iterations, iterations: [1, 2, 5, 10]}
  - {label: DDPM, policy: ddpm, group: iterations, iterations: [1, 2, 5, 100]}
