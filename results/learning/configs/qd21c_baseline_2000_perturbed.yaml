# QD21c: the baseline (ddpm) on Q19c's config and data (configs/q19c_e57_settings_perturbed.yaml), 2,000 steps, beside QD21e
model: {context_first: true}
train: {seed: 0, steps: 2000, batch: 32, lr: 0.001, checkpoint_every: 500, probe_every: 500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
