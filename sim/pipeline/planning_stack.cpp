#include "sim/pipeline/planning_stack.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "core/config/yaml_config.hpp"
#include "planning/planners/planner_config.hpp"

namespace occloop {

namespace {

// A virtual wall of the observed map (a red light's stop line) is an obstacle at every time step,
// whatever the representation: planners that know nothing of lights stop at it.
void addStopWall(const Observation& o, BevLayers& bev) {
  if (!o.map || o.map->stop_wall.empty()) return;
  const auto& wall = o.map->stop_wall;
  if (static_cast<std::int64_t>(wall.size()) != bev.cells()) {
    throw std::invalid_argument("observation: the stop-wall layer is on another BEV grid than the planner's");
  }
  for (int k = 0; k < bev.steps; ++k) {
    float* layer = bev.obstacleLayer(k);
    for (std::int64_t c = 0; c < bev.cells(); ++c) layer[c] = std::max(layer[c], wall[c]);
  }
}

}  // namespace

PlanningInput planningInput(const Observation& observation, const SceneEstimate& estimate, const Rasterizer& rasterizer,
                            const std::optional<Eigen::Vector2d>& target) {
  PlanningInput input;
  input.ego = observation.ego;
  input.command = observation.route.command;
  input.route_centreline = observation.route.centreline;
  input.previous_plan = observation.route.previous_plan;
  input.expert_future = observation.route.expert_future;
  input.target = target;
  input.bev = rasterizer.rasterize(estimate, BevGridSpec::stp3());
  input.boxes = estimate.boxes;
  addStopWall(observation, input.bev);
  return input;
}

PlanningStack::PlanningStack(const PipelineConfig& config, const LoopProvides& loop, const Horizon& horizon,
                             const std::string& horizon_source)
    : config_(config), horizon_(horizon) {
  try {
    planner_ = makePlanner(loadPlannerConfig(config_.planner));
    try {
      planner_->checkHorizon(horizon);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(fmt::format("{}: {}; the horizon is set by {}", config_.planner, e.what(), horizon_source));
    }
    if (planner_->needsRouteCentreline() && !loop.route_centreline) {
      missing_ = "planner '" + planner_->name() + "' follows the route centreline, which log replay does not provide";
    }
    if (planner_->needsExpertFuture() && !loop.expert_future) {
      missing_ = "planner '" + planner_->name() + "' drives the logged future, which only loops on logs provide";
    }
  } catch (const ConfigError&) {
    throw;  // a malformed planner file is the user's error: stop and name it
  } catch (const std::exception& e) {
    missing_ = std::string("planner: ") + e.what();  // e.g. a refiner whose checkpoint has not been trained yet
  }
  RasterizerParams rp;
  rp.steps = horizon.steps + 1;  // t = 0 .. the horizon
  rp.dt = horizon.dt;
  rp.classes = config_.classes;
  rasterizer_ = makeRasterizer(config_.rasterizer, rp);
  try {
    source_ = makePerceptionSource(config_.source, config_.source_options);
    if (config_.noise.active()) source_ = makeNoisySource(std::move(source_), config_.noise);
  } catch (const std::invalid_argument& e) {  // e.g. a predictions file that is not there (yet)
    source_.reset();
    if (missing_.empty()) missing_ = e.what();
  }
  const auto part = rasterizer_->reads();
  if (source_ && part && !source_->estimates().has(*part) && missing_.empty()) {
    missing_ = "source '" + source_->name() + "'" +
               (config_.source_options.path.empty() ? "" : " (" + config_.source_options.path + ")") + " estimates no " +
               estimatePartName(*part) + ", which the '" + rasterizer_->name() + "' rasterizer reads";
  }
}

void PlanningStack::require() const {
  if (!available()) throw std::invalid_argument("planning stack is not available: " + missing_);
}

SceneEstimate PlanningStack::estimate(const Observation& observation) const {
  require();
  return source_->estimate(observation);
}

PlanningInput PlanningStack::input(const Observation& observation, const SceneEstimate& estimate,
                                   const std::optional<Eigen::Vector2d>& expert_endpoint) const {
  std::optional<Eigen::Vector2d> target;
  if (config_.targetsExpertEndpoint()) {
    if (!expert_endpoint) throw std::invalid_argument("pipeline with target gt_endpoint: the loop gives no expert end point");
    target = expert_endpoint;
  }
  return planningInput(observation, estimate, *rasterizer_, target);
}

const Planner& PlanningStack::planner() const {
  require();
  return *planner_;
}

Plan PlanningStack::plan(const PlanningInput& input) const {
  require();
  return planner_->plan(input);
}

PlanningStack::Step PlanningStack::run(const Observation& observation,
                                       const std::optional<Eigen::Vector2d>& expert_endpoint) const {
  Step step;
  step.estimate = estimate(observation);
  step.input = input(observation, step.estimate, expert_endpoint);
  step.plan = plan(step.input);
  return step;
}

PlanningStack::Step PlanningStack::run(Observation&& observation,
                                       const std::optional<Eigen::Vector2d>& expert_endpoint) const {
  require();
  Step step;
  step.estimate = source_->estimateTaking(observation);
  step.input = input(observation, step.estimate, expert_endpoint);
  step.plan = plan(step.input);
  return step;
}

std::vector<std::string> cameraChannels(const std::vector<const PlanningStack*>& stacks) {
  std::vector<std::string> channels;
  for (const PlanningStack* stack : stacks) {
    if (const auto request = stack->readsCameras()) {
      for (const auto& c : request->channels) {
        if (std::find(channels.begin(), channels.end(), c) == channels.end()) channels.push_back(c);
      }
    }
  }
  return channels;
}

}  // namespace occloop
