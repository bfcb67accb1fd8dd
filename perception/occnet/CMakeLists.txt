# The only perception code that includes torch.
occloop_library(occloop_occnet
  SOURCES
    volume_tensor.cpp
    deformable_attention.cpp
    backbone.cpp
    heads.cpp
    detection_head.cpp
    camera_projection.cpp
    bev_encoder.cpp
    voxel_decoder.cpp
    occnet_config.cpp
    occnet_model.cpp
    occ_training_data.cpp
    occ_trainer.cpp
    data_parallel.cpp
    occnet_source.cpp
  PUBLIC
    occloop_perception ${TORCH_LIBRARIES}
)
