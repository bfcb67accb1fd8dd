#include "sim/closedloop/log_episode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/geometry/polyline.hpp"
#include "core/classes/class_tables.hpp"
#include "perception/scene/map_raster.hpp"
#include "sim/closedloop/stage_clock.hpp"
#include "sim/closedloop/traffic_backend.hpp"
#include "sim/openloop/logged_route.hpp"
#include "sim/world/voxelizer.hpp"

namespace occloop {

LoggedScene::LoggedScene(const nuscenes::Dataset& ds, const nuscenes::Scene& scene) : name_(scene.name), tracks_(ds, scene) {
  const auto samples = ds.samplesOf(scene);
  const auto chain = lidarChain(ds, samples);
  if (samples.size() < 2 || chain.size() < 2) {
    throw nuscenes::DatasetError(fmt::format("scene '{}' ({}): {} key frame(s) with LIDAR_TOP; the closed loop on logs "
                                             "needs at least two (a logged future to drive along)",
                                             scene.name, scene.token.str(), chain.size()));
  }
  const std::int64_t t0 = samples.front()->timestamp;
  for (const auto* sample : samples) {
    if (const auto* sd = ds.sampleDataOf(*sample, "LIDAR_TOP")) {
      key_frames_.push_back({sample->token.str(), 1e-6 * static_cast<double>(sample->timestamp - t0), ds.globalFromSensor(*sd),
                             ds.globalFromEgo(*sd)});
    }
  }
  for (const auto* sd : chain) poses_.push_back({1e-6 * static_cast<double>(sd->timestamp - t0), ds.globalFromEgo(*sd)});
  pose_arc_.push_back(0.0);
  std::vector<SE3> global_from_ego = {poses_.front().global_from_ego};
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    const Eigen::Vector2d p = poses_[i].global_from_ego.translation().head<2>();
    pose_arc_.push_back(pose_arc_.back() + (p - poses_[i - 1].global_from_ego.translation().head<2>()).norm());
    global_from_ego.push_back(poses_[i].global_from_ego);
  }
  // Past the log's end too: a window ends at its duration, as the log does.
  path_ = loggedRoute(global_from_ego);
  const std::filesystem::path file = ds.dataroot() / "maps" / "expansion" / (ds.log(scene.log_token).location + ".json");
  if (std::filesystem::is_regular_file(file)) map_ = nuscenes::readMapExpansion(file);
  if (map_) route_lanes_.emplace(*map_, drivenPositions());
  t0_us_ = t0;
  if (const auto f = nuscenes::findCanBusFile(ds.dataroot() / "can_bus", scene.name, "pose")) can_pose_ = nuscenes::readCanBusPose(*f);
}

SE3 LoggedScene::egoPoseAt(double t) const {
  if (t <= poses_.front().t) return poses_.front().global_from_ego;
  if (t >= poses_.back().t) return poses_.back().global_from_ego;
  std::size_t i = 1;
  while (poses_[i].t < t) ++i;
  const Pose& a = poses_[i - 1];
  const Pose& b = poses_[i];
  const double f = (t - a.t) / (b.t - a.t);
  return SE3(a.global_from_ego.rotation().slerp(f, b.global_from_ego.rotation()),
             (1 - f) * a.global_from_ego.translation() + f * b.global_from_ego.translation());
}

double LoggedScene::pathArcAt(double t) const {
  if (t <= poses_.front().t) return 0.0;
  if (t >= poses_.back().t) return pose_arc_.back();
  std::size_t i = 1;
  while (poses_[i].t < t) ++i;
  const double f = (t - poses_[i - 1].t) / (poses_[i].t - poses_[i - 1].t);
  return (1 - f) * pose_arc_[i - 1] + f * pose_arc_[i];
}

BicycleState LoggedScene::poseStateAt(double t) const {
  const SE3 pose = egoPoseAt(t);
  BicycleState s;
  s.x = pose.translation().x();
  s.y = pose.translation().y();
  s.yaw = yawOf(pose.rotation());
  return s;
}

BicycleState LoggedScene::egoStateAt(double t) const {
  BicycleState s = poseStateAt(t);
  const double before = std::max(poses_.front().t, std::min(t, poses_.back().t - 0.05));
  s.speed = (pathArcAt(before + 0.05) - pathArcAt(before)) / 0.05;  // along the path, over 50 ms
  s.acceleration = kinematicsAt(t).acceleration;
  return s;
}

LoggedScene::Kinematics LoggedScene::kinematicsAt(double t) const {
  const auto utime = t0_us_ + static_cast<std::int64_t>(std::llround(t * 1e6));
  if (const nuscenes::CanBusPose* m = nuscenes::nearestCanBusMessage(can_pose_, utime)) {
    return {m->vel[0], m->accel[0], m->rotation_rate[2]};
  }
  const double h = 0.5 * kPoseDifference_s;
  const double a = std::max(poses_.front().t, t - h), b = std::min(poses_.back().t, t + h);
  if (!(b > a + 0.05)) return {};
  // Speeds over 50 ms at both ends; their centres lie b - a - 50 ms apart.
  const double span = b - a - 0.05;
  const double speed_a = (pathArcAt(a + 0.05) - pathArcAt(a)) / 0.05;
  const double speed_b = (pathArcAt(b) - pathArcAt(b - 0.05)) / 0.05;
  return {(pathArcAt(b) - pathArcAt(a)) / (b - a), span > 1e-3 ? (speed_b - speed_a) / span : 0.0,
          std::remainder(yawOf(egoPoseAt(b).rotation()) - yawOf(egoPoseAt(a).rotation()), 2 * M_PI) / (b - a)};
}

