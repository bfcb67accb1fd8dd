#include "sim/openloop/sample_builder.hpp"

#include <algorithm>
#include <cmath>

#include "core/config/yaml_config.hpp"
#include "core/geometry/polyline.hpp"
#include "perception/scene/map_raster.hpp"
#include "sim/openloop/logged_route.hpp"

namespace occloop {
using nuscenes::Token;

namespace {

// The route a scene's ego drove: its LIDAR_TOP poses from the first key frame to the last.
std::vector<Eigen::Vector2d> sceneRoute(const nuscenes::Dataset& ds, const std::vector<const nuscenes::Sample*>& samples) {
  std::vector<SE3> poses;
  for (const auto* sd : lidarChain(ds, samples)) poses.push_back(ds.globalFromEgo(*sd));
  return poses.empty() ? std::vector<Eigen::Vector2d>{} : loggedRoute(poses);
}

}  // namespace

SampleBuilder::SampleBuilder(const nuscenes::Dataset& ds, SampleBuilderParams params) : ds_(ds), params_(std::move(params)) {
  for (const auto& sc : ds_.tables().scene) {
    if (!params_.scenes.empty() &&
        std::find(params_.scenes.begin(), params_.scenes.end(), sc.name) == params_.scenes.end()) {
      continue;
    }
    if (params_.map) {
      const std::string location = ds_.log(sc.log_token).location;
      location_of_scene_[sc.name] = location;
      const std::filesystem::path file = ds_.dataroot() / "maps" / "expansion" / (location + ".json");
      if (!maps_.count(location) && std::filesystem::exists(file)) maps_.emplace(location, nuscenes::readMapExpansion(file));
    }
    if (params_.can_bus) {
      const auto dir = ds_.dataroot() / "can_bus";
      if (const auto f = nuscenes::findCanBusFile(dir, sc.name, "pose")) can_pose_[sc.name] = nuscenes::readCanBusPose(*f);
      if (const auto f = nuscenes::findCanBusFile(dir, sc.name, "steeranglefeedback")) {
        can_steer_[sc.name] = nuscenes::readCanBusSteer(*f);
      }
    }
    const auto samples = ds_.samplesOf(sc);
    if (params_.route == "logged" && !samples.empty()) route_of_scene_[sc.name] = sceneRoute(ds_, samples);
    for (int i = params_.past; i + params_.future < static_cast<int>(samples.size()); ++i) {
      if (ds_.sampleDataOf(*samples[i], "LIDAR_TOP")) tokens_.push_back(samples[i]->token);
    }
  }
  if (!params_.occupancy_index.empty()) {
    std::filesystem::path p = params_.occupancy_index;
    if (!p.is_absolute() && !std::filesystem::exists(p)) p = ds_.dataroot() / p;
    occ_index_file_ = p;
    occ_index_ = readOpenOccIndex(p);
    for (std::size_t i = 0; i < occ_index_->entries.size(); ++i) occ_by_token_[occ_index_->entries[i].sample_token] = i;
  }
}

std::vector<std::string> splitScenes(const std::filesystem::path& dataroot, const std::string& split) {
  if (split == "all") return {};
  const std::filesystem::path file = dataroot / "splits.yaml";
  const YAML::Node node = parseYamlFile(file);
  if (!node.IsMap() || !node[split]) {
    std::string known = "all";
    if (node.IsMap()) {
      for (const auto& kv : node) known += ", " + kv.first.Scalar();
    }
    throw ConfigError(file.string() + ": no split named '" + split + "' (known: " + known + ")");
  }
  std::vector<std::string> scenes;
  for (const auto& n : node[split]) {
    if (!n.IsScalar()) throw ConfigError(file.string() + ": split '" + split + "' holds something other than scene names");
    scenes.push_back(n.Scalar());
  }
  return scenes;
}

Eigen::Vector2d expertEndpoint(const OpenLoopSample& s) {
  return {s.gt_future.points.back().x, s.gt_future.points.back().y};
}

std::vector<nuscenes::Token> cutTokens(std::vector<nuscenes::Token> tokens, int max_samples, SampleCut cut) {
  if (max_samples <= 0 || static_cast<int>(tokens.size()) <= max_samples) return tokens;
  if (cut == SampleCut::First) {
    tokens.resize(max_samples);
    return tokens;
  }
  std::vector<nuscenes::Token> spread;
  for (int i = 0; i < max_samples; ++i) spread.push_back(tokens[i * tokens.size() / max_samples]);
  return spread;
}

namespace {

struct KeyPose {
  SE3 global_from_ego;
  double t = 0;
};

KeyPose keyPose(const nuscenes::Dataset& ds, const nuscenes::Sample& x) {
  const nuscenes::SampleData* l = ds.sampleDataOf(x, "LIDAR_TOP");
  if (!l) throw std::runtime_error("sample " + x.token.str() + ": no LIDAR_TOP key frame");
  return KeyPose{ds.globalFromEgo(*l), 1e-6 * double(x.timestamp)};
}

// Speed and yaw rate from the last key-frame step, acceleration from the last two.
void egoFromPoses(const nuscenes::Dataset& ds, const nuscenes::Sample& s, int past_frames, EgoState& ego) {
  std::vector<KeyPose> past;  // newest first
  const nuscenes::Sample* cur = &s;
  for (int k = 0; k < std::max(2, past_frames) && !cur->prev.empty(); ++k) {
    cur = &ds.sample(cur->prev);
    past.push_back(keyPose(ds, *cur));
  }
  if (past.empty()) return;
  const KeyPose now = keyPose(ds, s);
  const double dt = now.t - past[0].t;
  const Eigen::Vector3d d = now.global_from_ego.translation() - past[0].global_from_ego.translation();
  ego.speed = dt > 0 ? d.head<2>().norm() / dt : 0.0;
  ego.yaw_rate = dt > 0 ? wrapAngle(now.global_from_ego.yaw() - past[0].global_from_ego.yaw()) / dt : 0.0;
  if (past.size() < 2) return;
  const double dt2 = past[0].t - past[1].t;
  const double v_prev =
      dt2 > 0 ? (past[0].global_from_ego.translation() - past[1].global_from_ego.translation()).head<2>().norm() / dt2
              : ego.speed;
  ego.acceleration = dt > 0 ? (ego.speed - v_prev) / dt : 0.0;
}

// The GT future: poses in the current ego frame and the boxes of each future key frame.
void addFuture(const nuscenes::Dataset& ds, const nuscenes::Sample& s, int future_frames, OpenLoopSample& out) {
  const SE3 ego_from_global = out.observation.global_from_ego.inverse();
  const nuscenes::Sample* cur = &s;
  Eigen::Vector2d prev_xy = Eigen::Vector2d::Zero();
  double prev_t = keyPose(ds, s).t;
  for (int k = 0; k < future_frames; ++k) {
    if (cur->next.empty()) throw std::runtime_error("sample " + s.token.str() + ": fewer than the required future key frames");
    cur = &ds.sample(cur->next);
    const KeyPose f = keyPose(ds, *cur);
    const SE3 rel = ego_from_global * f.global_from_ego;
    const Eigen::Vector2d xy = rel.translation().head<2>();
    const double dt = f.t - prev_t;
    out.gt_future.points.push_back({0.5 * (k + 1), xy.x(), xy.y(), rel.yaw(), dt > 0 ? (xy - prev_xy).norm() / dt : 0.0});
    prev_xy = xy;
    prev_t = f.t;
    std::vector<Box3D> boxes;
    for (const Box3D& b : ds.boxes(*cur, nuscenes::BoxFrame::Global)) boxes.push_back(b.transformed(ego_from_global));
    out.future_boxes.push_back(std::move(boxes));
  }
}

}  // namespace

// CAN bus messages nearest the key frame (within 0.1 s) replace the pose-derived state.
bool SampleBuilder::egoFromCanBus(const std::string& scene, std::int64_t t_us, EgoState& ego) const {
  bool from_can = false;
  if (const auto p = can_pose_.find(scene); p != can_pose_.end()) {
    if (const nuscenes::CanBusPose* m = nuscenes::nearestCanBusMessage(p->second, t_us)) {
      ego.speed = m->vel[0];
      ego.acceleration = m->accel[0];
      ego.yaw_rate = m->rotation_rate[2];
      from_can = true;
    }
  }
  if (const auto st = can_steer_.find(scene); st != can_steer_.end()) {
    if (const nuscenes::CanBusSteer* m = nuscenes::nearestCanBusMessage(st->second, t_us)) ego.steering_angle = m->value;
  }
  return from_can;
}

// The map expansion rasterized around the ego, and the GT occupancy where the index has the sample.
void SampleBuilder::addMapAndOccupancy(Observation& o) const {
  if (const auto loc = location_of_scene_.find(o.scene); loc != location_of_scene_.end()) {
    if (const auto m = maps_.find(loc->second); m != maps_.end()) {
      o.map = rasterizeMap(m->second, o.global_from_ego, BevGridSpec::stp3());
    }
  }
  if (!occ_index_) return;
  const auto it = occ_by_token_.find(o.sample_token);
  if (it == occ_by_token_.end()) return;
  o.gt_occupancy = readOpenOccV1Entry(occ_index_file_, *occ_index_, occ_index_->entries[it->second]);
  o.ego_from_occupancy = o.gt_occupancy->frame() == VolumeFrame::Lidar ? o.ego_from_lidar : SE3();
}

void SampleBuilder::addCameras(const nuscenes::Sample& s, Observation& o) const {
  for (const auto& channel : camera_channels_) {
    const nuscenes::SampleData* cam = ds_.sampleDataOf(s, channel);
    if (!cam) continue;
    o.cameras.push_back({channel, ds_.loadImage(*cam), ds_.imgFromFrame(*cam, o.global_from_ego)});
  }
}

OpenLoopSample SampleBuilder::build(const Token& token) const {
  const nuscenes::Sample& s = ds_.sample(token);
  const nuscenes::SampleData* lidar = ds_.sampleDataOf(s, "LIDAR_TOP");
  if (!lidar) throw std::runtime_error("sample " + token.str() + ": no LIDAR_TOP key frame");
  OpenLoopSample out;
  Observation& o = out.observation;
  o.scene = ds_.sceneOf(s).name;
  o.sample_token = token.str();
  o.timestamp_us = s.timestamp;
  o.global_from_ego = ds_.globalFromEgo(*lidar);
  o.ego_from_lidar = ds_.egoFromSensor(*lidar);
  o.gt_boxes = ds_.boxes(s, nuscenes::BoxFrame::Ego, lidar);
  egoFromPoses(ds_, s, params_.past, o.ego);
  out.ego_from_can_bus = egoFromCanBus(o.scene, s.timestamp, o.ego);
  addFuture(ds_, s, params_.future, out);
  o.route.command = commandFromFinalOffset(out.gt_future.points.back().y);
  for (const auto& p : out.gt_future.points) o.route.expert_future.emplace_back(p.t, p.x, p.y);  // the log_future planner's
  if (const auto r = route_of_scene_.find(o.scene); r != route_of_scene_.end()) {
    const double s_m = projectOntoPolyline(r->second, o.global_from_ego.translation().head<2>()).s;
    o.route.centreline = routeWindow(r->second, s_m, o.global_from_ego.inverse());
  }
  addMapAndOccupancy(o);
  addCameras(s, o);
  return out;
}

}  // namespace occloop
