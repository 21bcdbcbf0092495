# YAML's own scalar types: a quoted number stays a string, .5 and .inf are numbers, ~ is null
model: {width: 64, offset_scale: .5, cameras: [front, "wrist"]}
train: {steps: 10, lr: 1.0e-3, method: "tudp", ema: ~}
tudp: {delta: .inf}
