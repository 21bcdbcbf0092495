# Q26pL: Q24L (q24l_100_scenes_20000.yaml) with no phase of its own for the score branch (tudp.phase1_fraction 0): the branch learns beside the field from the first step (score_in_phase2, Q24L's), lambda read from it as it learns; data_s100, 20,000 steps; one torch thread (trained beside another)
model: {context_first: true}
train: {seed: 0, steps: 20000, batch: 32, lr: 0.001, checkpoint_every: 5000, probe_every: 5000, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.0, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true}
