# Ablation of the annotation pipeline: objects from the key frame's sweep only (background still accumulated).
# Labels only (the masks do not change them; eval-occ uses the exact set's camera mask).
outputs: [openocc_v1]
steps:
  camera_mask: false
  lidar_mask: false
  object_accumulation: false
