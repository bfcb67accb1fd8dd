occloop_library(occloop_perception
  SOURCES
    metrics/occupancy_metrics.cpp
    metrics/ssc_evaluation.cpp
    metrics/irregular_objects.cpp
    metrics/ray_metrics.cpp
    metrics/lidarseg_metrics.cpp
    metrics/detection_eval.cpp
    metrics/detection_io.cpp
    metrics/bev_segmentation_metrics.cpp
    metrics/occupancy_baselines.cpp
    sources/perception_source.cpp
    scene/map_raster.cpp
    sources/noisy_source.cpp
    sources/prediction_sources.cpp
  PUBLIC
    occloop_core
)

# The OpenOcc annotation pipeline (`occloop annotate-occ`): labels from LiDAR sweeps and boxes.
occloop_library(occloop_annotation
  SOURCES
    annotation/box_track.cpp
    annotation/scene_sweeps.cpp
    annotation/voxel_votes.cpp
    annotation/key_frame_annotator.cpp
    annotation/annotate_occ.cpp
  PUBLIC
    occloop_core
  PRIVATE
    TBB::tbb
)

add_subdirectory(occnet)
