# The planning core: plain data in, plain data out. OMPL and Ceres are linked here for the
# samplers and refiners; FCL for exact box-vs-box checks.
occloop_library(occloop_planning
  SOURCES
    collision/box_collision.cpp
  PUBLIC
    occloop_core
  PRIVATE
    fcl occloop::ompl Ceres::ceres
)
