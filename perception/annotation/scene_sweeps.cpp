#include "perception/annotation/scene_sweeps.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/classes/class_tables.hpp"
#include "core/vehicle/vehicle_params.hpp"

namespace occloop {
namespace {
namespace ns = nuscenes;

// Every LIDAR_TOP sample_data of the scene in time order: from the first key frame back along
// `prev` while it stays in the scene, then forward along `next`.
std::vector<const ns::SampleData*> lidarSweepsOf(const ns::Dataset& ds, const ns::Scene& scene) {
  const auto samples = ds.samplesOf(scene);
  const ns::SampleData* first = samples.empty() ? nullptr : ds.sampleDataOf(*samples.front(), "LIDAR_TOP");
  if (first == nullptr) {
    throw ns::DatasetError(fmt::format("scene {} ({}): no LIDAR_TOP key frame to annotate", scene.name, scene.token.str()));
  }
  auto inScene = [&](const ns::SampleData& sd) {
    const auto i = ds.sampleIndex(sd.sample_token);
    return i && ds.tables().sample[*i].scene_token == scene.token;
  };
  const ns::SampleData* sd = first;
  while (!sd->prev.empty() && inScene(ds.sampleData(sd->prev))) sd = &ds.sampleData(sd->prev);
  std::vector<const ns::SampleData*> out;
  for (;;) {
    out.push_back(sd);
    if (sd->next.empty() || !inScene(ds.sampleData(sd->next))) break;
    sd = &ds.sampleData(sd->next);
  }
  return out;
}

// The objects of the scene with their annotated boxes (global frame) at the key frames' times.
std::vector<SceneObject> sceneObjects(const ns::Dataset& ds, const ns::Scene& scene) {
  std::vector<SceneObject> objects;
  std::unordered_map<std::string, std::size_t> index;
  for (const ns::Sample* sample : ds.samplesOf(scene)) {
    for (const ns::SampleAnnotation* ann : ds.annotationsOf(*sample)) {
      const Box3D box = ds.box(*ann);
      auto [it, fresh] = index.emplace(box.instance, objects.size());
      if (fresh) {
        SceneObject o;
        o.instance = box.instance;
        if (auto label = openOccLabelOfCategory(box.category)) o.label = *label;
        objects.push_back(std::move(o));
      }
      objects[it->second].track.add(sample->timestamp, box);
    }
  }
  return objects;
}

}  // namespace

Box3D egoBoxInEgoFrame(double margin) {
  const VehicleParams& v = egoVehicle();
  Box3D b;
  b.center = {v.center_ahead_of_rear_axle, 0.0, 0.5 * v.height};
  b.size = Eigen::Vector3d(v.length, v.width, v.height) + Eigen::Vector3d::Constant(2 * margin);
  return b;
}

namespace {

// Reads one sweep into the scene frame; drops the ego's own points and those nearer than min_range.
SweepPoints readSweep(const ns::Dataset& ds, const ns::Scene& scene, const ns::SampleData& sd, const SE3& scene_from_global,
                      const AnnotationConfig& cfg, std::int64_t& ego_removed) {
  const LidarPointCloud cloud = ds.loadLidar(sd);
  std::optional<std::vector<std::uint8_t>> seg;
  if (sd.is_key_frame) {
    try {
      seg = ds.loadLidarseg(sd);
    } catch (const std::exception& e) {
      throw ns::DatasetError(fmt::format("scene {}, LIDAR_TOP sample_data {}: {}", scene.name, sd.token.str(), e.what()));
    }
  }
  const SE3 ego_from_sensor = ds.egoFromSensor(sd);
  const SE3 scene_from_ego = scene_from_global * ds.globalFromEgo(sd);
  const Box3D ego = egoBoxInEgoFrame(cfg.ego_margin_m);
  SweepPoints s;
  s.token = sd.token.str();
  s.timestamp_us = sd.timestamp;
  s.key_frame = sd.is_key_frame;
  s.origin = scene_from_ego * ego_from_sensor.translation();
  s.xyz.resize(3, Eigen::Index(cloud.size()));
  Eigen::Index n = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p_sensor = cloud.xyz.col(Eigen::Index(i)).cast<double>();
    if (p_sensor.norm() < cfg.min_range_m) continue;
    const Eigen::Vector3d p_ego = ego_from_sensor * p_sensor;
    if (ego.contains(p_ego)) {
      ++ego_removed;
      continue;
    }
    s.xyz.col(n++) = (scene_from_ego * p_ego).cast<float>();
    s.label.push_back(seg ? openOccLabelOfLidarseg((*seg)[i]) : kUnlabelled);
  }
  s.xyz.conservativeResize(3, n);
  s.object.assign(std::size_t(n), -1);
  return s;
}

// The boxes at a sweep's time, bucketed in square cells of the ground plane, for point lookups.
class BoxLookup {
 public:
  BoxLookup(const std::vector<SceneObject>& objects, std::int64_t t_us, const AnnotationConfig& cfg,
            const SE3& scene_from_global) {
    const auto hold_us = std::int64_t(std::llround(cfg.box_hold_s * 1e6));
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const auto box = objects[k].track.at(t_us, hold_us);
      if (!box) continue;
      Entry e;
      e.object = std::int32_t(k);
      e.local_from_scene = (scene_from_global * box->pose()).inverse();
      e.half = (0.5 * box->size).cast<float>();
      // An ignored object (no OpenOcc class) claims only what its own box holds: its margin would
      // drop the points of whatever stands beside it.
      const double margin = objects[k].label == kIgnoredLabel ? 0.0 : cfg.box_margin_m;
      e.hi = (0.5 * box->size + Eigen::Vector3d::Constant(margin)).cast<float>();
      e.lo = -e.hi;
      e.lo.z() = float(-0.5 * box->size.z() - cfg.box_margin_below_m + kGroundClearanceM);
      const double r = e.hi.head<2>().cast<double>().norm();
      const Eigen::Vector3d c = scene_from_global * box->center;
      const int i0 = cellOf(c.x() - r), i1 = cellOf(c.x() + r), j0 = cellOf(c.y() - r), j1 = cellOf(c.y() + r);
      for (int i = i0; i <= i1; ++i) {
        for (int j = j0; j <= j1; ++j) cells_[key(i, j)].push_back(entries_.size());
      }
      entries_.push_back(e);
    }
  }
  // The object whose box holds p, with p in its box frame; -1 when none does. A box that holds p
  // itself wins over one whose margin does; among margins, the first box in scene order.
  std::int32_t find(const Eigen::Vector3f& p, Eigen::Vector3f& local) const {
    const auto it = cells_.find(key(cellOf(p.x()), cellOf(p.y())));
    if (it == cells_.end()) return -1;
    std::int32_t in_margin = -1;
    for (std::size_t k : it->second) {
      const Entry& e = entries_[k];
      const Eigen::Vector3f q = (e.local_from_scene * p.cast<double>()).cast<float>();
      if (!((q.array() >= e.lo.array()).all() && (q.array() <= e.hi.array()).all())) continue;
      if ((q.cwiseAbs().array() <= e.half.array()).all()) {
        local = q;
        return e.object;
      }
      if (in_margin < 0) {
        in_margin = e.object;
        local = q;
      }
    }
    return in_margin;
  }

