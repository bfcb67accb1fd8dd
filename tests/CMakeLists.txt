include(GoogleTest)

add_library(occloop_test_support STATIC support/test_support.cpp)
target_include_directories(occloop_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(occloop_test_support PUBLIC occloop_core GTest::gtest)
occloop_target_defaults(occloop_test_support)

occloop_test(occloop_core_tests
  SOURCES
    core/transform_test.cpp
    core/box_test.cpp
    core/voxel_grid_test.cpp
    core/class_tables_test.cpp
    core/yaml_config_test.cpp
    core/file_io_test.cpp
    core/npy_test.cpp
    core/lidar_io_test.cpp
    core/image_io_test.cpp
    core/external_tool_test.cpp
    core/occupancy_io_test.cpp
    core/nuscenes_fixture_test.cpp
    core/nuscenes_roundtrip_test.cpp
    core/nuscenes_errors_test.cpp
    core/expansions_test.cpp
    core/progress_test.cpp
    core/bev_render_test.cpp
    core/fast_trig_test.cpp
    core/linear_assignment_test.cpp
    core/savitzky_golay_test.cpp
    core/cell_index_test.cpp
    core/vehicle_params_test.cpp
  LINK occloop_core nlohmann_json::nlohmann_json
)

# The results browser: core only, so in the sanitizer tree too.
occloop_test(occloop_report_tests
  SOURCES sim/report_test.cpp
  LINK occloop_report
)
target_compile_definitions(occloop_report_tests PRIVATE OCCLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The sanitizer tree (OCCLOOP_SANITIZE_CORE) builds the core library and the results browser alone:
# its tests end here.
if(OCCLOOP_SANITIZE_CORE)
  return()
endif()

# The unity build (cmake/OccLoopBuildSpeed.cmake) compiles a target's sources in batches of their
# order; torch's headers cost ~13 s in each batch that includes them, so the sources that include
# torch come last, in as few batches as they fill.
occloop_test(occloop_perception_tests
  SOURCES
    perception/occupancy_metrics_test.cpp
    perception/map_raster_test.cpp
    perception/noisy_source_test.cpp
    perception/segmentation_source_test.cpp
    perception/ray_metrics_test.cpp
    perception/lidarseg_metrics_test.cpp
    perception/detection_eval_test.cpp
    perception/occupancy_baselines_test.cpp
    perception/annotation_test.cpp
    perception/volume_tensor_test.cpp  # torch's headers from here on
    perception/deformable_attention_test.cpp
    perception/backbone_test.cpp
    perception/heads_test.cpp
    perception/camera_projection_test.cpp
    perception/bev_encoder_test.cpp
    perception/occnet_model_test.cpp
    perception/occnet_training_test.cpp
    perception/occnet_source_test.cpp
    perception/detection_head_test.cpp
  LINK occloop_perception occloop_occnet occloop_annotation
)

occloop_test(occloop_planning_tests
  SOURCES
    planning/box_collision_test.cpp
    planning/footprint_test.cpp
    planning/cost_terms_test.cpp
    planning/sampler_test.cpp
    planning/pdm_planner_test.cpp
    planning/rasterizer_test.cpp
    planning/planner_test.cpp
    planning/pruning_test.cpp
    planning/cost_weight_learning_test.cpp
    planning/open_loop_metrics_test.cpp
    planning/controller_test.cpp
  LINK occloop_planning
)

# Every registered planner through the planner contract and every shipped planner file, the
# `python` planner (a class written in Python, python/planner/) included, and its own tests.
occloop_test(occloop_planner_contract_tests
  SOURCES planning/planner_contract_test.cpp planning/planner_config_test.cpp python/python_planner_test.cpp
  LINK occloop_planning occloop_python_planner ${OCCLOOP_EMBED_PYTHON}
)

occloop_test(occloop_gru_tests
  SOURCES planning/gru_refiner_test.cpp planning/learned_cost_volume_test.cpp
  LINK occloop_gru
)

occloop_test(occloop_sim_tests
  SOURCES sim/sumo_environment_test.cpp sim/traffic_sim_test.cpp sim/world_test.cpp sim/voxelizer_test.cpp sim/sensors_test.cpp sim/visibility_filter_test.cpp sim/synth_test.cpp
  LINK occloop_sim
)

# The pipeline shared by both loops, and log replay: neither links SUMO.
occloop_test(occloop_pipeline_tests
  SOURCES sim/pipeline_config_test.cpp sim/planning_stack_test.cpp sim/results_log_test.cpp sim/bootstrap_test.cpp
          sim/process_pool_test.cpp sim/run_info_test.cpp
  LINK occloop_pipeline
)
# Their configs name the OccNet row: the registries' entries, which load the torch module only to
# build one (apps/torch_module.hpp).
occloop_test(occloop_openloop_tests
  SOURCES sim/openloop_units_test.cpp sim/sweep_test.cpp
  LINK occloop_openloop occloop_sweep occloop_sim occloop_registries ${OCCLOOP_EMBED_PYTHON}
)

# The command-line front end, run as a user would.
occloop_test(occloop_apps_tests
  SOURCES apps/cli_test.cpp apps/regress_cli_test.cpp
  LINK occloop_core nlohmann_json::nlohmann_json
)
target_compile_definitions(occloop_apps_tests PRIVATE OCCLOOP_BINARY="$<TARGET_FILE:occloop>")
add_dependencies(occloop_apps_tests occloop)

# The tests that make and run OccNet-family models in both loops and through the command line:
# apart, so that only their processes load libtorch (about half a second each).
occloop_test(occloop_loop_torch_tests
  SOURCES sim/openloop_test.cpp sim/closedloop_test.cpp apps/train_occ_cli_test.cpp sim/occnet_epoch_order_test.cpp
  LINK occloop_openloop occloop_closedloop occloop_occnet occloop_learn nlohmann_json::nlohmann_json
)
target_compile_definitions(occloop_loop_torch_tests PRIVATE OCCLOOP_BINARY="$<TARGET_FILE:occloop>")
add_dependencies(occloop_loop_torch_tests occloop)

occloop_test(occloop_regress_tests
  SOURCES sim/regress_test.cpp
  LINK occloop_regress
)

occloop_test(occloop_closedloop_tests
  SOURCES sim/scenario_static_test.cpp sim/closedloop_signals_test.cpp sim/closedloop_comparison_test.cpp sim/episode_bev_test.cpp sim/scenario_traffic_test.cpp sim/traffic_backend_test.cpp sim/log_traffic_test.cpp sim/log_loop_test.cpp
          sim/epdms_test.cpp
  LINK occloop_closedloop pugixml::pugixml
)

# COST (seconds, about what each took here) lets ctest start the longest tests first on a machine
# without its own timings (CTestCostData.txt), so none of them ends the run alone on one core.

# The Slurm scripts on a one-node cluster started by the test itself (skipped, exit 77, where Slurm
# is not installed or cannot start, unless CI=true).
add_test(NAME Slurm.RegressShardsOnSlurmMergeToTheLocalRun
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_regress_test.sh $<TARGET_FILE:occloop>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.RegressShardsOnSlurmMergeToTheLocalRun PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 COST 50)

# A seeded sample of the bad-input suite (scripts/badinput.py): malformed configs, scenarios,
# nuScenes tables, occupancy files and command-line options through ten subcommands; a crash, a
# hang, an unclear message or a base config that does not run fails it. The whole suite:
# scripts/badinput.py (see README, "Configuration").
add_test(NAME BadInput.ASampleOfTheSuiteIsRefusedClearly
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/badinput.py --occloop $<TARGET_FILE:occloop> --per-command 6
                 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR}/badinput
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(BadInput.ASampleOfTheSuiteIsRefusedClearly PROPERTIES TIMEOUT 900 COST 120 ENVIRONMENT SUMO_HOME=/usr/share/sumo)

# Faults a long run must survive (scripts/faults.py): SIGKILL mid-run and resume, a child killed
# by a signal, a second run into a folder in use, a full disk (a file-size limit stands in for it).
foreach(fault IN ITEMS regress-sigkill regress-child sweep-child closedloop-lock openloop-full-disk synth-full-disk)
  add_test(NAME Faults.${fault}
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/faults.py ${fault} --occloop $<TARGET_FILE:occloop>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Faults.${fault} PROPERTIES TIMEOUT 600 COST 10 ENVIRONMENT SUMO_HOME=/usr/share/sumo)
endforeach()

# The standalone forward benchmark (bench/standalone) builds from a list of sources of its own:
# every .cpp that its files' includes reach must be on it.
add_test(NAME StandaloneBench.SourcesCoverTheirIncludes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckSourceClosure.cmake)
