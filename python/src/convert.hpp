#pragma once
// Conversions at the Python boundary: Python values to YAML nodes (a config given as a dict is read
// by the same strict reader as a file, so its errors name the key), JSON to Python values, and
// numpy views of C++ storage (no copies of large arrays).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

// A numpy array over `data` (shape and strides in elements), kept alive by `owner`.
template <class T>
py::array_t<T> arrayView(T* data, const std::vector<py::ssize_t>& shape, const std::vector<py::ssize_t>& strides,
                         py::handle owner) {
  std::vector<py::ssize_t> byte_strides;
  for (const py::ssize_t s : strides) byte_strides.push_back(s * static_cast<py::ssize_t>(sizeof(T)));
  return py::array_t<T>(shape, byte_strides, data, owner);
}

// A numpy array that takes over `values` (moved, not copied), shaped `shape` (C order).
template <class T>
py::array_t<T> arrayOwning(std::vector<T>&& values, const std::vector<py::ssize_t>& shape) {
  auto owned = std::make_unique<std::vector<T>>(std::move(values));
  T* data = owned->data();
  py::capsule owner(owned.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
  owned.release();
  std::vector<py::ssize_t> strides(shape.size(), 1);
  for (std::size_t k = shape.size(); k-- > 1;) strides[k - 1] = strides[k] * shape[k];
  return arrayView(data, shape, strides, owner);
}

}  // namespace occloop::python
