# D57: the baseline (--method ddpm) with E57's config (seed 1): D56 with the objects shifted by up to 10 cm, on od_train_p3x5 (the executed labels) (round 18's build)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true, context_first: true}
ddpm: {prediction: sample}
train: {seed: 1, steps: 2000, batch: 32, lr: 0.001, probe_every: 1000, checkpoint_every: 2000, shift_m: 0.1, yaw_deg: 20, threads: 1, object_yaw_deg: 20, object_shift_m: 0.1}
tudp: {phase1_fraction: 0.2, iterations: 10, step: target, score_in_phase2: true}