std::vector<Eigen::Vector2d> LoggedScene::drivenPositions() const {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : poses_) out.push_back(p.global_from_ego.translation().head<2>());
  return out;
}

std::vector<StepState> LoggedScene::loggedStates(double t, double seconds, double wheelbase) const {
  constexpr double kStep = 0.1;
  const int n = static_cast<int>(std::floor(seconds / kStep + 1e-9)) + 1;  // -seconds .. 0, both ends
  std::vector<StepState> out;
  for (int k = n - 1; k >= 0; --k) {
    const double at = t - k * kStep;
    if (at < poses_.front().t - 1e-9) continue;
    StepState s;
    s.t = -k * kStep;
    s.ego = poseStateAt(at);
    const Kinematics kin = kinematicsAt(at);
    s.ego.speed = kin.speed;
    s.ego.acceleration = kin.acceleration;
    s.ego.steering = kin.speed > 0.1 ? std::atan(wheelbase * kin.yaw_rate / kin.speed) : 0.0;
    out.push_back(s);
  }
  return out;
}

std::vector<Eigen::Vector3d> LoggedScene::futureIn(double t, const SE3& global_from_ego, const Horizon& horizon) const {
  const SE3 ego_from_global = global_from_ego.inverse();
  std::vector<Eigen::Vector3d> out;
  for (int k = 1; k <= horizon.steps; ++k) {  // past the log's end: its last pose
    const Eigen::Vector3d e = ego_from_global * egoPoseAt(t + k * horizon.dt).translation();
    out.emplace_back(k * horizon.dt, e.x(), e.y());
  }
  return out;
}

std::vector<LogWindow> LoggedScene::windows(double length_s) const {
  if (length_s <= 0 || length_s >= duration() - 1e-9) return {{name_, 0.0, duration(), ""}};
  std::vector<LogWindow> out;
  for (double start = 0.0; start + length_s <= duration() + 1e-9; start += length_s) {
    out.push_back({start == 0.0 ? name_ : fmt::format("{}@{:g}", name_, start), start, length_s, ""});
  }
  return out;
}

std::vector<LogWindow> LoggedScene::keyFrameWindows(double length_s) const {
  std::vector<LogWindow> out;
  for (std::size_t k = 0; k < key_frames_.size(); ++k) {
    if (key_frames_[k].t + length_s <= duration() + 1e-9) {
      out.push_back({fmt::format("{}#{}", name_, k), key_frames_[k].t, length_s, key_frames_[k].token});
    }
  }
  return out;
}

EpisodeSetting LoggedScene::setting(const LogWindow& w) const {
  EpisodeSetting e;
  e.name = w.name;
  e.duration_s = w.duration_s;
  e.route_centreline = path_;
  // Progress is the body centre's along the route (the closed loop's rule), the logged path the rear axle's.
  e.route_start_m = projectOntoPolyline(path_, bodyCentre(egoStateAt(w.start_s))).s;
  e.route_length_m = arcLengths(path_).back() - e.route_start_m;
  e.map = map();
  e.route_lanes = routeLanes();
  return e;
}

const LoggedScene::KeyFrame& LoggedScene::keyFrameAt(double t) const {
  std::size_t i = 0;
  while (i + 1 < key_frames_.size() && key_frames_[i + 1].t <= t + 1e-9) ++i;
  return key_frames_[i];
}

double LoggedScene::expertProgress(const LogWindow& w) const { return pathArcAt(w.start_s + w.duration_s) - pathArcAt(w.start_s); }

LogOccupancy::LogOccupancy(const std::filesystem::path& index) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(index)) {
    for (const auto& e : std::filesystem::directory_iterator(index)) {
      if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(index);
  }
  for (const auto& f : files) {
    indices_.emplace_back(f, readOpenOccIndex(f));
    const auto& entries = indices_.back().second.entries;
    for (std::size_t i = 0; i < entries.size(); ++i) by_token_[entries[i].sample_token] = {indices_.size() - 1, i};
  }
}

bool LogOccupancy::covers(const LoggedScene& scene, const LogWindow& window) const {
  if (!by_token_.count(scene.keyFrameAt(window.start_s).token)) return false;
  for (const auto& key : scene.keyFrames()) {
    if (key.t > window.start_s && key.t <= window.start_s + window.duration_s + 1e-9 && !by_token_.count(key.token)) return false;
  }
  return true;
}

