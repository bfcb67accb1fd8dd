# The OpenOcc annotation pipeline (`occloop annotate-occ`, perception/annotation/): dense occupancy
# and flow labels from LiDAR sweeps and boxes. Every step can be switched off by name (steps:) for
# the ablation of what it buys; the distances and neighbourhoods are stated here.
grid: openocc_v1           # the OpenOcc v1 output's grid: a preset (openocc_v1: 0.5 m; openocc_v1_0.25: 0.25 m) or custom
custom_grid:               # grid: custom, in the key frame's LiDAR frame; it must hold the ego's box
  min: [-50.0, -50.0, -5.0]
  max: [50.0, 50.0, 3.0]
  voxel_size: [0.5, 0.5, 0.5]
outputs: [openocc_v1, occ3d]
box_margin_m: 0.2          # boxes enlarged by this on every side but the bottom for the foreground/background split
box_margin_below_m: 0.0    # and by this below the bottom face (points within 2 cm above it are the ground's)
box_hold_s: 0.25           # sweeps this close before the first / after the last annotation take that box
ego_margin_m: 0.3          # points in the ego's box enlarged by this are the ego's own
min_range_m: 1.0
propagation_radius: 2      # voxels (Chebyshev) an unlabelled voxel looks for labelled ones
hole_min_neighbours: 6     # of the 8 in its layer, for a free voxel to become ground
hole_passes: 2
camera_pixel_stride: 8
camera_range_m: 80.0
lidar_mask_window_s: 0.5   # the sweeps within this of the key frame make the LiDAR mask
threads: 0                 # scenes in parallel; 0 = hardware
steps:
  accumulate: true
  intermediate_sweeps: true
  split: true
  object_accumulation: true
  label_propagation: true
  hole_filling: true
  flow: true
  camera_mask: true
  lidar_mask: true
