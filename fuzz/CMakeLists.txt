# libFuzzer targets for the readers of untrusted input (built in the OCCLOOP_SANITIZE_CORE tree,
# with its sanitizers). ctest runs each for OCCLOOP_FUZZ_SECONDS on its seeds (generated ones and
# the shared fixtures' files, see run_fuzzer.sh) after replaying its committed regression inputs
# (fuzz/regressions/<target>/: every crash found, kept). scripts/fuzz.sh runs them long.
set(OCCLOOP_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz target runs in ctest")
set(OCCLOOP_FUZZ_TARGETS npy nuscenes_tables openocc_index map_expansion yaml_config scenario)
# The scenario loader is simulation code; its reading half needs only the core, headers and the
# actor-type table (the generated traffic's default vehicle mix, also read by the YAML configs).
set(fuzz_actor_types ${PROJECT_SOURCE_DIR}/sim/world/actor_types.cpp)
set(fuzz_scenario_sources ${PROJECT_SOURCE_DIR}/sim/closedloop/scenario_config.cpp ${fuzz_actor_types})
set(fuzz_yaml_config_sources ${fuzz_actor_types})
foreach(name IN LISTS OCCLOOP_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${fuzz_${name}_sources})
  target_link_libraries(fuzz_${name} PRIVATE occloop_core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  occloop_target_defaults(fuzz_${name})
  add_test(NAME Fuzz.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}> ${name} ${OCCLOOP_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 300)
endforeach()
