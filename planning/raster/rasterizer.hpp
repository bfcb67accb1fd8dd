#pragma once
// Scene representations -> the planner's BEV stack, by name:
//   boxes         oriented boxes filled per class (cell centres inside the footprint), moved with
//                 their velocities (constant velocity) for t = 0, dt, ...
//   occupancy     a semantic volume squeezed along height: a cell is an obstacle when any voxel of
//                 the class subset in the height band [z_min, z_max] (ego frame) is occupied;
//                 foreground voxels move by their flow, background stays; ground classes give
//                 the drivable layer
//   segmentation  BEV segmentation maps used as given
// The rasterizers do not know whether their input is ground truth or a prediction.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/config/horizon.hpp"
#include "core/config/domain.hpp"
#include "core/registry/registry.hpp"
#include "perception/scene/scene_estimate.hpp"
#include "planning/core/planning_input.hpp"

namespace occloop {

// The class subsets a rasterizer may be asked for (see RasterizerParams::classes).
std::vector<std::string> rasterizerClassSubsets();

struct RasterizerParams {
  int steps = Horizon::kStp3Steps + 1;  // layers t = 0 .. the horizon (PlanningStack sets both from it)
  double dt = Horizon::kStp3Dt;
  // boxes: "vehicle_pedestrian" (ST-P3), "vehicle" (UniAD) or "all"; occupancy:
  // "vehicle_pedestrian" (the paper's main row) or "full" (foreground + manmade + vegetation).
  std::string classes = "vehicle_pedestrian";
  double z_min = kBevObstacleZMin;  // occupancy height band above the road, ego frame (m)
  double z_max = kBevObstacleZMax;
  template <class A>
  void visit(A& a) {
    a("steps", steps, Domain::closed(1, 100));
    a("dt", dt, Domain::openClosed(0, 10));
    a.oneOf("classes", classes, rasterizerClassSubsets());
    a("z_min", z_min, Domain::closed(-10, 10));
    a("z_max", z_max, Domain::closed(-10, 10));
  }
};

class Rasterizer {
 public:
  virtual ~Rasterizer() = default;
  virtual std::string name() const = 0;
  // The part of the estimate it reads (none said: a plugin's own business).
  virtual std::optional<EstimatePart> reads() const { return std::nullopt; }
  // Throws std::invalid_argument when the scene lacks the representation this rasterizer reads.
  virtual BevLayers rasterize(const SceneEstimate& scene, const BevGridSpec& grid) const = 0;
};

using RasterizerFactory = std::function<std::unique_ptr<Rasterizer>(const RasterizerParams&)>;
Registry<RasterizerFactory>& rasterizerRegistry();
void registerBuiltinRasterizers();
std::unique_ptr<Rasterizer> makeRasterizer(const std::string& name, const RasterizerParams& params = {});
std::vector<std::string> rasterizerNames();  // built-ins included

// Whether a nuScenes category counts as an obstacle for a box class subset.
bool boxClassSelected(const std::string& category, const std::string& subset);
// Whether an OpenOcc label counts as an obstacle for an occupancy class subset.
bool occupancyClassSelected(std::uint8_t openocc_label, const std::string& subset);

}  // namespace occloop
