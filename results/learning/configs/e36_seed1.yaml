# E36: E35 (E26 with train.paraphrases) trained on demos whose approaches were moved by up to 3 cm per axis (demos --perturb 0.03, E27's data), training seed 1
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 1, steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20, paraphrases: true}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
