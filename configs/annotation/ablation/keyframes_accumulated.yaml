# Ablation of the annotation pipeline: the scene's key-frame sweeps accumulated, none of the sweeps between them.
# Labels only (the masks do not change them; eval-occ uses the exact set's camera mask).
outputs: [openocc_v1]
steps:
  camera_mask: false
  lidar_mask: false
  intermediate_sweeps: false