std::optional<LogOccupancy::Frame> LogOccupancy::at(const LoggedScene& scene, double t, const std::vector<ActorShape>& shapes) {
  const LoggedScene::KeyFrame& key = scene.keyFrameAt(t);
  const auto entry = by_token_.find(key.token);
  if (entry == by_token_.end()) return std::nullopt;
  if (loaded_token_ != key.token) {  // the key frame's volume with its annotated agents freed, once
    const auto& [file, idx] = indices_[entry->second.first];
    cleared_ = readOpenOccV1Entry(file, idx, idx.entries[entry->second.second]);
    cleared_global_from_volume_ = cleared_.frame() == VolumeFrame::Lidar ? key.global_from_lidar : key.global_from_ego;
    const SE3 volume_from_global = cleared_global_from_volume_.inverse();
    const std::uint8_t free = cleared_.freeLabel();
    for (const ActorShape& agent : scene.tracks().shapesAt(key.t)) {
      WorldPart grown = agent.parts.front();
      grown.box.size.array() += 2 * kFreedMargin;
      for (const std::int64_t v : overlappedVoxels(grown, volume_from_global, cleared_.spec())) {
        std::uint8_t& label = cleared_.labels()[static_cast<std::size_t>(v)];
        if (label == free || !openocc::isForeground(label)) continue;
        label = free;
        if (cleared_.hasFlow()) cleared_.enableFlow()[static_cast<std::size_t>(v)] = Eigen::Vector2f::Zero();
      }
    }
    loaded_token_ = key.token;
  }
  Frame f{cleared_, cleared_global_from_volume_};
  const SE3 volume_from_global = cleared_global_from_volume_.inverse();
  for (const auto& agent : shapes) {
    const Eigen::Vector3d v = volume_from_global.rotate(agent.velocity.allFinite() ? agent.velocity : Eigen::Vector3d::Zero());
    voxelizeParts(agent.parts, volume_from_global, v.head<2>().cast<float>(), f.volume);
  }
  return f;
}

bool needsKeyFrameObservation(const PlanningStack& stack) {
  return stack.available() && (stack.readsCameras() || stack.config().source.rfind("pred_", 0) == 0);
}

std::string logLoopProblem(const PlanningStack& stack, bool occupancy, bool key_frame) {
  if (!stack.available()) return stack.missing();
  if (stack.readsCameras() && !key_frame) {
    return "its source reads cameras, which a log has at its logged poses only, not at the ego's simulated one";
  }
  if (stack.readsOccupancy() && !occupancy) {
    return "its source reads occupancy, and the log has no occupancy labels (logs.occupancy_index)";
  }
  if (stack.config().source.rfind("pred_", 0) == 0 && !key_frame) {
    return "its source reads predictions by the log's sample tokens, which a simulated pose has not: the open loop's";
  }
  return "";
}

Observation LogObservations::observe(const EgoObservation& ego, const std::vector<ActorShape>& shapes,
                                     std::map<std::string, double>& stage_ms) {
  return timedStage(stage_ms, "observe", [&] {
    Observation o;
    o.scene = scene_.name();
    o.sample_token = fmt::format("{}@{}", window_.name, ego.timestamp_us);
    o.timestamp_us = ego.timestamp_us;
    o.global_from_ego = ego.world_from_ego;
    o.ego = ego.state;
    o.route = ego.route;
    o.route.expert_future = scene_.futureIn(window_.start_s + 1e-6 * static_cast<double>(ego.timestamp_us), ego.world_from_ego, horizon_);
    const SE3 ego_from_global = ego.world_from_ego.inverse();
    const Eigen::Vector2d at = ego.world_from_ego.translation().head<2>();
    for (const auto& sh : shapes) {
      if ((sh.body.center.head<2>() - at).norm() > box_range_m_) continue;
      Box3D b = sh.body;
      b.velocity = sh.velocity;
      o.gt_boxes.push_back(b.transformed(ego_from_global));
    }
    if (const auto* map = scene_.map()) o.map = rasterizeMap(*map, ego.world_from_ego, BevGridSpec::stp3());
    if (occupancy_) {
      if (auto frame = occupancy_->at(scene_, window_.start_s + 1e-6 * static_cast<double>(ego.timestamp_us), shapes)) {
        o.gt_occupancy = std::move(frame->volume);
        o.ego_from_occupancy = ego_from_global * frame->global_from_volume;
      }
    }
    return o;
  });
}

Observation KeyFrameObservations::observe(const EgoObservation& ego, const std::vector<ActorShape>& /*shapes*/,
                                          std::map<std::string, double>& stage_ms) {
  if (ego.timestamp_us != 0 || window_.sample_token.empty()) {
    throw std::logic_error(fmt::format("{}: the log's key-frame observation serves only a plan at a key frame, not at "
                                       "{} us into the window", window_.name, ego.timestamp_us));
  }
  return timedStage(stage_ms, "observe", [&] {
    Observation o = samples_.build(nuscenes::Token::fromString(window_.sample_token)).observation;
    o.global_from_ego = ego.world_from_ego;
    o.ego = ego.state;
    o.route = ego.route;
    o.route.expert_future = scene_.futureIn(window_.start_s, ego.world_from_ego, horizon_);
    return o;
  });
}

}  // namespace occloop
