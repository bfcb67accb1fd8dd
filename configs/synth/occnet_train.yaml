# The set OccNet tiny and its BEVNet / VoxelNet baselines train on (configs/perception/*_tiny.yaml,
# data.synth_config): the default set's world (the same vehicle mix with irregular vehicles,
# construction zones, annotation policy and range) with three times its scenes, 120 scenes of
# 51 key frames (6,120 key frames; 6 validation scenes for the training curves), cameras in every
# scene at the models' input size (1/8 of 1600 x 900, as the default set's validation cameras) with
# per-camera depth and semantic images. Seed 11: its scenes' seeds (seed x 1000003 + index) are
# disjoint from the default set's (seed 1), so the default set's validation scenes stay unseen.
version: v1.0-synth
scenes: 120
scene_seconds: 25.0
warmup_seconds: 40.0
keyframe_interval: 0.5
sweeps: false
val_fraction: 0.05
annotation_policy: body
annotation_range_m: 60.0
sensor_rig: configs/sensors/nuscenes_rig.yaml
seed: 11
net: {kind: grid, grid_number: 4, grid_length: 150, lanes: 2}
trips:
  vehicle_period: 0.35
  pedestrian_period: 1.5
  vehicle_mix: {car: 0.60, truck: 0.06, truck_pipes: 0.10, bus: 0.04, trailer: 0.02, trailer_overhang: 0.06,
                construction_crane: 0.06, motorcycle: 0.03, bicycle: 0.03}
world: {construction_zones_per_km: 12, building_probability: 0.9, parking_lot_probability: 0.5}
camera_visibility: false
cameras: true
camera_scenes: all
camera_scale: 0.125
camera_depth: true
camera_semantic: true
