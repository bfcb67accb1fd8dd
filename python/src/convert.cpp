#include "python/src/convert.hpp"

#include <cmath>

namespace occloop::python {

YAML::Node yamlFromPython(const py::handle& value, const std::string& where) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>());
  if (py::isinstance<py::int_>(value)) return YAML::Node(value.cast<long long>());
  if (py::isinstance<py::float_>(value)) return YAML::Node(value.cast<double>());
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node node(YAML::NodeType::Map);
    for (const auto& [k, v] : value.cast<py::dict>()) {
      const std::string key = py::str(k).cast<std::string>();
      node[key] = yamlFromPython(v, where + "." + key);
    }
    return node;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node node(YAML::NodeType::Sequence);
    int i = 0;
    for (const auto& v : value) node.push_back(yamlFromPython(v, where + "[" + std::to_string(i++) + "]"));
    return node;
  }
  throw py::type_error(where + ": a " + py::type::of(value).attr("__name__").cast<std::string>() +
                       " is no config value (dict, list, str, bool, int, float or None)");
}

py::object pythonFromJson(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

}  // namespace occloop::python
