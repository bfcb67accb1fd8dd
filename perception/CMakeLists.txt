occloop_library(occloop_perception
  SOURCES
    metrics/occupancy_metrics.cpp
  PUBLIC
    occloop_core
)

add_subdirectory(occnet)
