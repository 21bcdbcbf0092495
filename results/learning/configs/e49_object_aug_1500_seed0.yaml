# E49: E47 (seed 0) at 1,500 steps, so that three members train within 10 minutes side by side; one thread
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true}
ddpm: {prediction: sample}
train: {seed: 0, steps: 1500, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 1500, shift_m: 0.1, yaw_deg: 20, threads: 1, object_yaw_deg: 20, object_shift_m: 0.05}
tudp: {phase1_fraction: 0.2, iterations: 10, step: target, score_in_phase2: true}
