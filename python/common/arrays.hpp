#pragma once
// numpy arrays of the planning types, shared by the Python module (python/src/) and the `python`
// planner (python/planner/): the BEV layers, boxes and trajectories cross the boundary one way.
// Arrays take over the C++ vectors they are given (no copy); a caller that must keep its own
// passes a copy.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "core/geometry/box.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"

namespace occloop::python {

namespace py = pybind11;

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

// grid (min_x, min_y, resolution, nx, ny), dt, obstacle [step, x cell, y cell], drivable and
// lane_divider [x cell, y cell] (float32 views of the layers' y-major storage).
py::dict bevArrays(BevLayers bev);

// center (N, 3), size (N, 3: length, width, height), yaw (N), velocity (N, 3; NaN where unknown),
// and the lists category, token and instance.
py::dict boxColumns(const std::vector<Box3D>& boxes);

// (N, 5): t, x, y, yaw, v.
py::array_t<double> trajectoryArray(const Trajectory& t);

// A trajectory from (N, 3) x, y, yaw (t = dt .. N dt, v from the spacing) or (N, 5) t, x, y, yaw, v;
// std::invalid_argument, starting with `who`, for another shape or a non-finite value.
Trajectory trajectoryFromArray(const py::handle& poses, double dt, const std::string& who);

}  // namespace occloop::python
