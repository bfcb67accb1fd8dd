# The only perception code that includes torch.
occloop_library(occloop_occnet
  SOURCES
    volume_tensor.cpp
    deformable_attention.cpp
    deformable_sampling.cpp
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
    part_times.cpp
    data_parallel.cpp
    occnet_source.cpp
  PUBLIC
    occloop_perception ${TORCH_LIBRARIES}
)

# -DOCCLOOP_NCCL=ON: c10d's NCCL group. It needs a CUDA libtorch built with it (its torch_cuda
# target carries USE_C10D_NCCL) and NCCL's header nccl.h of the same NCCL version as libtorch's
# (NVIDIA's libnccl-dev, or NCCL_HOME=<nccl>); the group checks the versions when it starts.
if(OCCLOOP_NCCL)
  if(TARGET torch_cuda)
    get_target_property(occloop_torch_cuda_defs torch_cuda INTERFACE_COMPILE_DEFINITIONS)
  endif()
  find_path(OCCLOOP_NCCL_INCLUDE_DIR nccl.h HINTS $ENV{NCCL_HOME}/include ${TORCH_INCLUDE_DIRS})
  if(NOT TORCH_CUDA_LIBRARIES OR NOT TARGET torch_cuda)
    message(FATAL_ERROR "OCCLOOP_NCCL: the libtorch at ${Torch_DIR} has no CUDA (-DTorch_DIR=<CUDA libtorch>/share/cmake/Torch)")
  elseif(NOT "USE_C10D_NCCL" IN_LIST occloop_torch_cuda_defs)
    message(FATAL_ERROR "OCCLOOP_NCCL: the libtorch at ${Torch_DIR} was built without c10d's NCCL (torch_cuda lacks USE_C10D_NCCL)")
  elseif(NOT OCCLOOP_NCCL_INCLUDE_DIR)
    message(FATAL_ERROR "OCCLOOP_NCCL: no nccl.h found (install NVIDIA's libnccl-dev or set NCCL_HOME)")
  endif()
  file(STRINGS ${OCCLOOP_NCCL_INCLUDE_DIR}/nccl.h occloop_nccl_version REGEX "^#define NCCL_(MAJOR|MINOR|PATCH) ")
  target_compile_definitions(occloop_occnet PRIVATE USE_C10D_NCCL OCCLOOP_HAVE_NCCL)
  target_include_directories(occloop_occnet PRIVATE ${OCCLOOP_NCCL_INCLUDE_DIR})
  message(STATUS "occloop: NCCL data-parallel training, nccl.h in ${OCCLOOP_NCCL_INCLUDE_DIR}: ${occloop_nccl_version}")
endif()
