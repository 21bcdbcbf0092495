# E44: E42 (seed 0) with model.language_film (the instruction scales and shifts the CNN's features); one thread
model: {position_readout: anchored, equivariant: true, rotary_wavelengths: [2.0, 0.1], anchor_stride: 4, geometry: normals, anchor_features: true, language_film: true}
ddpm: {prediction: sample}
train: {seed: 0, steps: 3000, batch: 32, lr: 0.001, probe_every: 750, checkpoint_every: 3000, shift_m: 0.1, yaw_deg: 20, threads: 1}
tudp: {phase1_fraction: 0.2, iterations: 10, step: target}
