# Ablation of the annotation pipeline: no hole filling in the ground layers.
# Labels only (the masks do not change them; eval-occ uses the exact set's camera mask).
outputs: [openocc_v1]
steps:
  camera_mask: false
  lidar_mask: false
  hole_filling: false
