#include "python/planner/python_planner.hpp"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "core/config/yaml_config.hpp"
#include "planning/planners/planner.hpp"

namespace occloop {

namespace {

namespace py = pybind11;
namespace fs = std::filesystem;

// Defaults: the example route follower.
struct PythonPlannerParams {
  std::string module = "python/examples/route_follower.py";
  std::string class_name = "RouteFollower";
  bool needs_route_centreline = false;
  template <class A>
  void visit(A& a) {
    a("module", module);
    a("class", class_name);
    a("needs_route_centreline", needs_route_centreline);
  }
};

// The interpreter: the running one inside the Python module, else one started now (Debian's
// libpython) whose GIL is then released for the process's life, so that any thread can plan.
void ensureInterpreter() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Py_IsInitialized()) return;
    py::initialize_interpreter(/*init_signal_handlers=*/false);
    new py::gil_scoped_release();  // never destroyed: the interpreter outlives every planner
  });
}

// A YAML value as a Python value: mappings, sequences, null, and scalars as bool, int, float or str
// (a quoted scalar stays a str).
py::object pythonFromYaml(const YAML::Node& node) {
  if (!node || node.IsNull()) return py::none();
  if (node.IsMap()) {
    py::dict d;
    for (const auto& kv : node) d[py::str(kv.first.Scalar())] = pythonFromYaml(kv.second);
    return d;
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& v : node) l.append(pythonFromYaml(v));
    return l;
  }
  const std::string& s = node.Scalar();
  if (node.Tag() != "!") {
    if (s == "true" || s == "false") return py::bool_(s == "true");
    long long i = 0;
    double d = 0.0;
    if (YAML::convert<long long>::decode(node, i)) return py::int_(i);
    if (YAML::convert<double>::decode(node, d)) return py::float_(d);
  }
  return py::str(s);
}

// A module found by name came from an entry of sys.path that a child process (fork + exec of the
// binary: regress, sweep) would not have where the parent added it at run time: that entry goes to
// the front of this process's PYTHONPATH, which the children inherit.
void exportSysPathEntryOf(const py::module_& module) {
  if (!py::hasattr(module, "__file__") || module.attr("__file__").is_none()) return;
  const fs::path file = fs::absolute(module.attr("__file__").cast<std::string>());
  for (const auto& entry : py::module_::import("sys").attr("path")) {
    const std::string dir = py::str(entry).cast<std::string>();
    if (dir.empty() || file.string().rfind(fs::absolute(dir).string() + "/", 0) != 0) continue;
    const char* old = std::getenv("PYTHONPATH");
    const std::string now = old ? old : "";
    const std::string absolute = fs::absolute(dir).string();
    if ((":" + now + ":").find(":" + absolute + ":") == std::string::npos) {
      setenv("PYTHONPATH", (now.empty() ? absolute : absolute + ":" + now).c_str(), 1);
    }
    return;
  }
}

// The class named by the params: `module` a .py file (beside the planner file, else as given) or a
// module name on sys.path.
py::object plannerClass(const PythonPlannerParams& p, const std::string& source) {
  py::object module;
  if (fs::path(p.module).extension() == ".py") {
    fs::path file = fs::path(source).parent_path() / p.module;
    if (fs::path(p.module).is_absolute() || !fs::exists(file)) file = p.module;
    if (!fs::is_regular_file(file)) throw ConfigError(source + ": params.module '" + p.module + "': no such file");
    const py::module_ util = py::module_::import("importlib.util");
    const py::object spec = util.attr("spec_from_file_location")(file.stem().string(), fs::absolute(file).string());
    module = util.attr("module_from_spec")(spec);
    spec.attr("loader").attr("exec_module")(module);
  } else {
    module = py::module_::import(p.module.c_str());
    exportSysPathEntryOf(module);
  }
  if (!py::hasattr(module, p.class_name.c_str())) {
    throw ConfigError(source + ": params.class '" + p.class_name + "': module '" + p.module + "' has no such class");
  }
  return module.attr(p.class_name.c_str());
}
template <class T>
py::array_t<T> copyArray(const T* data, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(data, data + a.size(), a.mutable_data());
  return a;
}

