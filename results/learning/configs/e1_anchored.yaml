# E1: E0 with the anchored position readout (ddpm.prediction sample, which it needs)
model: {position_readout: anchored, equivariant: false, rotary_wavelengths: [2.0, 200.0], anchor_stride: 8, geometry: xyz, anchor_features: false}
ddpm: {prediction: sample}
train: {steps: 2000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
