# The set of the annotation issue's downstream study: OccNet tiny fine-tuned on the annotation
# pipeline's labels (occloop annotate-occ) against the same model fine-tuned on the exact
# occupancy of the same frames (configs/perception/occnet_tiny_labels_annotated.yaml and
# occnet_tiny.yaml with --dataroot on this set).
# occnet_train.yaml's world and cameras (the models' input size) with 20 Hz LiDAR sweeps between
# the key frames, which the pipeline accumulates, and fewer scenes: 24 scenes of 51 key frames
# (1,224 key frames; 3 validation scenes). Seed 12: its scenes are neither occnet_train's (seed 11,
# which the fine-tunes' starting checkpoint saw) nor the default set's (seed 1, where both models
# are scored against the exact occupancy).
version: v1.0-synth
scenes: 24
scene_seconds: 25.0
warmup_seconds: 40.0
keyframe_interval: 0.5
sweeps: true
val_fraction: 0.125
annotation_policy: body
annotation_range_m: 60.0
sensor_rig: configs/sensors/nuscenes_rig.yaml
seed: 12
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