py::array_t<double> pointRows(const std::vector<Eigen::Vector2d>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) w(k, 0) = points[k].x(), w(k, 1) = points[k].y();
  return a;
}

py::array_t<double> pointRows(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) w(k, 0) = points[k].x(), w(k, 1) = points[k].y(), w(k, 2) = points[k].z();
  return a;
}

// BEV layers indexed [step, x cell, y cell] / [x cell, y cell] (the storage is y-major).
py::object bevNamespace(const py::object& ns, const BevLayers& bev) {
  const py::ssize_t nx = bev.grid.nx, ny = bev.grid.ny;
  const py::object obstacle = copyArray(bev.obstacle.data(), {bev.steps, ny, nx}).attr("transpose")(0, 2, 1);
  return ns(py::arg("obstacle") = obstacle,
            py::arg("drivable") = copyArray(bev.drivable.data(), {ny, nx}).attr("T"),
            py::arg("lane_divider") = copyArray(bev.lane_divider.data(), {ny, nx}).attr("T"),
            py::arg("grid") = py::dict(py::arg("min_x") = bev.grid.min_x, py::arg("min_y") = bev.grid.min_y,
                                       py::arg("resolution") = bev.grid.resolution, py::arg("nx") = bev.grid.nx,
                                       py::arg("ny") = bev.grid.ny),
            py::arg("dt") = bev.dt);
}

py::dict boxColumns(const std::vector<Box3D>& boxes) {
  py::array_t<double> center({static_cast<py::ssize_t>(boxes.size()), py::ssize_t{3}}), size(center.request().shape),
      velocity(center.request().shape), yaw(static_cast<py::ssize_t>(boxes.size()));
  auto c = center.mutable_unchecked<2>(), s = size.mutable_unchecked<2>(), v = velocity.mutable_unchecked<2>();
  auto y = yaw.mutable_unchecked<1>();
  py::list category;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    for (int i = 0; i < 3; ++i) c(k, i) = boxes[k].center[i], s(k, i) = boxes[k].size[i], v(k, i) = boxes[k].velocity[i];
    y(k) = boxes[k].yaw();
    category.append(boxes[k].category);
  }
  return py::dict(py::arg("center") = center, py::arg("size") = size, py::arg("yaw") = yaw,
                  py::arg("velocity") = velocity, py::arg("category") = category);
}

py::object planningInputNamespace(const PlanningInput& in, const Horizon& horizon) {
  const py::object ns = py::module_::import("types").attr("SimpleNamespace");
  const EgoState& e = in.ego;
  return ns(py::arg("ego") = ns(py::arg("speed") = e.speed, py::arg("acceleration") = e.acceleration,
                                py::arg("yaw_rate") = e.yaw_rate, py::arg("steering_angle") = e.steering_angle),
            py::arg("command") = std::string(toString(in.command)),
            py::arg("target") = in.target ? py::object(py::make_tuple(in.target->x(), in.target->y())) : py::none(),
            py::arg("horizon") = ns(py::arg("steps") = horizon.steps, py::arg("dt") = horizon.dt),
            py::arg("bev") = bevNamespace(ns, in.bev), py::arg("boxes") = boxColumns(in.boxes),
            py::arg("route_centreline") = pointRows(in.route_centreline),
            py::arg("previous_plan") = pointRows(in.previous_plan), py::arg("expert_future") = pointRows(in.expert_future));
}

