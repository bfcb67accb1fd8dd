# Helpers that give every project target the same warnings and include root.

set(OCCLOOP_WARNINGS -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND OCCLOOP_WARNINGS -Wshadow=local)  # GCC's spelling; clang (the sanitizer tree) has no =local
else()
  list(APPEND OCCLOOP_WARNINGS -Wshadow-uncaptured-local)
endif()
list(APPEND OCCLOOP_WARNINGS -Wnon-virtual-dtor)

function(occloop_target_defaults target)
  target_compile_options(${target} PRIVATE ${OCCLOOP_WARNINGS})
  if(OCCLOOP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The project's libraries are shared, so that the torch module (apps/torch_module.hpp), which the
# binary loads only when a run needs torch, uses the registries and code of the binary's own
# libraries (one copy of each). The sanitizer tree, which has no torch module, keeps them static.
if(OCCLOOP_SANITIZE_CORE)
  set(OCCLOOP_LIBRARY_TYPE STATIC)
else()
  set(OCCLOOP_LIBRARY_TYPE SHARED)
endif()

# occloop_library(NAME SOURCES ... PUBLIC ... PRIVATE ...): a library rooted at the source tree.
function(occloop_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${OCCLOOP_LIBRARY_TYPE} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  occloop_target_defaults(${name})
endfunction()

# The test programs' own code is compiled at OCCLOOP_TEST_OPTIMIZATION (-O1: a third less compile
# time than Release's -O3 for the same warnings; the libraries they test keep the build type's
# flags). Empty: the build type's.
set(OCCLOOP_TEST_OPTIMIZATION "-O1" CACHE STRING "Optimization flag of the test programs' own sources")

# occloop_test(NAME SOURCES ... LINK ...): one gtest executable registered with ctest.
function(occloop_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} occloop_test_support GTest::gtest GTest::gtest_main)
  occloop_target_defaults(${name})
  if(OCCLOOP_TEST_OPTIMIZATION AND NOT OCCLOOP_SANITIZE_CORE)
    target_compile_options(${name} PRIVATE ${OCCLOOP_TEST_OPTIMIZATION})  # after the build type's -O3: it wins
  endif()
  if(OCCLOOP_SANITIZE_CORE)
    # The sanitizer tree builds its libraries file by file (their includes stay checked there) and
    # its test programs in unity batches, as the main build does.
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${OCCLOOP_UNITY_BATCH_SIZE})
  endif()
  if(TARGET occloop_sumo)  # loaded at run time by the tests that open a TrafficSim
    add_dependencies(${name} occloop_sumo)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "OCCLOOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()
