# E0: the quick preset's training before this study (absolute position readout, no warm-up, no augmentation)
model: {position_readout: absolute, equivariant: false, rotary_wavelengths: [2.0, 200.0], anchor_stride: 8, geometry: xyz, anchor_features: false}
ddpm: {prediction: epsilon}
train: {steps: 2000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
