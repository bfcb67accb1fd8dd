# The Python module: the package occloop (python/occloop/) with its extension occloop._occloop,
# built into <build>/python/ for Debian's /usr/bin/python3 (its numpy, pandas and pytest); put that
# folder on PYTHONPATH. Its tests run with pytest from ctest.

# Python and pybind11 are found in cmake/OccLoopDependencies.cmake (the binary links the interpreter).

# The `python` planner (planner/python_planner.hpp), registered by apps/registries.cpp. It links
# no libpython: the executables that embed the interpreter link pybind11::embed themselves (the
# occloop binary, its tests and benchmark), and the module uses the python3 that loads it (Debian's
# links Python in statically: a second libpython in the process would be a second interpreter).
# With it, the numpy conversions the module shares (common/arrays.hpp).
occloop_library(occloop_python_planner
  SOURCES planner/python_planner.cpp common/arrays.cpp
  PUBLIC occloop_planning
  PRIVATE pybind11::pybind11
)

# NO_EXTRAS: no -flto, whose GCC bytecode lld (the project's linker) cannot read.
# common/arrays.cpp is compiled into both: pybind11's types are hidden, and so is every function
# whose signature has one, so the planner's library cannot export them to the module.
pybind11_add_module(occloop_python MODULE NO_EXTRAS
  common/arrays.cpp
  src/module.cpp
  src/convert.cpp
  src/bind_data.cpp
  src/bind_dataset.cpp
  src/bind_planning.cpp
  src/bind_runs.cpp
)
target_include_directories(occloop_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(occloop_python PRIVATE occloop_registries occloop_openloop occloop_closedloop occloop_pipeline occloop_report)
add_dependencies(occloop_python occloop_torch occloop_sumo)  # loaded on first use of a torch part or of SUMO
occloop_target_defaults(occloop_python)
set(occloop_python_dir ${PROJECT_BINARY_DIR}/python/occloop)
set_target_properties(occloop_python PROPERTIES CXX_VISIBILITY_PRESET hidden OUTPUT_NAME _occloop LIBRARY_OUTPUT_DIRECTORY ${occloop_python_dir})
configure_file(occloop/__init__.py ${occloop_python_dir}/__init__.py COPYONLY)

if(OCCLOOP_BUILD_TESTS)
  add_test(NAME Python.Pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_site.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The results browser in headless Chromium (Debian's chromium, chromium-driver, python3-selenium).
  add_test(NAME Report.Browser
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_site.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.Pytest Report.Browser PROPERTIES COST 30
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OCCLOOP_BINARY=$<TARGET_FILE:occloop>;SUMO_HOME=/usr/share/sumo")
endif()
