#pragma once
// Conversions at the Python boundary: Python values to YAML nodes (a config given as a dict is read
// by the same strict reader as a file, so its errors name the key) and JSON to Python values. The
// numpy arrays: python/common/arrays.hpp.

#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/config/yaml_config.hpp"

namespace occloop::python {

namespace py = pybind11;

// dict, list, tuple, str, bool, int, float and None; anything else is a TypeError naming `where`.
YAML::Node yamlFromPython(const py::handle& value, const std::string& where);

// A config struct from a dict (read as YAML named `source`) or from a YAML file's path (str).
template <class T>
T configFromPython(const py::handle& value, const std::string& source) {
  if (py::isinstance<py::str>(value)) return loadYamlFile<T>(value.cast<std::string>());
  T out;
  readYaml(yamlFromPython(value, source), source, out);
  return out;
}

py::object pythonFromJson(const nlohmann::json& value);

}  // namespace occloop::python
