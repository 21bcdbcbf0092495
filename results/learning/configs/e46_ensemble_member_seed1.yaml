# E46: a member of the three-seed ensemble: E45 (E42 with tudp.score_in_phase2, the step to D) at 2,000 steps instead of 3,000, seed 1; one thread (three trainings side by side on the 2 cores)
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 1, steps: 2000, batch: 32, lr: 0.001, probe_every: 1000, checkpoint_every: 2000, shift_m: 0.1, yaw_deg: 20, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, step: target, score_in_phase2: true}
