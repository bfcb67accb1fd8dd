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
#include "python/common/arrays.hpp"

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
// Points (Eigen vectors of 2 or 3) as an (N, 2) or (N, 3) array.
template <class V>
py::array_t<double> pointRows(const std::vector<V>& points) {
  constexpr int dims = V::RowsAtCompileTime;
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{dims}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int i = 0; i < dims; ++i) w(k, i) = points[k][i];
  }
  return a;
}

py::object planningInputNamespace(const PlanningInput& in, const Horizon& horizon) {
  const py::object ns = py::module_::import("types").attr("SimpleNamespace");
  const EgoState& e = in.ego;
  return ns(py::arg("ego") = ns(py::arg("speed") = e.speed, py::arg("acceleration") = e.acceleration,
                                py::arg("yaw_rate") = e.yaw_rate, py::arg("steering_angle") = e.steering_angle),
            py::arg("command") = std::string(toString(in.command)),
            py::arg("target") = in.target ? py::object(py::make_tuple(in.target->x(), in.target->y())) : py::none(),
            py::arg("horizon") = ns(py::arg("steps") = horizon.steps, py::arg("dt") = horizon.dt),
            py::arg("bev") = ns(**python::bevArrays(in.bev)), py::arg("boxes") = python::boxColumns(in.boxes),
            py::arg("route_centreline") = pointRows(in.route_centreline),
            py::arg("previous_plan") = pointRows(in.previous_plan), py::arg("expert_future") = pointRows(in.expert_future));
}

// The poses plan() returned: the horizon's steps, finite (python/common/arrays.hpp).
Trajectory horizonTrajectory(const py::handle& result, const Horizon& horizon, const std::string& who) {
  Trajectory t = python::trajectoryFromArray(result, horizon.dt, who + ": plan()");
  if (static_cast<int>(t.size()) != horizon.steps) {
    throw std::invalid_argument(who + ": plan() must return an (" + std::to_string(horizon.steps) +
                                ", 3) array of x, y, yaw or (" + std::to_string(horizon.steps) + ", 5) of t, x, y, yaw, v");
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
      plan.trajectory = horizonTrajectory(instance_->attr("plan")(planningInputNamespace(input, horizon_)), horizon_, who_);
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
