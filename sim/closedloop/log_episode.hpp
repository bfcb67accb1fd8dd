#pragma once
// nuPlan's non-reactive closed loop on a logged nuScenes-layout scene (real or synthetic): the ego
// starts at its logged pose and state, the planner replans from what the ego observes at its
// simulated pose, the controller and bicycle model move it, and every annotated agent follows the
// log whatever the ego does (log_replay). The route is the logged ego path, so progress is
// measured against the expert's as in nuPlan.
//
// What the simulated ego observes (LogObservations): the GT boxes of the logged agents at its
// simulated pose (interpolated between key frames, log_traffic.hpp), the map layers of the log's
// map expansion rasterized there, with its own state, the route ahead on the logged path and the
// logged future (for the log_future planner), and where the log has occupancy labels, the occupancy
// at the simulated pose (LogOccupancy: the latest key frame's labels moved rigidly, the agents
// re-placed). Sources that need sensor frames at the simulated pose (cameras) or predictions keyed
// by the log's sample tokens cannot run in this mode: logLoopProblem() says why.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config/horizon.hpp"
#include "core/formats/nuscenes/can_bus.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/formats/occupancy_io.hpp"
#include "planning/control/kinematic_bicycle.hpp"
#include "sim/closedloop/closed_loop_metrics.hpp"
#include "sim/closedloop/episode_setting.hpp"
#include "sim/closedloop/log_traffic.hpp"
#include "sim/closedloop/observation_provider.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/pipeline/planning_stack.hpp"

namespace occloop {

// What the loop on logs gives its planners: the logged route and the logged future.
inline constexpr LoopProvides kLoopOnLogs{/*route_centreline=*/true, /*expert_future=*/true};

// One episode of a logged scene: `duration_s` from `start_s` (seconds from its first key frame).
struct LogWindow {
  std::string name;  // the scene's, with @<start> for a window that does not start at its beginning
  double start_s = 0.0, duration_s = 0.0;
  std::string sample_token;  // a key-frame window's key frame (keyFrameWindows); empty otherwise
};

class LoggedScene {
 public:
  // The scene's ego poses (LIDAR_TOP's, key frames and sweeps), agents and map expansion (where
  // maps/expansion/<location>.json exists). Throws nuscenes::DatasetError naming the scene when it
  // has fewer than two key frames: there is no logged future to drive.
  LoggedScene(const nuscenes::Dataset& dataset, const nuscenes::Scene& scene);

  const std::string& name() const { return name_; }
  double duration() const { return poses_.back().t; }  // from the first to the last logged pose
  const LoggedTracks& tracks() const { return tracks_; }
  const nuscenes::MapExpansion* map() const { return map_ ? &*map_ : nullptr; }
  // The map's lanes the logged ego drove through (null without a map expansion).
  const RouteLanes* routeLanes() const { return route_lanes_ ? &*route_lanes_ : nullptr; }

  // The logged ego at time t (clamped to the log): its pose, and its state (speed along the path
  // between the neighbouring poses, acceleration as loggedStates has it).
  SE3 egoPoseAt(double t) const;
  BicycleState egoStateAt(double t) const;
  // The logged future from time t for `horizon`, as (t' s from t, x, y) in the frame
  // `global_from_ego` (past the log's end: its last pose).
  std::vector<Eigen::Vector3d> futureIn(double t, const SE3& global_from_ego, const Horizon& horizon) const;

  // The logged ego as the loop's step states, 0.1 s apart, from `seconds` before `t` to `t` (its
  // state at t last, at time 0; earlier ones at negative times; none before the log's start): the past
  // of a window starting at t (EPDMS's history comfort). Speed, acceleration and yaw rate from the
  // CAN bus pose message within 0.1 s where the scene has them (can_bus/<scene>_pose.json), else
  // from the poses by central differences over kPoseDifference_s (key frames 0.5 s apart make the
  // interpolated path's speed a staircase); the steering angle from the yaw rate.
  std::vector<StepState> loggedStates(double t, double seconds, double wheelbase) const;
  static constexpr double kPoseDifference_s = 0.5;
  // The logged ego positions (key frames and sweeps): what the ego drove.
  std::vector<Eigen::Vector2d> drivenPositions() const;

  // The windows of `length_s` (0: the whole scene) one after another.
  std::vector<LogWindow> windows(double length_s) const;
  // A window of `length_s` from every key frame that has that much log ahead (<scene>#<k>).
  std::vector<LogWindow> keyFrameWindows(double length_s) const;
  // A window's setting: the logged path as the route, no world (the drivable area from the map,
  // the driving direction against the lanes the logged ego drove).
  EpisodeSetting setting(const LogWindow& window) const;
  // How far the logged ego drove in the window: the progress reference.
  double expertProgress(const LogWindow& window) const;
  // The latest key frame at or before time t: its sample token, time and LiDAR pose.
  struct KeyFrame {
    std::string token;
    double t = 0.0;
    SE3 global_from_lidar, global_from_ego;
  };
  const KeyFrame& keyFrameAt(double t) const;
  const std::vector<KeyFrame>& keyFrames() const { return key_frames_; }

