# The planning core: plain data in, plain data out (no torch: the GRU lives in planning/gru).
occloop_library(occloop_planning
  SOURCES
    core/planning_input.cpp
    raster/rasterizer.cpp
    sampling/trajectory_sampler.cpp
    sampling/ompl_curves_sampler.cpp
    costs/footprint.cpp
    costs/cost_context.cpp
    costs/cost_terms.cpp
    costs/route_cost_terms.cpp
    costs/cost_volume.cpp
    costs/normalization.cpp
    refine/refiner.cpp
    planners/sampling_planner.cpp
    planners/pdm_planner.cpp
    planners/planner_config.cpp
    learn/cost_weight_learning.cpp
    collision/box_collision.cpp
    viz/plan_render.cpp
    metrics/open_loop_metrics.cpp
    control/kinematic_bicycle.cpp
    control/controller.cpp
  PUBLIC
    occloop_core occloop_perception
  PRIVATE
    fcl occloop::ompl Ceres::ceres
)
add_subdirectory(gru)
