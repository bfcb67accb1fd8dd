#pragma once
// Observation providers: what the planner's source reads at a replan, from what the ego sensed
// (its pose and state, the road users around it, the route, the lights' walls). The closed loop
// in SUMO observes the simulated world (`WorldObservations`: sim/world/observe, the same
// observation the synthetic logs are made of, with the rig's visibility filter and rendered
// cameras where the row reads them).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/sensors/observation_cameras.hpp"
#include "sim/sensors/visibility_filter.hpp"
#include "sim/world/observe.hpp"

namespace occloop {

class ObservationProvider {
 public:
  virtual ~ObservationProvider() = default;
  // The observation at `ego` with the road users `shapes` (the world frame, at the sensed time);
  // its stages' wall times added to `stage_ms`.
  virtual Observation observe(const EgoObservation& ego, const std::vector<ActorShape>& shapes,
                              std::map<std::string, double>& stage_ms) = 0;
  // What the last observation left out as unseen (none where the provider filters nothing).
  virtual std::optional<VisibilityStats> unseen() const { return std::nullopt; }
  // An observation's occupancy its user is done with: the next observation's buffers.
  virtual void recycle(OccupancyVolume&& /*volume*/) {}
};

// What a world observation includes (the row decides what it reads).
struct WorldObservationParams {
  ObserveParams observe;
  std::optional<VisibilityParams> visibility;  // the rig's visibility filter, where any is on
  std::optional<CameraRequest> cameras;        // the row's source reads these cameras
  std::string camera_rig;                      // the rig they are rendered from
};

class WorldObservations : public ObservationProvider {
 public:
  // Keeps references to `world` and `map`. Its stages: observe, visibility, cameras. Throws
  // std::invalid_argument when a rig cannot give the requested cameras.
  WorldObservations(const World& world, const nuscenes::MapExpansion& map, const WorldObservationParams& params);
  Observation observe(const EgoObservation& ego, const std::vector<ActorShape>& shapes,
                      std::map<std::string, double>& stage_ms) override;
  std::optional<VisibilityStats> unseen() const override { return unseen_; }
  void recycle(OccupancyVolume&& volume) override { spare_ = std::move(volume); }

 private:
  const World& world_;
  const nuscenes::MapExpansion& map_;
  ObserveParams params_;
  std::optional<VisibilityFilter> visibility_;
  std::optional<ObservationCameras> cameras_;
  std::optional<VisibilityStats> unseen_;
  OccupancyVolume spare_;
};

}  // namespace occloop
