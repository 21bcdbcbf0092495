# Q22o: Q22s (configs/q22s_q19l_50_scenes.yaml, data_s) with tudp.field_other_fraction 0.25: a quarter of phase 2's samples drawn near another row's label, with this row's label as the target, so that the field is trained where a wrong object's attractor would hold an iterate (round 22: Q22s's first keyframe was 6.1 cm off at N = 1 and 10.4 cm at N = 10)
model: {context_first: true}
train: {seed: 0, steps: 10000, batch: 32, lr: 0.001, checkpoint_every: 2500, probe_every: 2500, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true, field_other_fraction: 0.25}
