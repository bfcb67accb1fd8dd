# A tiny synthetic set for tests: 2 short scenes in a 2 x 2 town.
version: v1.0-synth
scenes: 2
scene_seconds: 3.0
warmup_seconds: 15.0
val_fraction: 0.5
seed: 7
net: {kind: grid, grid_number: 3, grid_length: 120, lanes: 2}
trips: {vehicle_period: 1.0, pedestrian_period: 3.0}
cameras: true
camera_scale: 0.125