 private:
  struct Pose {
    double t = 0.0;
    SE3 global_from_ego;
  };
  double pathArcAt(double t) const;
  struct Kinematics {
    double speed = 0.0, acceleration = 0.0, yaw_rate = 0.0;
  };
  Kinematics kinematicsAt(double t) const;  // CAN bus, else central differences of the poses
  BicycleState poseStateAt(double t) const;  // the pose's part of the state (x, y, yaw)

  std::string name_;
  std::vector<KeyFrame> key_frames_;
  std::vector<Pose> poses_;
  std::vector<double> pose_arc_;             // arc length of the logged path at each pose
  std::vector<Eigen::Vector2d> path_;        // the logged positions, without repeats
  LoggedTracks tracks_;
  std::optional<nuscenes::MapExpansion> map_;
  std::optional<RouteLanes> route_lanes_;
  std::vector<nuscenes::CanBusPose> can_pose_;  // none where the scene has no CAN bus pose file
  std::int64_t t0_us_ = 0;                      // the first key frame's timestamp
};

// The occupancy at a simulated time from a log's labels (an OpenOcc v1 index): the volume of the
// latest key frame at or before it, the voxels of that frame's annotated agents (their boxes grown
// by kFreedMargin) freed where they hold a foreground class, and every agent re-placed where it is
// at that time (its box, with its velocity as flow). The volume stays where the key frame's LiDAR
// was (global_from_volume): mapped rigidly into the ego's frame at its simulated pose, whatever
// lies outside it is unknown, and the occupancy rasterizer takes unknown as free (the drivable
// layer still comes from the map). What sticks out of an annotated box (a load) stays where the
// key frame saw it, moving by its own flow.
class LogOccupancy {
 public:
  static constexpr double kFreedMargin = 0.2;  // m around a key frame's box
  // An OpenOcc v1 index JSON, or a folder: every index JSON in it. Throws FormatError naming the
  // index for an unreadable one.
  explicit LogOccupancy(const std::filesystem::path& index);
  struct Frame {
    OccupancyVolume volume;
    SE3 global_from_volume;
  };
  // None where the scene's key frame at or before `t` has no entry in the index.
  std::optional<Frame> at(const LoggedScene& scene, double t, const std::vector<ActorShape>& shapes);
  // Whether every key frame the window reads has an entry.
  bool covers(const LoggedScene& scene, const LogWindow& window) const;

 private:
  std::vector<std::pair<std::filesystem::path, OpenOccIndex>> indices_;
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_token_;  // -> (index, entry)
  std::string loaded_token_;   // the key frame whose volume (agents freed) is `cleared_`
  OccupancyVolume cleared_;
  SE3 cleared_global_from_volume_;  // its LiDAR's or ego's pose, as the index's frame says
};

// Why a row's stack cannot drive on logs (empty: it can); `occupancy` says whether the log has
// occupancy labels, `key_frame` whether the row plans only at key frames with the ego at its logged
// pose (PDMS), where the log's own sensors and predictions serve (KeyFrameObservations).
std::string logLoopProblem(const PlanningStack& stack, bool occupancy, bool key_frame = false);

// Whether a row's stack needs what the log recorded at a key frame (its cameras, or predictions
// keyed by its sample token): PDMS gives it KeyFrameObservations.
bool needsKeyFrameObservation(const PlanningStack& stack);

// The observation at the simulated pose (see the header's comment); `window` gives the log's
// clock; `occupancy` (may be null) the labels, read when `reads_occupancy`.
class LogObservations : public ObservationProvider {
 public:
  LogObservations(const LoggedScene& scene, const LogWindow& window, double box_range_m, const Horizon& horizon,
                  LogOccupancy* occupancy = nullptr)
      : scene_(scene), window_(window), box_range_m_(box_range_m), horizon_(horizon), occupancy_(occupancy) {}
  Observation observe(const EgoObservation& ego, const std::vector<ActorShape>& shapes,
                      std::map<std::string, double>& stage_ms) override;

 private:
  const LoggedScene& scene_;
  LogWindow window_;
  double box_range_m_;
  Horizon horizon_;
  LogOccupancy* occupancy_;
};

// PDMS's observation for a row that needs what the log recorded (needsKeyFrameObservation): the
// window's key frame as the open loop builds it (SampleBuilder: its cameras, its token, which
// prediction sources read by, its occupancy labels, the map), with the ego's pose, state and route
// the loop gives (the logged pose at the key frame, so the log's sensors saw what the ego sees).
// Only at the window's start: a replan later (the ego elsewhere) is std::logic_error.
class KeyFrameObservations : public ObservationProvider {
 public:
  KeyFrameObservations(const SampleBuilder& samples, const LoggedScene& scene, const LogWindow& window, const Horizon& horizon)
      : samples_(samples), scene_(scene), window_(window), horizon_(horizon) {}
  Observation observe(const EgoObservation& ego, const std::vector<ActorShape>& shapes,
                      std::map<std::string, double>& stage_ms) override;

 private:
  const SampleBuilder& samples_;
  const LoggedScene& scene_;
  LogWindow window_;
  Horizon horizon_;
};

}  // namespace occloop
