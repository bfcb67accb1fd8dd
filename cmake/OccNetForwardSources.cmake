# The sources of the standalone forward benchmark (bench/standalone/CMakeLists.txt): the OccNet
# family's model and config, and the few core files they include, relative to the project root.
# The test StandaloneBench.SourcesCoverTheirIncludes (cmake/CheckSourceClosure.cmake) fails when
# an include of these files reaches a .cpp that this list lacks.
set(OCCLOOP_OCCNET_FORWARD_SOURCES
  bench/occnet_bench.cpp
  core/classes/class_tables.cpp
  core/config/yaml_config.cpp
  core/formats/file_io.cpp
  core/geometry/box.cpp
  core/geometry/transform.cpp
  core/math/linear_assignment.cpp
  perception/occnet/backbone.cpp
  perception/occnet/bev_encoder.cpp
  perception/occnet/camera_projection.cpp
  perception/occnet/deformable_attention.cpp
  perception/occnet/deformable_sampling.cpp
  perception/occnet/detection_head.cpp
  perception/occnet/heads.cpp
  perception/occnet/occnet_config.cpp
  perception/occnet/occnet_model.cpp
  perception/occnet/part_times.cpp
  perception/occnet/voxel_decoder.cpp
)
