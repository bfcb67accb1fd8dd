#pragma once
// Open-loop planning samples from any nuScenes-layout dataroot (real nuScenes or synthetic logs):
// key frames with `past` earlier and `future` later key frames in the same scene (the ST-P3
// filter), the ego state from the ego poses, the GT future trajectory in the ego frame of the
// current key frame, the GT command by the ST-P3 rule, the observation perception sources read,
// and the GT obstacle boxes of every future step for the metrics.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/config/horizon.hpp"
#include "core/formats/nuscenes/can_bus.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/formats/occupancy_io.hpp"
#include "perception/sources/perception_source.hpp"
#include "planning/core/trajectory.hpp"

namespace occloop {

struct SampleBuilderParams {
  int past = 3;
  int future = 6;
  std::vector<std::string> scenes;  // empty: all scenes
  // Where the GT occupancy is: an OpenOcc v1 index JSON (relative to the dataroot unless it exists
  // as given); empty: none.
  std::string occupancy_index;
  // Rasterize the map expansion (maps/expansion/<location>.json, where present) into each
  // observation, so that every representation's planner sees the same drivable area and dividers.
  bool map = true;
  // Take speed, acceleration and yaw rate from the CAN bus pose messages and the steering angle
  // from steeranglefeedback (can_bus/<scene>_*.json), where a message lies within 0.1 s of the key
  // frame; otherwise (and for scenes without CAN data) from the key-frame ego poses.
  bool can_bus = true;
  // "logged": each observation carries the route its scene's ego drove (sim/openloop/logged_route.hpp,
  // in the ego frame), so that the planners that follow a route (PDM-like, the lane-keeping
  // variant) plan on logs as in the closed loop on logs; the route holds the logged path beyond
  // the horizon, a route the planner is given, not one it finds. "none": no route.
  std::string route = "none";
  template <class A>
  void visit(A& a) {
    a("map", map);
    a("can_bus", can_bus);
    a.oneOf("route", route, {"none", "logged"});
    a("past", past, Domain::closed(0, 100));
    a("future", future, Domain::closed(1, 100));
    a("scenes", scenes);
    a("occupancy_index", occupancy_index);
  }
};

// The horizon of planning on logs: the future key frames the expert's trajectory has, 0.5 s apart
// (nuScenes' 2 Hz key frames): what every stack planning on the samples must plan.
inline Horizon logHorizon(const SampleBuilderParams& p) { return Horizon{p.future, Horizon::kStp3Dt}; }

// A log sample: the observation (with the ego state and the GT command the loop observes), and
// what only the log knows: the expert's future and the future boxes the metrics score against.
struct OpenLoopSample {
  Observation observation;
  bool ego_from_can_bus = false;  // the ego state's speed / acceleration / yaw rate came from CAN
  Trajectory gt_future;  // ego frame, t = 0.5 .. future * 0.5
  // GT boxes at each future key frame, in the ego frame of the current one.
  std::vector<std::vector<Box3D>> future_boxes;
};

// The expert's end point (the last GT future pose, ego frame): the target of a gt_endpoint pipeline.
Eigen::Vector2d expertEndpoint(const OpenLoopSample& sample);

// How a list of samples is cut to max_samples (> 0): its first samples, or samples spread evenly.
enum class SampleCut { First, Spread };
std::vector<nuscenes::Token> cutTokens(std::vector<nuscenes::Token> tokens, int max_samples, SampleCut cut);

// The scene names of a named split in <dataroot>/splits.yaml ("all": empty, i.e. every scene).
// A missing split is a ConfigError naming the file.
std::vector<std::string> splitScenes(const std::filesystem::path& dataroot, const std::string& split);

class SampleBuilder {
 public:
  SampleBuilder(const nuscenes::Dataset& dataset, SampleBuilderParams params);
  // Sample tokens that pass the filter, in scene and time order.
  const std::vector<nuscenes::Token>& tokens() const { return tokens_; }
  // Builds one sample (loads its occupancy when an index is configured, and the key frame's images
  // of the camera channels set by loadCameras).
  OpenLoopSample build(const nuscenes::Token& sample_token) const;
  // Which cameras build() puts into the observation (a camera source's CameraRequest; none by
  // default). A channel the sample has no image of is left out (the source names it); an image
  // file that is missing or corrupt is an error naming it.
  void loadCameras(std::vector<std::string> channels) { camera_channels_ = std::move(channels); }

 private:
  bool egoFromCanBus(const std::string& scene, std::int64_t t_us, EgoState& ego) const;
  void addMapAndOccupancy(Observation& o) const;
  void addCameras(const nuscenes::Sample& s, Observation& o) const;

  const nuscenes::Dataset& ds_;
  SampleBuilderParams params_;
  std::vector<nuscenes::Token> tokens_;
  std::vector<std::string> camera_channels_;
  std::optional<OpenOccIndex> occ_index_;
  std::filesystem::path occ_index_file_;
  std::map<std::string, std::size_t> occ_by_token_;
  std::map<std::string, nuscenes::MapExpansion> maps_;  // by location
  std::map<std::string, std::string> location_of_scene_;
  std::map<std::string, std::vector<nuscenes::CanBusPose>> can_pose_;  // by scene name
  std::map<std::string, std::vector<nuscenes::CanBusSteer>> can_steer_;
  std::map<std::string, std::vector<Eigen::Vector2d>> route_of_scene_;  // global; route: logged
};

}  // namespace occloop
