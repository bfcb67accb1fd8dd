# The registries, filled by the binary and the Python module (python/).
occloop_library(occloop_registries
  SOURCES registries.cpp
  PUBLIC occloop_planning occloop_gru occloop_perception occloop_occnet occloop_python_planner
)

add_executable(occloop
  main.cpp
  cmd_info.cpp
  cmd_render.cpp
  cmd_convert_occ.cpp
  cmd_render_occ.cpp
  cmd_eval_occ.cpp
  cmd_eval_det.cpp
  cmd_baseline_occ.cpp
  cmd_plan_viz.cpp
  cmd_synth.cpp
  cmd_openloop.cpp
  cmd_learn_weights.cpp
  cmd_closedloop.cpp
  cmd_regress.cpp
  cmd_check_scenario.cpp
  cmd_report.cpp
  dataset_args.cpp
  cli_checks.cpp
  # torch's headers: last, so that the unity build puts them in one batch (tests/CMakeLists.txt)
  cmd_train_gru.cpp
  cmd_train_occ.cpp
  cmd_infer.cpp
  torch_args.cpp
)
target_link_libraries(occloop PRIVATE pybind11::embed occloop_registries occloop_core occloop_perception occloop_planning occloop_gru occloop_learn occloop_occnet occloop_openloop occloop_closedloop occloop_sweep occloop_regress occloop_report occloop_sim CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
occloop_target_defaults(occloop)
set_target_properties(occloop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
