# E50: E47 (seed 0) at 3,000 steps: the objects turned alone by up to 20 deg and shifted by up to 5 cm at an episode's start, the whole scene by up to 20 deg and 10 cm; one thread (trained with the readout's keys folded into the queries, 7c18c26)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 0, steps: 3000, batch: 32, lr: 0.001, probe_every: 1000, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20, threads: 1, object_yaw_deg: 20, object_shift_m: 0.05}
tudp: {phase1_fraction: 0.2, iterations: 10, step: target, score_in_phase2: true}
