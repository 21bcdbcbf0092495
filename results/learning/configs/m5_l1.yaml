# M5: M0 with an L1 noise loss (tudp.noise_loss l1)
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 500, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, noise_loss: l1, step: field}
