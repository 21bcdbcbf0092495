# M7: M0 without action-wise training (tudp.action_wise false: no phase 1, lambda = 1; the paper's ablation)
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 500, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, action_wise: false, step: field}
