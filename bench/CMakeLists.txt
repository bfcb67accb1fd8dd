add_executable(occloop_bench_nuscenes_load nuscenes_load_bench.cpp)
target_link_libraries(occloop_bench_nuscenes_load PRIVATE occloop_core benchmark::benchmark)
occloop_target_defaults(occloop_bench_nuscenes_load)
set_target_properties(occloop_bench_nuscenes_load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(occloop_bench_planning planning_bench.cpp bench_main.cpp)
target_link_libraries(occloop_bench_planning PRIVATE occloop_planning occloop_gru occloop_python_planner ${OCCLOOP_EMBED_PYTHON} benchmark::benchmark)
target_compile_definitions(occloop_bench_planning PRIVATE OCCLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
occloop_target_defaults(occloop_bench_planning)
set_target_properties(occloop_bench_planning PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(occloop_bench_sim sim_bench.cpp bench_main.cpp)
target_link_libraries(occloop_bench_sim PRIVATE occloop_openloop occloop_closedloop occloop_sim TBB::tbb benchmark::benchmark)
occloop_target_defaults(occloop_bench_sim)
target_compile_definitions(occloop_bench_sim PRIVATE OCCLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(occloop_bench_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(occloop_bench_sim occloop_sumo)  # loaded when it opens a TrafficSim

add_executable(occloop_bench_occnet occnet_bench.cpp)
target_link_libraries(occloop_bench_occnet PRIVATE occloop_occnet CLI11::CLI11)
if(TORCH_CUDA_LIBRARIES)  # a CUDA libtorch: the benchmark reports torch's peak GPU allocation
  target_compile_definitions(occloop_bench_occnet PRIVATE OCCLOOP_TORCH_CUDA)
endif()
occloop_target_defaults(occloop_bench_occnet)
set_target_properties(occloop_bench_occnet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(occloop_bench_startup startup_bench.cpp)
target_link_libraries(occloop_bench_startup PRIVATE benchmark::benchmark)
target_compile_definitions(occloop_bench_startup PRIVATE OCCLOOP_BINARY="$<TARGET_FILE:occloop>")
occloop_target_defaults(occloop_bench_startup)
set_target_properties(occloop_bench_startup PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(occloop_bench_startup occloop)
