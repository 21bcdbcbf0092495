# E31: E26 (E10's settings, past poses as in a rollout) without the past poses among the readout's anchors (model.history_anchors: false), training seed 2
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true, history_anchors: false}
ddpm: {prediction: sample}
train: {seed: 2, steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
