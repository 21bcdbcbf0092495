# E2: E1 with augmentation: the scene, past poses and target shifted by up to 0.1 m in x, y and turned by up to 20 degrees about the base
model: {position_readout: anchored, equivariant: false, rotary_wavelengths: [2.0, 200.0], anchor_stride: 8, geometry: xyz, anchor_features: false}
ddpm: {prediction: sample}
train: {steps: 2000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
