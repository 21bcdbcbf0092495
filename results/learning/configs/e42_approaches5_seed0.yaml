# E42: E41 (seed 0) on 10 scenes with 5 perturbed approaches each (od_train_p3x5: demos --episodes 50 --perturb 0.03 --approaches 5)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 0, steps: 3000, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 3000, shift_m: 0.1, yaw_deg: 20}
tudp: {phase1_fraction: 0.2, iterations: 10, step: field}  # trained before tudp.step: the paper's step, as it ran
