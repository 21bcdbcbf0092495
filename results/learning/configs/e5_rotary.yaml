# E5: E3 with the rotary wavelengths fixed (2 down to 0.1 normalised units = 5 cm, was 2 up to 200);
# the anchors and the CNN's geometry as in E3
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 8, geometry: xyz, anchor_features: false}
ddpm: {prediction: sample}
train: {steps: 1000, batch: 32, lr: 0.001, probe_every: 250, checkpoint_every: 1000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}
