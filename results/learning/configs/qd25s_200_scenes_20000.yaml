# QD25s: QD24L (qd24l_100_scenes_20000.yaml) on data_s200, 200 scenes per task (its first 100 data_s100's); two torch threads
model: {context_first: true}
train: {seed: 0, steps: 20000, batch: 32, lr: 0.001, checkpoint_every: 5000, probe_every: 5000, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 2}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
