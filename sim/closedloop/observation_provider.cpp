#include "sim/closedloop/observation_provider.hpp"

#include "sim/closedloop/stage_clock.hpp"

namespace occloop {

WorldObservations::WorldObservations(const World& world, const nuscenes::MapExpansion& map,
                                     const WorldObservationParams& params)
    : world_(world), map_(map), params_(params.observe) {
  if (params.visibility) visibility_.emplace(world, SensorRig::load(params.visibility->sensor_rig), *params.visibility);
  if (params.cameras) cameras_.emplace(world, SensorRig::load(params.camera_rig), *params.cameras);
}

Observation WorldObservations::observe(const EgoObservation& ego, const std::vector<ActorShape>& shapes,
                                       std::map<std::string, double>& stage_ms) {
  Observation obs = timedStage(stage_ms, "observe", [&] { return occloop::observe(world_, map_, shapes, ego, params_, std::move(spare_)); });
  if (visibility_) unseen_ = timedStage(stage_ms, "visibility", [&] { return visibility_->apply(obs, shapes); });
  if (cameras_) timedStage(stage_ms, "cameras", [&] { cameras_->render(obs, shapes); });
  return obs;
}

}  // namespace occloop
