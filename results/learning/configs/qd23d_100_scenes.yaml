# QD23d: QD22s (results/learning/configs/qd22s_qd19l_50_scenes.yaml) on data_s100: 100 scenes per task (the first 50 are data_s's), one perturbed approach each; two torch threads, alone on the machine
model: {context_first: true}
train: {seed: 0, steps: 10000, batch: 32, lr: 0.001, checkpoint_every: 2500, probe_every: 2500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 2}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
