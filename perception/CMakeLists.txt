occloop_library(occloop_perception
  SOURCES
    metrics/occupancy_metrics.cpp
    metrics/ssc_evaluation.cpp
    metrics/ray_metrics.cpp
    metrics/lidarseg_metrics.cpp
    sources/perception_source.cpp
    scene/map_raster.cpp
    sources/noisy_source.cpp
    sources/prediction_sources.cpp
  PUBLIC
    occloop_core
)

add_subdirectory(occnet)
