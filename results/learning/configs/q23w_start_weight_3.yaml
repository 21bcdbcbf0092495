# Q23w: Q22s (results/learning/configs/q22s_q19l_50_scenes.yaml) with train.start_weight 3: an episode's start samples (the first keyframe's) drawn three times as often as any other (about 35 % of a batch on data_s, not 15 %)
model: {context_first: true}
train: {seed: 0, steps: 10000, batch: 32, lr: 0.001, checkpoint_every: 2500, probe_every: 2500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1, start_weight: 3}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
