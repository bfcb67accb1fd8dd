// occloop.Samples (open-loop samples of a dataroot), occloop.Sample, occloop.PlanningStack (a row's
// source -> rasterizer -> planner) and occloop.score (the open-loop metrics of one plan).

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "python/common/arrays.hpp"
#include "python/src/bindings.hpp"
#include "python/src/convert.hpp"
#include "sim/openloop/metric_ground_truth.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/pipeline/planning_stack.hpp"

namespace occloop::python {

namespace {

using SamplePtr = std::shared_ptr<OpenLoopSample>;

// The samples of a dataroot, keeping its dataset alive.
struct Samples {
  std::shared_ptr<nuscenes::Dataset> dataset;
  SampleBuilderParams params;
  std::unique_ptr<SampleBuilder> builder;
};

py::dict planDict(Plan&& plan) {
  py::dict d;
  d["trajectory"] = trajectoryArray(plan.trajectory);
  d["selected"] = trajectoryArray(plan.selected);
  d["chosen"] = plan.chosen;
  const auto allowed = static_cast<py::ssize_t>(plan.allowed.size());
  d["allowed"] = arrayOwning(std::move(plan.allowed), {allowed});
  py::dict costs;
  for (std::size_t k = 0; k < plan.costs.terms.size(); ++k) {
    const auto n = static_cast<py::ssize_t>(plan.costs.values[k].size());
    costs[py::str(plan.costs.terms[k])] = arrayOwning(std::move(plan.costs.values[k]), {n});
  }
  d["costs"] = costs;
  const auto n = static_cast<py::ssize_t>(plan.costs.total.size());
  d["total"] = arrayOwning(std::move(plan.costs.total), {n});  // NaN: not scored (pruned or not allowed)
  d["scored"] = plan.costs.scored;
  d["timings_ms"] = plan.timings_ms;
  return d;
}

void bindSample(py::module_& m) {
  py::class_<OpenLoopSample, SamplePtr>(m, "Sample", "One open-loop sample: the observation and what only the log knows.")
      .def_property_readonly("token", [](const OpenLoopSample& s) { return s.observation.sample_token; })
      .def_property_readonly("scene", [](const OpenLoopSample& s) { return s.observation.scene; })
      .def_property_readonly("timestamp_us", [](const OpenLoopSample& s) { return s.observation.timestamp_us; })
      .def_property_readonly("command", [](const OpenLoopSample& s) { return std::string(toString(s.observation.route.command)); })
      .def_property_readonly("ego", [](const OpenLoopSample& s) {
        const EgoState& e = s.observation.ego;
        return py::dict(py::arg("speed") = e.speed, py::arg("acceleration") = e.acceleration, py::arg("yaw_rate") = e.yaw_rate,
                        py::arg("steering_angle") = e.steering_angle);
      })
      .def_property_readonly("gt_future", [](const OpenLoopSample& s) { return trajectoryArray(s.gt_future); },
                             "The expert's future in the ego frame: (N, 5) t, x, y, yaw, v.")
      .def_property_readonly("boxes", [](const OpenLoopSample& s) { return boxColumns(s.observation.gt_boxes); },
                             "The GT boxes in the ego frame (the columns of Dataset.boxes).")
      .def_property_readonly("occupancy", [](const OpenLoopSample& s) -> py::object {
        if (!s.observation.gt_occupancy) return py::none();
        return py::cast(std::make_shared<OccupancyVolume>(*s.observation.gt_occupancy));
      }, "A copy of the exact occupancy (a Volume), or None where the set has none.");
}

void bindSamples(py::module_& m) {
  py::class_<Samples, std::shared_ptr<Samples>>(m, "Samples", "The open-loop samples of a dataroot (ST-P3's filter).")
      .def(py::init([](std::shared_ptr<nuscenes::Dataset> ds, const py::dict& params) {
             auto s = std::make_shared<Samples>();
             s->dataset = std::move(ds);
             s->params = configFromPython<SampleBuilderParams>(params, "Samples(params)");
             s->builder = std::make_unique<SampleBuilder>(*s->dataset, s->params);
             return s;
           }),
           py::arg("dataset"), py::arg("params") = py::dict(),
           "params: the `samples` keys of an open-loop config (past, future, scenes, occupancy_index, map, can_bus, route).")
      .def_property_readonly("tokens", [](const Samples& s) {
        std::vector<std::string> out;
        for (const auto& t : s.builder->tokens()) out.push_back(t.str());
        return out;
      })
      .def("__len__", [](const Samples& s) { return s.builder->tokens().size(); })
      .def("build", [](const Samples& s, const std::string& token) {
        return std::make_shared<OpenLoopSample>(s.builder->build(nuscenes::Token::fromString(token)));
      }, py::arg("token"), py::call_guard<py::gil_scoped_release>(), "One sample by its token.");
}

PlanningStack makeStack(const py::handle& pipeline, int steps, double dt, bool route) {
  const PipelineConfig config = configFromPython<PipelineConfig>(pipeline, "PlanningStack(pipeline)");
  return PlanningStack(config, LoopProvides{route, /*expert_future=*/true}, Horizon{steps, dt});
}

void bindStack(py::module_& m) {
  py::class_<PlanningStack>(m, "PlanningStack", "A row's pipeline built: perception source -> rasterizer -> planner.")
      .def(py::init(&makeStack), py::arg("pipeline"), py::arg("steps") = Horizon::kStp3Steps,
           py::arg("dt") = Horizon::kStp3Dt, py::arg("route") = false,
           "pipeline: a row's keys as a dict (source, rasterizer, classes, planner, ...) or a YAML file's path; "
           "steps, dt: the horizon; route: whether the loop gives the route's centreline.")
      .def_property_readonly("available", &PlanningStack::available)
      .def_property_readonly("missing", &PlanningStack::missing, "Why the stack cannot plan (empty when it can).")
      .def("rasterize", [](const PlanningStack& st, const OpenLoopSample& s) {
        PlanningInput in = st.input(s.observation, st.estimate(s.observation), expertEndpoint(s));
        return bevArrays(std::move(in.bev));
      }, py::arg("sample"), "The sample's BEV cost layers as this stack's planner sees them.")
      .def("plan", [](const PlanningStack& st, const OpenLoopSample& s) {
        PlanningStack::Step step;
        {
          py::gil_scoped_release release;
          step = st.run(s.observation, expertEndpoint(s));
        }
        return planDict(std::move(step.plan));
      }, py::arg("sample"), "Plans on a sample: trajectory, selected (the argmin), chosen, allowed (the candidates the command allows), costs per term, total.");
}

}  // namespace

void bindPlanning(py::module_& m) {
  bindSample(m);
  bindSamples(m);
  bindStack(m);
  m.def("score", [](const OpenLoopSample& s, const py::object& trajectory, const std::string& metric_classes) {
    MetricGroundTruth gt = metricGroundTruth(s, metric_classes);
    return pythonFromJson(scorePlan(gt, trajectoryFromArray(trajectory, Horizon::kStp3Dt, "score(trajectory)")));
  }, py::arg("sample"), py::arg("trajectory"), py::arg("metric_classes") = "vehicle_pedestrian",
        "The open-loop metrics of a trajectory ((N, 3) x, y, yaw or (N, 5) t, x, y, yaw, v; ego frame) on a sample, per step: l2, col_stp3, ... "
        "(the fields of an open-loop results line).");
}

}  // namespace occloop::python
