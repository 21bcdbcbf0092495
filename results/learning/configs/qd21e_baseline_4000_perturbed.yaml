# QD21e: QD21c at 4,000 steps (its own cosine schedule), beside QD21c
model: {context_first: true}
train: {seed: 0, steps: 4000, batch: 32, lr: 0.001, checkpoint_every: 1000, probe_every: 1000, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
