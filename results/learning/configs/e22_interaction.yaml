# E22: E10 with the anchor supervision on the approach only, pointed at the grasp that follows it (model.anchor_target: interaction)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true, anchor_loss: 0.2, anchor_tau: 0.1, anchor_target: interaction}
ddpm: {prediction: sample}
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
