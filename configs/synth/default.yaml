# The embedded default set of the main job: enough scenes for planning statistics (40 scenes of
# 51 key frames: 1,800 key frames with 6 future key frames each), key-frame LiDAR and exact
# occupancy, no intermediate sweeps, and camera images for the validation scenes only (1/8 of
# 1600 x 900: 200 x 113, about OccNet tiny's 200 x 112 input; the OccNet rows are scored on them),
# so that it generates quickly.
version: v1.0-synth
scenes: 40
scene_seconds: 25.0
warmup_seconds: 40.0
keyframe_interval: 0.5
sweeps: false
val_fraction: 0.25
annotation_policy: body
annotation_range_m: 60.0
sensor_rig: configs/sensors/nuscenes_rig.yaml
seed: 1
net: {kind: grid, grid_number: 4, grid_length: 150, lanes: 2}
# Irregular vehicles (loads past the body box, overhanging trailers, cranes) and construction zones
# on the carriageway are what box inputs leave out (boxes of vehicles and pedestrians only, as in
# ST-P3; cones and barriers are not among them): enough of both that the comparison can see them.
trips:
  vehicle_period: 0.35
  pedestrian_period: 1.5
  vehicle_mix: {car: 0.60, truck: 0.06, truck_pipes: 0.10, bus: 0.04, trailer: 0.02, trailer_overhang: 0.06,
                construction_crane: 0.06, motorcycle: 0.03, bicycle: 0.03}
world: {construction_zones_per_km: 12, building_probability: 0.9, parking_lot_probability: 0.5}
# Camera-visibility masks cost ~50 ms and ~2 MB a key frame; the planning comparison does not use
# them (configs/synth/perception.yaml writes them).
camera_visibility: false
cameras: true
camera_scenes: val
camera_scale: 0.125
