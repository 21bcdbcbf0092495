# M0: multi-task, the quick preset's TUDP settings over today's defaults, 1,000 steps
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 500, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
