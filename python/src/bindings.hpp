#pragma once
// The parts of the module, each bound by its own file (python/src/module.cpp calls them).

#include <pybind11/pybind11.h>

namespace occloop::python {

namespace py = pybind11;

void bindData(py::module_& m);      // Volume, read_occupancy (bind_data.cpp)
void bindDataset(py::module_& m);   // Dataset (bind_dataset.cpp)
void bindPlanning(py::module_& m);  // Samples, Sample, PlanningStack, score (bind_planning.cpp)
void bindRuns(py::module_& m);      // run_openloop, run_closedloop (bind_runs.cpp)

}  // namespace occloop::python
