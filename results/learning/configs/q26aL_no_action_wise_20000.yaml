# Q26aL: Q24L (q24l_100_scenes_20000.yaml) without the action discrimination (tudp.action_wise false: no phase 1, lambda = 1, no score branch), the components ablation's row; data_s100, 20,000 steps; one torch thread (trained beside Q26p)
model: {context_first: true}
train: {seed: 0, steps: 20000, batch: 32, lr: 0.001, checkpoint_every: 5000, probe_every: 5000, shift_m: 0.1, yaw_deg: 20, object_yaw_deg: 20, object_shift_m: 0.1, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, target_loss: 1.0, start_fraction: 0.25, score_in_phase2: true, action_wise: false}
