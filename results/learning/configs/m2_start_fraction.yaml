# M2: M0 with a quarter of phase 2's samples drawn from the inference start distribution (tudp.start_fraction)
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 500, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, start_fraction: 0.25, step: field}
