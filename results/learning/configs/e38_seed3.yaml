# E38: E10's config (E26) on 50 demos (od_train50) and 3,000 steps, training seed 3
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 3, steps: 3000, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 3000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
