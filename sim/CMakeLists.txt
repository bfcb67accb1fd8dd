# Simulation, in eight libraries (nuPlan calls both loops "simulation"):
#   occloop_pipeline  the row config, PlanningStack, results log, bootstrap, child processes, run info
#   occloop_openloop  log replay: samples from nuScenes-layout logs, the open-loop experiment
#   occloop_sim       SUMO traffic, the synthetic world, sensors and the log writer (loads the
#                     SUMO module, liboccloop_sumo.so, the one target that links libsumo)
#   occloop_closedloop scenarios, the closed-loop runner, its metrics and score (through occloop_sim),
#                     and the closed loop on logs (through occloop_openloop's splits)
#   occloop_sweep     cost ablations: planner variants run as open- or closed-loop experiments
#   occloop_regress   the scenario library x rows in child processes: criteria, reports, JUnit
#   occloop_learn     learning on logs: the GRU refiner's and OccNet's training experiments (torch)
#   occloop_report    the results browser: a static site over results folders (no SUMO, no torch)
# The two loops share the pipeline; only occloop_sim and occloop_closedloop run SUMO.

# Build facts for run_info.yaml: versions at configure time, the git commit at build time.
execute_process(COMMAND sumo --version OUTPUT_VARIABLE sumo_version_text ERROR_QUIET)
string(REGEX MATCH "Version ([0-9.]+)" _ "${sumo_version_text}")
set(OCCLOOP_SUMO_VERSION "${CMAKE_MATCH_1}")
if(OCCLOOP_SUMO_VERSION STREQUAL "")
  set(OCCLOOP_SUMO_VERSION "unknown")
endif()
set(generated ${PROJECT_BINARY_DIR}/generated)
configure_file(pipeline/build_info.hpp.in ${generated}/sim/pipeline/build_info.hpp @ONLY)
add_custom_target(occloop_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${generated}/git_info.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/GitInfo.cmake
  BYPRODUCTS ${generated}/git_info.cpp
  COMMENT "git commit for run_info.yaml"
  VERBATIM)

occloop_library(occloop_pipeline
  SOURCES
    pipeline/pipeline_config.cpp
    pipeline/planning_stack.cpp
    pipeline/results_log.cpp
    pipeline/bootstrap.cpp
    pipeline/process_pool.cpp
    pipeline/run_info.cpp
    pipeline/row_pairs.cpp
    ${generated}/git_info.cpp
  PUBLIC
    occloop_core occloop_perception occloop_planning nlohmann_json::nlohmann_json
)
target_include_directories(occloop_pipeline PRIVATE ${generated})
add_dependencies(occloop_pipeline occloop_git_info)

occloop_library(occloop_openloop
  SOURCES
    openloop/sample_builder.cpp
    openloop/logged_route.cpp
    openloop/metric_ground_truth.cpp
    openloop/openloop_export.cpp
    openloop/openloop_summary.cpp
    openloop/openloop_report.cpp
    openloop/openloop_experiment.cpp
    openloop/log_samples.cpp
  PUBLIC
    occloop_pipeline
)

occloop_library(occloop_sim
  SOURCES
    traffic/sumo_environment.cpp
    traffic/traffic_sim.cpp
    traffic/scenario_generation.cpp
    world/sumo_net.cpp
    world/world.cpp
    world/actor_types.cpp
    world/actor_shapes.cpp
    world/voxelizer.cpp
    world/world_map.cpp
    world/observe.cpp
    sensors/sensor_rig.cpp
    sensors/ray_caster.cpp
    sensors/lidar_sim.cpp
    sensors/visibility_filter.cpp
    sensors/camera_render.cpp
    sensors/observation_cameras.cpp
    synth/synth_logs.cpp
  PUBLIC
    occloop_core occloop_perception nlohmann_json::nlohmann_json
  PRIVATE
    TBB::tbb pugixml::pugixml
)

# The SUMO module, liboccloop_sumo.so, beside liboccloop_sim.so (where traffic_sim.cpp looks for
# it): the only code that calls libsumo, loaded the first time a process opens a TrafficSim
# (sim/traffic/sumo_module.hpp). The binary, the test programs, the Python module and the
# simulation benchmark depend on it, so that building any of them builds it.
add_library(occloop_sumo MODULE traffic/libsumo_traffic_sim.cpp)
target_link_libraries(occloop_sumo PRIVATE occloop_sim SUMO::libsumocpp fmt::fmt)
occloop_target_defaults(occloop_sumo)
set_target_properties(occloop_sumo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The closed loop: scenarios, the runner (observe -> plan -> control -> SUMO), metrics and score.
occloop_library(occloop_closedloop
  SOURCES
    closedloop/scenario_config.cpp
    closedloop/scenario.cpp
    closedloop/closed_loop_metrics.cpp
    closedloop/traffic_signals.cpp
    closedloop/closed_loop_comparison.cpp
    closedloop/open_loop_scenes.cpp
    closedloop/traffic_backend.cpp
    closedloop/sumo_traffic.cpp
    closedloop/log_traffic.cpp
    closedloop/log_episode.cpp
    closedloop/observation_provider.cpp
    closedloop/episode_setting.cpp
    closedloop/pdm_score.cpp
    closedloop/pdms_scorer.cpp
    closedloop/episode_observers.cpp
    closedloop/closed_loop_runner.cpp
    closedloop/closed_loop_experiment.cpp
    closedloop/episode_plots.cpp
    closedloop/episode_bev.cpp
    closedloop/scenario_render.cpp
  PUBLIC
    occloop_pipeline occloop_openloop occloop_sim
)

# Cost-function ablations over either loop: planner variants, each an experiment of its own.
occloop_library(occloop_sweep
  SOURCES
    sweep/sweep.cpp
  PUBLIC
    occloop_openloop occloop_closedloop
)

# Scenario regression: the library x rows, each case an `occloop closedloop` child process.
occloop_library(occloop_regress
  SOURCES
    regress/regression.cpp
    regress/regression_report.cpp
    regress/regression_baseline.cpp
  PUBLIC
    occloop_closedloop occloop_regress_cases
  PRIVATE
    pugixml::pugixml
)

# Learning on logs: the training experiments of the GRU refiner (`occloop train-gru`) and of the
# OccNet family (`occloop train-occ`).
occloop_library(occloop_learn
  SOURCES
    learn/gru_training.cpp
    learn/occnet_training.cpp
  PUBLIC
    occloop_openloop occloop_gru occloop_occnet
)

# The results browser (its own folder's CMakeLists: the sanitizer tree builds it with core).
add_subdirectory(report)
