# Ablation of the annotation pipeline: (a) the key frame's own LiDAR sweep only: the paper's sparse labels.
# Labels only (the masks do not change them; eval-occ uses the exact set's camera mask).
outputs: [openocc_v1]
steps:
  camera_mask: false
  lidar_mask: false
  accumulate: false