 private:
  struct Entry {
    std::int32_t object;
    SE3 local_from_scene;
    Eigen::Vector3f lo, hi;  // the enlarged box, box frame
    Eigen::Vector3f half;    // the box itself
  };
  static constexpr double kCell = 4.0;
  // Points this close above a box's bottom face (with no margin below it: the ground the box stands
  // on) are the ground's, not the object's.
  static constexpr double kGroundClearanceM = 0.02;
  static int cellOf(double v) { return int(std::floor(v / kCell)); }
  static std::int64_t key(int i, int j) {
    return std::int64_t((std::uint64_t(std::uint32_t(i)) << 32) | std::uint32_t(j));
  }
  std::vector<Entry> entries_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

void splitSweep(SweepPoints& s, const std::vector<SceneObject>& objects, const AnnotationConfig& cfg,
                const SE3& scene_from_global) {
  const BoxLookup boxes(objects, s.timestamp_us, cfg, scene_from_global);
  std::vector<Eigen::Vector3f> local;
  for (Eigen::Index i = 0; i < s.xyz.cols(); ++i) {
    Eigen::Vector3f q;
    const std::int32_t k = boxes.find(s.xyz.col(i), q);
    if (k < 0) continue;
    s.object[std::size_t(i)] = k;
    local.push_back(q);
  }
  s.local.resize(3, Eigen::Index(local.size()));
  for (std::size_t i = 0; i < local.size(); ++i) s.local.col(Eigen::Index(i)) = local[i];
}

// Warnings: a scene without sweeps between its key frames (where they are asked for), and objects
// that no point of any sweep falls into (their boxes add nothing to the labels).
void warnAboutGaps(SceneSweeps& out, const std::vector<const ns::SampleData*>& lidar, const AnnotationConfig& cfg) {
  const bool any_sweep = std::any_of(lidar.begin(), lidar.end(), [](const auto* sd) { return !sd->is_key_frame; });
  if (cfg.steps.intermediate_sweeps && cfg.steps.accumulate && !any_sweep) {
    out.warnings.push_back(fmt::format("scene {}: no LiDAR sweeps between its key frames (first LIDAR_TOP {}): key frames only",
                                       out.scene, lidar.front()->token.str()));
  }
  if (!cfg.steps.split) return;
  std::vector<std::int64_t> hits(out.objects.size(), 0);
  for (const auto& s : out.sweeps) {
    for (std::int32_t k : s.object) {
      if (k >= 0) ++hits[std::size_t(k)];
    }
  }
  std::vector<std::string> empty;
  for (std::size_t k = 0; k < out.objects.size(); ++k) {
    if (hits[k] == 0) empty.push_back(out.objects[k].instance);
  }
  if (empty.empty()) return;
  const std::size_t shown = std::min<std::size_t>(empty.size(), 3);
  out.warnings.push_back(fmt::format("scene {}: {} of {} instances have boxes but no LiDAR point in any sweep (e.g. {})",
                                     out.scene, empty.size(), out.objects.size(),
                                     fmt::join(empty.begin(), empty.begin() + std::ptrdiff_t(shown), ", ")));
}

}  // namespace

