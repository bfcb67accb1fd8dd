# The set for annotation and model training: 20 Hz LiDAR sweeps between the key frames, the six
# cameras at key frames (800 x 450) and camera-visibility masks with the occupancy (fewer scenes).
version: v1.0-synth
scenes: 8
scene_seconds: 20.0
warmup_seconds: 40.0
keyframe_interval: 0.5
sweeps: true
cameras: true
camera_scale: 0.5
camera_depth: true
camera_semantic: true
camera_visibility: true
visibility_pixel_stride: 8
val_fraction: 0.25
annotation_policy: body
seed: 2
net: {kind: grid, grid_number: 4, grid_length: 150, lanes: 2}
trips: {vehicle_period: 0.35, pedestrian_period: 1.5}
world: {construction_zones_per_km: 4, building_probability: 0.9, parking_lot_probability: 0.5}
