# E4: E3 with the anchor supervision (model.anchor_loss 0.2, tau 0.1 = 5 cm)
model: {position_readout: anchored, equivariant: true, anchor_loss: 0.2, rotary_wavelengths: [2.0, 200.0], anchor_stride: 8, geometry: xyz, anchor_features: false}
ddpm: {prediction: sample}
train: {steps: 2000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