std::uint8_t openOccLabelOfLidarseg(std::uint8_t category_index) {
  if (category_index >= lidarseg::kNumCategories) return kIgnoredLabel;  // a category nuScenes does not have
  const auto label = lidarsegEvalToOpenOcc(lidarseg::toEvalLabel(category_index));
  return label ? *label : kIgnoredLabel;
}

std::int64_t SceneSweeps::points() const {
  std::int64_t n = 0;
  for (const auto& s : sweeps) n += s.xyz.cols();
  return n;
}

SceneSweeps loadSceneSweeps(const ns::Dataset& ds, const ns::Scene& scene, const AnnotationConfig& cfg) {
  const auto lidar = lidarSweepsOf(ds, scene);
  SceneSweeps out;
  out.scene = scene.name;
  const ns::SampleData* first_key = nullptr;
  for (const auto* sd : lidar) {
    if (sd->is_key_frame && first_key == nullptr) first_key = sd;
  }
  out.global_from_scene = SE3(Eigen::Quaterniond::Identity(), ds.globalFromSensor(*first_key).translation());
  const SE3 scene_from_global = out.global_from_scene.inverse();
  out.objects = sceneObjects(ds, scene);
  for (const auto* sd : lidar) {
    if (!sd->is_key_frame && !(cfg.steps.intermediate_sweeps && cfg.steps.accumulate)) continue;
    out.sweeps.push_back(readSweep(ds, scene, *sd, scene_from_global, cfg, out.ego_points_removed));
    if (cfg.steps.split) splitSweep(out.sweeps.back(), out.objects, cfg, scene_from_global);
  }
  warnAboutGaps(out, lidar, cfg);
  return out;
}

}  // namespace occloop
