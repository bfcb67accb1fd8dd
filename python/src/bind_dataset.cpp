// occloop.Dataset: a nuScenes-layout dataroot's scenes, samples and boxes.

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/formats/nuscenes/dataset.hpp"
#include "python/common/arrays.hpp"
#include "python/src/bindings.hpp"

namespace occloop::python {

namespace {

using nuscenes::Dataset;
using nuscenes::Token;

nuscenes::BoxFrame boxFrame(const std::string& name) {
  if (name == "global") return nuscenes::BoxFrame::Global;
  if (name == "ego") return nuscenes::BoxFrame::Ego;
  if (name == "sensor") return nuscenes::BoxFrame::Sensor;
  throw py::value_error("frame '" + name + "': one of global, ego, sensor");
}

py::list scenes(const Dataset& ds) {
  py::list out;
  for (const auto& s : ds.tables().scene) {
    py::dict d;
    d["token"] = s.token.str();
    d["name"] = s.name;
    d["description"] = s.description;
    d["nbr_samples"] = s.nbr_samples;
    out.append(d);
  }
  return out;
}

// The scene named by its name or token.
const nuscenes::Scene& sceneNamed(const Dataset& ds, const std::string& key) {
  for (const auto& s : ds.tables().scene) {
    if (s.name == key || s.token.str() == key) return s;
  }
  throw nuscenes::DatasetError("scene: no row named or with token " + key);
}

py::list samples(const Dataset& ds, const std::string& scene) {
  py::list out;
  const auto add = [&](const nuscenes::Sample& s) {
    py::dict d;
    d["token"] = s.token.str();
    d["timestamp"] = s.timestamp;
    d["scene"] = ds.sceneOf(s).name;
    out.append(d);
  };
  if (!scene.empty()) {
    for (const auto* s : ds.samplesOf(sceneNamed(ds, scene))) add(*s);
    return out;
  }
  for (const auto& sc : ds.tables().scene) {
    for (const auto* s : ds.samplesOf(sc)) add(*s);
  }
  return out;
}

}  // namespace

void bindDataset(py::module_& m) {
  py::class_<Dataset, std::shared_ptr<Dataset>>(m, "Dataset", "A nuScenes-layout dataroot (real nuScenes or synthetic logs).")
      .def(py::init([](const std::filesystem::path& dataroot, const std::string& version) {
             return std::make_shared<Dataset>(Dataset::load(dataroot, version));
           }),
           py::arg("dataroot"), py::arg("version") = "v1.0-mini", py::call_guard<py::gil_scoped_release>(),
           "Reads <dataroot>/<version>/*.json.")
      .def_property_readonly("dataroot", &Dataset::dataroot)
      .def_property_readonly("version", &Dataset::version)
      .def_property_readonly("problems", &Dataset::problems, "The first problems the reader found (table, token, field).")
      .def("scenes", &scenes, "Every scene: token, name, description, nbr_samples.")
      .def("samples", &samples, py::arg("scene") = "",
           "The samples of a scene (by name or token), or of every scene, in time order: token, timestamp, scene.")
      .def(
          "boxes",
          [](const Dataset& ds, const std::string& sample, const std::string& frame) {
            return boxColumns(ds.boxes(ds.sample(Token::fromString(sample)), boxFrame(frame)));
          },
          py::arg("sample"), py::arg("frame") = "ego",
          "A sample's boxes in the global, ego or LIDAR_TOP frame: center (N, 3), size (N, 3; length, width, "
          "height), yaw (N), velocity (N, 3; NaN where unknown), category, token and instance (lists).");
}

}  // namespace occloop::python
