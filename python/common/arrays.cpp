#include "python/common/arrays.hpp"

#include <cmath>
#include <stdexcept>

namespace occloop::python {

py::dict bevArrays(BevLayers bev) {
  const py::ssize_t nx = bev.grid.nx, ny = bev.grid.ny, steps = bev.steps;
  py::dict d;
  d["grid"] = py::dict(py::arg("min_x") = bev.grid.min_x, py::arg("min_y") = bev.grid.min_y,
                       py::arg("resolution") = bev.grid.resolution, py::arg("nx") = bev.grid.nx, py::arg("ny") = bev.grid.ny);
  d["dt"] = bev.dt;
  d["obstacle"] = arrayOwning(std::move(bev.obstacle), {steps, ny, nx}).attr("transpose")(0, 2, 1);
  d["drivable"] = arrayOwning(std::move(bev.drivable), {ny, nx}).attr("T");
  d["lane_divider"] = arrayOwning(std::move(bev.lane_divider), {ny, nx}).attr("T");
  return d;
}

py::dict boxColumns(const std::vector<Box3D>& boxes) {
  const auto n = static_cast<py::ssize_t>(boxes.size());
  std::vector<double> center, size, velocity, yaw;
  py::list category, token, instance;
  for (const auto& b : boxes) {
    center.insert(center.end(), {b.center.x(), b.center.y(), b.center.z()});
    size.insert(size.end(), {b.length(), b.width(), b.height()});
    velocity.insert(velocity.end(), {b.velocity.x(), b.velocity.y(), b.velocity.z()});
    yaw.push_back(b.yaw());
    category.append(b.category);
    token.append(b.token);
    instance.append(b.instance);
  }
  py::dict d;
  d["center"] = arrayOwning(std::move(center), {n, 3});
  d["size"] = arrayOwning(std::move(size), {n, 3});
  d["yaw"] = arrayOwning(std::move(yaw), {n});
  d["velocity"] = arrayOwning(std::move(velocity), {n, 3});
  d["category"] = category;
  d["token"] = token;
  d["instance"] = instance;
  return d;
}

py::array_t<double> trajectoryArray(const Trajectory& t) {
  std::vector<double> v;
  for (const auto& p : t.points) v.insert(v.end(), {p.t, p.x, p.y, p.yaw, p.v});
  return arrayOwning(std::move(v), {static_cast<py::ssize_t>(t.size()), 5});
}

Trajectory trajectoryFromArray(const py::handle& poses, double dt, const std::string& who) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  if (!a || a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 5)) {
    throw std::invalid_argument(who + ": poses are an (N, 3) array of x, y, yaw or (N, 5) of t, x, y, yaw, v");
  }
  const auto r = a.unchecked<2>();
  const bool full = r.shape(1) == 5;
  Trajectory t;
  double x0 = 0.0, y0 = 0.0;
  for (py::ssize_t k = 0; k < r.shape(0); ++k) {
    TrajectoryPoint p;
    p.t = full ? r(k, 0) : (k + 1) * dt;
    p.x = r(k, full ? 1 : 0), p.y = r(k, full ? 2 : 1), p.yaw = r(k, full ? 3 : 2);
    p.v = full ? r(k, 4) : std::hypot(p.x - x0, p.y - y0) / dt;
    x0 = p.x, y0 = p.y;
    if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw) || !std::isfinite(p.v)) {
      throw std::invalid_argument(who + ": a non-finite pose at step " + std::to_string(k + 1));
    }
    t.points.push_back(p);
  }
  return t;
}

}  // namespace occloop::python
