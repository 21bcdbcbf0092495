# Q19a: the quick preset's policy settings (eval/presets/quick.yaml at 79a56a6), one torch thread
train: {seed: 0, steps: 2000, batch: 32, lr: 0.001, checkpoint_every: 500, probe_every: 500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.05, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25}
