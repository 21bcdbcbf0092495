# Q22f: Q22s (configs/q22s_q19l_50_scenes.yaml, data_s) with model.language_film: the instruction's mean word embedding scales and shifts the CNN's second convolution, so that the scene tokens depend on which object the instruction names
model: {context_first: true, language_film: true}
train: {seed: 0, steps: 10000, batch: 32, lr: 0.001, checkpoint_every: 2500, probe_every: 2500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
