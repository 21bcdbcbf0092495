# E30: E26 (E10's settings, past poses as in a rollout) with the readout's offset bounded at 0.25 units (12.5 cm) instead of 0.5, training seed 2
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true, offset_scale: 0.25}
ddpm: {prediction: sample}
train: {seed: 2, steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
