# E40: E39 (seed 2) with the score branch trained through phase 2 (tudp.score_in_phase2), on od_train50_p3
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 2, steps: 3000, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 3000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, score_in_phase2: true, step: field}
