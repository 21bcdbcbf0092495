# D42: the baseline (seed 1) with E42's config on E42's data (od_train_p3x5: 10 scenes x 5 perturbed approaches); one thread
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 1, steps: 3000, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 3000, shift_m: 0.1, yaw_deg: 20, threads: 1}
