// occloop.Volume (an occupancy volume with numpy views of its labels, flow and masks),
// occloop.read_occupancy and occloop.Dataset (a nuScenes-layout dataroot).

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/classes/class_tables.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/grid/occupancy_volume.hpp"
#include "python/common/arrays.hpp"
#include "python/src/bindings.hpp"
#include "python/src/convert.hpp"

namespace occloop::python {

namespace {

using VolumePtr = std::shared_ptr<OccupancyVolume>;

// A per-voxel array of the volume as numpy indexed [x, y, z] (the storage is z-major: x fastest).
template <class T>
py::array_t<T> voxelView(const OccupancyVolume& v, T* data, py::handle owner) {
  const auto& d = v.spec().dims;
  return arrayView(data, {d.x(), d.y(), d.z()}, {1, d.x(), py::ssize_t(d.x()) * d.y()}, owner);
}

py::object flowView(OccupancyVolume& v, py::handle owner) {
  if (!v.hasFlow()) return py::none();
  const auto& d = v.spec().dims;
  float* data = v.enableFlow().data()->data();
  return arrayView(data, {d.x(), d.y(), d.z(), 2}, {2, 2 * d.x(), 2 * py::ssize_t(d.x()) * d.y(), 1}, owner);
}

py::dict specDict(const VoxelGridSpec& s) {
  py::dict d;
  d["name"] = s.name;
  d["min"] = std::vector<double>{s.min.x(), s.min.y(), s.min.z()};
  d["voxel_size"] = std::vector<double>{s.voxel_size.x(), s.voxel_size.y(), s.voxel_size.z()};
  d["dims"] = std::vector<int>{s.dims.x(), s.dims.y(), s.dims.z()};
  return d;
}

// A volume on a preset grid from an (X, Y, Z) uint8 array (copied into the volume's storage).
VolumePtr volumeFromLabels(const py::array_t<std::uint8_t>& labels, const std::string& grid, const std::string& scheme,
                           const std::string& frame) {
  auto v = std::make_shared<OccupancyVolume>(VoxelGridSpec::preset(grid), volumeFrameFromString(frame),
                                             classSchemeFromString(scheme));
  const auto& d = v->spec().dims;
  if (labels.ndim() != 3 || labels.shape(0) != d.x() || labels.shape(1) != d.y() || labels.shape(2) != d.z()) {
    throw py::value_error("Volume.from_labels: labels must have the grid's shape (" + std::to_string(d.x()) + ", " +
                          std::to_string(d.y()) + ", " + std::to_string(d.z()) + ") of " + grid);
  }
  const auto in = labels.unchecked<3>();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x) v->setLabel(x, y, z, in(x, y, z));
  return v;
}

void bindVolume(py::module_& m) {
  py::class_<OccupancyVolume, VolumePtr>(m, "Volume", "An occupancy volume: labels (and flow, masks) on a voxel grid.")
      .def_static("from_labels", &volumeFromLabels, py::arg("labels"), py::arg("grid") = "openocc_v1",
                  py::arg("scheme") = "openocc", py::arg("frame") = "lidar",
                  "A volume from an (X, Y, Z) uint8 array on a preset grid (openocc_v1, occ3d, ...).")
      .def_property_readonly("spec", [](const OccupancyVolume& v) { return specDict(v.spec()); },
                             "The grid: name, min (m), voxel_size (m), dims (X, Y, Z).")
      .def_property_readonly("scheme", [](const OccupancyVolume& v) { return std::string(toString(v.scheme())); })
      .def_property_readonly("frame", [](const OccupancyVolume& v) { return std::string(toString(v.frame())); })
      .def_property_readonly(
          "labels", [](py::object self) { auto& v = self.cast<OccupancyVolume&>(); return voxelView(v, v.labels().data(), self); },
          "The labels as a writable (X, Y, Z) uint8 view of the volume's storage (no copy).")
      .def_property_readonly("flow", [](py::object self) { return flowView(self.cast<OccupancyVolume&>(), self); },
                             "(X, Y, Z, 2) float32 view of the flow (m/s), or None.")
      .def_property_readonly(
          "mask_camera",
          [](py::object self) -> py::object {
            auto& v = self.cast<OccupancyVolume&>();
            if (!v.hasCameraMask()) return py::none();
            return voxelView(v, const_cast<std::uint8_t*>(v.cameraMask().data()), self);
          },
          "(X, Y, Z) uint8 view of the camera-visibility mask, or None.")
      .def("class_counts", &OccupancyVolume::classCounts, "Voxels per label.")
      .def("label_name", [](const OccupancyVolume& v, int label) { return std::string(labelName(v.scheme(), label)); })
      .def("__repr__", [](const OccupancyVolume& v) { return "<occloop.Volume " + v.spec().describe() + ">"; });
  m.def("read_occupancy", [](const std::filesystem::path& p) { return std::make_shared<OccupancyVolume>(readOccupancyFile(p)); },
        py::arg("path"), "Reads an OpenOcc v1 (.npy/.bin), Occ3D or OpenOcc v2 (.npz) occupancy file.");
}

}  // namespace

void bindData(py::module_& m) {
  bindVolume(m);
  bindDataset(m);
}

}  // namespace occloop::python
