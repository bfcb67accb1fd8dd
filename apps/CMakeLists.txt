# The command line's shared parts (where a command's logs come from, option checks), for the binary
# and the torch module.
occloop_library(occloop_cli
  SOURCES dataset_args.cpp cli_checks.cpp
  PUBLIC occloop_core occloop_sim CLI11::CLI11
)

# The registries, filled by the binary and the Python module (python/); the torch parts as entries
# that load the torch module on first use (torch_module.hpp).
occloop_library(occloop_registries
  SOURCES registries.cpp torch_parts.cpp
  PUBLIC occloop_planning occloop_perception occloop_python_planner CLI11::CLI11
  PRIVATE ${CMAKE_DL_LIBS}
)

# The torch module, liboccloop_torch.so, beside liboccloop_registries.so (where torch_parts.cpp
# looks for it): everything that runs torch, loaded by the binary and the Python module when a
# run needs it.
add_library(occloop_torch MODULE
  torch_module.cpp
  cmd_train_gru.cpp
  cmd_train_occ.cpp
  cmd_calibrate_occ.cpp
  cmd_infer.cpp
  torch_args.cpp
)
target_link_libraries(occloop_torch PRIVATE occloop_cli occloop_gru occloop_occnet occloop_learn occloop_openloop occloop_pipeline nlohmann_json::nlohmann_json TBB::tbb)
occloop_target_defaults(occloop_torch)
set_target_properties(occloop_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_executable(occloop
  main.cpp
  cmd_info.cpp
  cmd_render.cpp
  cmd_convert_occ.cpp
  cmd_render_occ.cpp
  cmd_eval_occ.cpp
  cmd_eval_det.cpp
  cmd_baseline_occ.cpp
  cmd_annotate_occ.cpp
  cmd_plan_viz.cpp
  cmd_synth.cpp
  cmd_openloop.cpp
  cmd_learn_weights.cpp
  cmd_closedloop.cpp
  cmd_regress.cpp
  cmd_check_scenario.cpp
  cmd_report.cpp
)
target_link_libraries(occloop PRIVATE ${OCCLOOP_EMBED_PYTHON} occloop_cli occloop_registries occloop_core occloop_perception occloop_annotation occloop_planning occloop_openloop occloop_closedloop occloop_sweep occloop_regress occloop_report occloop_sim CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
occloop_target_defaults(occloop)
set_target_properties(occloop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(occloop occloop_torch occloop_sumo)  # the binary loads them
