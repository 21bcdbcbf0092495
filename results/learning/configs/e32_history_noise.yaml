# E32: E26 (E10's settings, past poses as in a rollout) with the past poses' positions moved by up to 3 cm per axis in training (train.history_noise_m)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20, history_noise_m: 0.03}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