// The planner's returned poses as a trajectory of the horizon: (N, 3) x, y, yaw or (N, 5) t, x, y,
// yaw, v with N = horizon.steps and finite values.
Trajectory trajectoryFromPython(const py::handle& result, const Horizon& horizon, const std::string& who) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
  if (!a || a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 5) || a.shape(0) != horizon.steps) {
    throw std::invalid_argument(who + ": plan() must return an (" + std::to_string(horizon.steps) +
                                ", 3) array of x, y, yaw or (" + std::to_string(horizon.steps) + ", 5) of t, x, y, yaw, v");
  }
  const auto r = a.unchecked<2>();
  Trajectory t;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  for (py::ssize_t k = 0; k < r.shape(0); ++k) {
    TrajectoryPoint p;
    const bool full = r.shape(1) == 5;
    p.t = full ? r(k, 0) : (k + 1) * horizon.dt;
    p.x = r(k, full ? 1 : 0), p.y = r(k, full ? 2 : 1), p.yaw = r(k, full ? 3 : 2);
    p.v = full ? r(k, 4) : (Eigen::Vector2d(p.x, p.y) - last).norm() / horizon.dt;
    last = {p.x, p.y};
    if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw) || !std::isfinite(p.v)) {
      throw std::invalid_argument(who + ": plan() returned a non-finite pose at step " + std::to_string(k + 1));
    }
    t.points.push_back(p);
  }
  return t;
}

class PythonPlanner final : public Planner {
 public:
  PythonPlanner(const PythonPlannerParams& params, const YAML::Node& options, const std::string& source)
      : params_(params), who_("python planner " + params.class_name + " (" + source + ")") {
    ensureInterpreter();
    py::gil_scoped_acquire gil;
    try {
      const py::object cls = plannerClass(params, source);
      const py::dict kwargs = options && options.IsMap() ? pythonFromYaml(options).cast<py::dict>() : py::dict();
      instance_ = new py::object(cls(**kwargs));
    } catch (py::error_already_set& e) {
      throw ConfigError(who_ + ": " + e.what());
    }
  }
  ~PythonPlanner() override {
    py::gil_scoped_acquire gil;
    delete instance_;
  }
  std::string name() const override { return "python"; }
  bool needsRouteCentreline() const override { return params_.needs_route_centreline; }
  void checkHorizon(const Horizon& horizon) const override { horizon_ = horizon; }

  Plan plan(const PlanningInput& input) const override {
    input.validate();
    if (params_.needs_route_centreline && input.route_centreline.empty()) {
      throw std::invalid_argument(who_ + ": needs the route centreline, and the input has none");
    }
    py::gil_scoped_acquire gil;
    Plan plan;
    try {
      plan.trajectory = trajectoryFromPython(instance_->attr("plan")(planningInputNamespace(input, horizon_)), horizon_, who_);
    } catch (py::error_already_set& e) {
      throw std::runtime_error(who_ + ": " + e.what());
    }
    plan.selected = plan.trajectory;
    return plan;
  }

 private:
  PythonPlannerParams params_;
  std::string who_;
  py::object* instance_ = nullptr;  // deleted with the GIL held
  mutable Horizon horizon_;         // the stack's (checkHorizon); ST-P3's 6 x 0.5 s by default
};

}  // namespace

void registerPythonPlanner() {
  plannerRegistry().add("python", [](const YAML::Node& params, const std::string& source) -> std::unique_ptr<Planner> {
    YAML::Node rest = params ? YAML::Clone(params) : YAML::Node(YAML::NodeType::Map);
    const YAML::Node options = rest.IsMap() ? YAML::Clone(rest["options"]) : YAML::Node();
    if (rest.IsMap()) rest.remove("options");
    if (options && !options.IsNull() && !options.IsMap()) {
      throw ConfigError(yaml_detail::where(source, options) + "key 'params.options': expected a mapping (the class's keyword arguments)");
    }
    PythonPlannerParams p;
    readYaml(rest, source, p, "params");
    return std::make_unique<PythonPlanner>(p, options, source);
  });
}

}  // namespace occloop
