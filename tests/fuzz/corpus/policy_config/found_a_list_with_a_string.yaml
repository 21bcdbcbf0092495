# E39: E38 (seed 0) on 50 demos whose approaches are perturbed by up to 3 cm (od_train50_p3: demos --perturb 0.03)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, p.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 1, steps: 3000, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 3000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10}
