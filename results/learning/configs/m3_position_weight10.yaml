# M3: M0 with the position weighted 10x in TUDP's noise loss (tudp.position_weight)
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 500, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, position_weight: 10.0, step: field}
