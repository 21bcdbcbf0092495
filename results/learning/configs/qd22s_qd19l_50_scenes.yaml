# QD22s: QD19L (configs/qd19l_10000_steps.yaml, seed 0) on data_s (50 scenes per task, one perturbed approach each), one torch thread beside Q22s
model: {context_first: true}
train: {seed: 0, steps: 10000, batch: 32, lr: 0.001, checkpoint_every: 2500, probe_every: 2500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
