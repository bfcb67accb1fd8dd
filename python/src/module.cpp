// The extension module occloop._occloop (the package python/occloop/ re-exports it). Errors cross
// as Python exceptions carrying the C++ message: ConfigError (a config's file, key and line),
// DatasetError (a table and token), ValueError for std::invalid_argument, RuntimeError otherwise.

#include <pybind11/pybind11.h>

#include "apps/registries.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "python/src/bindings.hpp"

PYBIND11_MODULE(_occloop, m) {
  namespace py = pybind11;
  m.doc() = "OccLoop: datasets, occupancy, planning stacks and the open loop, numpy in and out.";
  py::register_exception<occloop::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<occloop::nuscenes::DatasetError>(m, "DatasetError", PyExc_RuntimeError);
  occloop::apps::registerAll();
  occloop::python::bindData(m);
  occloop::python::bindPlanning(m);
  occloop::python::bindRuns(m);
}
