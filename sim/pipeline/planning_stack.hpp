#pragma once
// A pipeline config, built: perception source (noise applied) -> rasterizer -> planner. Both loops
// plan through it, so a row means the same in the open loop (log replay) and the closed loop.
//
//   PlanningStack stack(row.pipeline);
//   if (!stack.available()) report(stack.missing());     // e.g. a predictions file not there
//   const PlanningStack::Step step = stack.run(observation, expert_endpoint);

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "perception/sources/perception_source.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/planners/planner.hpp"
#include "planning/raster/rasterizer.hpp"
#include "sim/pipeline/pipeline_config.hpp"

namespace occloop {

// The planner's input from what the loop observes (ego state, route and command) and a scene
// estimate of it: the estimate rasterized on the ST-P3 grid, its boxes (for exact box checks), and
// the target when one is given.
PlanningInput planningInput(const Observation& observation, const SceneEstimate& estimate, const Rasterizer& rasterizer,
                            const std::optional<Eigen::Vector2d>& target = std::nullopt);

// What the loop running a stack gives its planner beyond the scene.
struct LoopProvides {
  bool route_centreline = true;  // the closed loop has the route; log replay does not
  bool expert_future = false;    // loops on logs have the logged future (Route::expert_future)
};

class PlanningStack {
 public:
  // Throws ConfigError for a malformed planner file (the user's error, named by file and line).
  // A part that is known but cannot be built here (a predictions file that is absent, a refiner
  // whose checkpoint has not been trained, a planner that needs what the loop does not provide)
  // leaves the stack unavailable, with the reason.
  // The rasterizer's BEV stack covers `horizon`; a planner whose file plans other poses is a
  // ConfigError naming the file, its keys and `horizon_source` (where the horizon was set).
  explicit PlanningStack(const PipelineConfig& config, const LoopProvides& loop = {}, const Horizon& horizon = {},
                         const std::string& horizon_source = "the default horizon");

  const PipelineConfig& config() const { return config_; }
  const Horizon& horizon() const { return horizon_; }
  bool available() const { return missing_.empty(); }
  const std::string& missing() const { return missing_; }  // why not available; empty when it is
  // Whether the source reads the observation's ground-truth occupancy (false when unavailable).
  bool readsOccupancy() const { return available() && source_->readsOccupancy(); }
  // The cameras the source reads (none when unavailable or when it reads none).
  std::optional<CameraRequest> readsCameras() const { return available() ? source_->readsCameras() : std::nullopt; }

  struct Step {
    SceneEstimate estimate;
    PlanningInput input;
    Plan plan;
  };
  // estimate -> rasterize -> plan. `expert_endpoint` is the target of a `gt_endpoint` pipeline
  // (ignored otherwise). Throws std::invalid_argument when the stack is unavailable, when the
  // observation lacks what the source reads, or when a gt_endpoint pipeline gets no end point.
  Step run(const Observation& observation, const std::optional<Eigen::Vector2d>& expert_endpoint = std::nullopt) const;
  // The same for an observation the caller is done with: the source may move its ground-truth
  // occupancy into the estimate instead of copying it (the closed loop, every step).
  Step run(Observation&& observation, const std::optional<Eigen::Vector2d>& expert_endpoint = std::nullopt) const;
  // The parts of run(), for loops that keep the estimate or re-plan on a given input.
  SceneEstimate estimate(const Observation& observation) const;
  PlanningInput input(const Observation& observation, const SceneEstimate& estimate,
                      const std::optional<Eigen::Vector2d>& expert_endpoint = std::nullopt) const;
  Plan plan(const PlanningInput& input) const;
  // The planner (for commands that inspect it, e.g. cost-weight learning). Throws
  // std::invalid_argument when the stack is unavailable.
  const Planner& planner() const;

 private:
  void require() const;

  PipelineConfig config_;
  Horizon horizon_;
  std::unique_ptr<PerceptionSource> source_;
  std::unique_ptr<Rasterizer> rasterizer_;
  std::unique_ptr<Planner> planner_;
  std::string missing_;
};

// The camera channels any of `stacks` reads, in first-asked order (what the samples load).
std::vector<std::string> cameraChannels(const std::vector<const PlanningStack*>& stacks);

}  // namespace occloop
