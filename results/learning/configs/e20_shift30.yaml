# E20: E10 with the shift augmentation at 0.3 m (train.shift_m: 0.3; 0.1 before), train.seed 0
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.3, yaw_deg: 20, seed: 0}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
