# D46: a member of the baseline's three-seed ensemble: D42's config (the baseline on E42's data) at 2,000 steps instead of 3,000, seed 2; one thread (three trainings side by side on the 2 cores)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 2, steps: 2000, batch: 32, lr: 0.001, probe_every: 1000, checkpoint_every: 2000, shift_m: 0.1, yaw_deg: 20, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, step: target, score_in_phase2: true}
