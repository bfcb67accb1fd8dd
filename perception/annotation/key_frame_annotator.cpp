#include "perception/annotation/key_frame_annotator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/classes/class_tables.hpp"
#include "core/grid/camera_visibility.hpp"
#include "core/grid/voxel_traversal.hpp"

namespace occloop {
namespace {

constexpr double kTileM = 8.0;
int tileOf(double v) { return int(std::floor(v / kTileM)); }
std::int64_t tileKey(int i, int j) { return std::int64_t((std::uint64_t(std::uint32_t(i)) << 32) | std::uint32_t(j)); }

// Whether a point of a sweep is accumulated as background: not in a box (where the split runs),
// not ignored, and, where the split runs, not labelled as a foreground class (an object nobody
// boxed moves, and would smear).
bool isBackgroundPoint(const SweepPoints& s, std::size_t i, bool split) {
  const std::uint8_t l = s.label[i];
  if (l == kIgnoredLabel) return false;
  if (!split) return true;
  return s.object[i] < 0 && (l == kUnlabelled || !openocc::isForeground(l));
}

}  // namespace

KeyFrameAnnotator::KeyFrameAnnotator(const SceneSweeps& scene, const AnnotationConfig& config)
    : scene_(scene), cfg_(config) {
  for (std::size_t k = 0; k < scene_.objects.size(); ++k) object_of_instance_[scene_.objects[k].instance] = std::int32_t(k);
  if (cfg_.steps.accumulate) buildBackground();
  if (cfg_.steps.accumulate && cfg_.steps.object_accumulation && cfg_.steps.split) buildObjects();
}

void KeyFrameAnnotator::buildBackground() {
  struct Ref {
    std::int64_t tile;
    std::uint32_t sweep, point;
  };
  std::vector<Ref> refs;
  for (std::size_t s = 0; s < scene_.sweeps.size(); ++s) {
    const SweepPoints& sw = scene_.sweeps[s];
    for (std::size_t i = 0; i < sw.label.size(); ++i) {
      if (!isBackgroundPoint(sw, i, cfg_.steps.split)) continue;
      const auto p = sw.xyz.col(Eigen::Index(i));
      refs.push_back({tileKey(tileOf(p.x()), tileOf(p.y())), std::uint32_t(s), std::uint32_t(i)});
    }
  }
  std::stable_sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.tile < b.tile; });
  background_.resize(3, Eigen::Index(refs.size()));
  background_label_.resize(refs.size());
  for (std::size_t k = 0; k < refs.size(); ++k) {
    const SweepPoints& sw = scene_.sweeps[refs[k].sweep];
    background_.col(Eigen::Index(k)) = sw.xyz.col(Eigen::Index(refs[k].point));
    background_label_[k] = sw.label[refs[k].point];
    Tile& t = tiles_[refs[k].tile];
    if (t.end == 0) t.begin = k;
    t.end = k + 1;
  }
}

void KeyFrameAnnotator::buildObjects() {
  std::vector<std::vector<Eigen::Vector3f>> pts(scene_.objects.size());
  for (const SweepPoints& sw : scene_.sweeps) {
    Eigen::Index j = 0;
    for (std::int32_t k : sw.object) {
      if (k >= 0) pts[std::size_t(k)].push_back(sw.local.col(j++));
    }
  }
  object_points_.resize(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    object_points_[k].resize(3, Eigen::Index(pts[k].size()));
    for (std::size_t i = 0; i < pts[k].size(); ++i) object_points_[k].col(Eigen::Index(i)) = pts[k][i];
  }
}

void KeyFrameAnnotator::voteBackground(VoxelVotes& votes, const KeyFrameInput& frame, const SE3& volume_from_scene,
                                       KeyFrameStats& st) const {
  const VoxelGridSpec& spec = votes.spec();
  const Eigen::Matrix3f R = volume_from_scene.rotationMatrix().cast<float>();
  const Eigen::Vector3f t = volume_from_scene.translation().cast<float>();
  auto vote = [&](const Eigen::Vector3f& p, std::uint8_t label) {
    if (const auto idx = spec.indexOf((R * p + t).cast<double>())) {
      votes.add(spec.flatIndex(*idx), label);
      ++st.background_points;
    }
  };
  const SweepPoints& key = scene_.sweeps[frame.sweep];
  if (!cfg_.steps.accumulate) {
    // The key frame's own points; where the split runs, its boxes' points are the objects'.
    for (std::size_t i = 0; i < key.label.size(); ++i) {
      if (key.label[i] != kIgnoredLabel && (!cfg_.steps.split || key.object[i] < 0)) vote(key.xyz.col(Eigen::Index(i)), key.label[i]);
    }
    return;
  }
  // The tiles under the grid's footprint.
  const SE3 scene_from_volume = volume_from_scene.inverse();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? spec.max().x() : spec.min.x(), (c & 2) ? spec.max().y() : spec.min.y(),
                                 (c & 4) ? spec.max().z() : spec.min.z());
    const Eigen::Vector2d q = (scene_from_volume * corner).head<2>();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  for (int i = tileOf(lo.x()); i <= tileOf(hi.x()); ++i) {
    for (int j = tileOf(lo.y()); j <= tileOf(hi.y()); ++j) {
      const auto it = tiles_.find(tileKey(i, j));
      if (it == tiles_.end()) continue;
      for (std::size_t k = it->second.begin; k < it->second.end; ++k) vote(background_.col(Eigen::Index(k)), background_label_[k]);
    }
  }
  // An unboxed object's points stay in their own key frame.
  if (!cfg_.steps.split) return;
  for (std::size_t i = 0; i < key.label.size(); ++i) {
    const std::uint8_t l = key.label[i];
    if (key.object[i] < 0 && l != kUnlabelled && l != kIgnoredLabel && openocc::isForeground(l)) vote(key.xyz.col(Eigen::Index(i)), l);
  }
}

void KeyFrameAnnotator::voteObjects(VoxelVotes& votes, const KeyFrameInput& frame, const SE3& volume_from_global,
                                    KeyFrameStats& st) const {
  if (!cfg_.steps.split) return;
  const VoxelGridSpec& spec = votes.spec();
  const SweepPoints& key = scene_.sweeps[frame.sweep];
  // The key frame's own object points, per object, in its box frame.
  std::vector<std::vector<Eigen::Index>> own(object_points_.empty() ? scene_.objects.size() : 0);
  if (!own.empty()) {
    Eigen::Index j = 0;
    for (std::int32_t k : key.object) {
      if (k >= 0) own[std::size_t(k)].push_back(j++);
    }
  }
  for (const Box3D& box : frame.boxes) {
    const auto found = object_of_instance_.find(box.instance);
    if (found == object_of_instance_.end()) continue;
    const std::int32_t k = found->second;
    const std::uint8_t label = scene_.objects[std::size_t(k)].label;
    if (label == kIgnoredLabel) continue;
    const SE3 volume_from_box = volume_from_global * box.pose();
    auto place = [&](const Eigen::Vector3f& local) {
      if (const auto idx = spec.indexOf(volume_from_box * local.cast<double>())) {
        votes.addObjectPoint(spec.flatIndex(*idx), label, k);
        ++st.object_points;
      }
    };
    if (!object_points_.empty()) {
      const Eigen::Matrix3Xf& pts = object_points_[std::size_t(k)];
      for (Eigen::Index i = 0; i < pts.cols(); ++i) place(pts.col(i));
    } else {
      for (Eigen::Index j : own[std::size_t(k)]) place(key.local.col(j));
    }
  }
}

void KeyFrameAnnotator::addFlow(OccupancyVolume& volume, const VoxelVotes& votes, const KeyFrameInput& frame,
                                const SE3& volume_from_global) const {
  std::unordered_map<std::int32_t, Eigen::Vector2f> velocity;
  for (const Box3D& box : frame.boxes) {
    const auto found = object_of_instance_.find(box.instance);
    if (found == object_of_instance_.end() || !box.hasVelocity()) continue;
    velocity[found->second] = volume_from_global.rotate(box.velocity).head<2>().cast<float>();
  }
  auto& flow = volume.enableFlow();
  for (std::int64_t flat = 0; flat < volume.spec().numVoxels(); ++flat) {
    if (!openocc::isForeground(volume.labels()[std::size_t(flat)])) continue;
    const auto v = velocity.find(votes.dominantObject(flat));
    if (v != velocity.end()) flow[std::size_t(flat)] = v->second;
  }
}

void KeyFrameAnnotator::markLidar(OccupancyVolume& volume, const KeyFrameInput& frame, const SE3& volume_from_scene) const {
  auto& mask = volume.enableLidarMask(0);
  const std::int64_t t_key = scene_.sweeps[frame.sweep].timestamp_us;
  const auto window_us = std::int64_t(std::llround(cfg_.lidar_mask_window_s * 1e6));
  for (const SweepPoints& sw : scene_.sweeps) {
    if (std::llabs(sw.timestamp_us - t_key) > window_us) continue;
    const Eigen::Vector3d o = volume_from_scene * sw.origin;
    for (Eigen::Index i = 0; i < sw.xyz.cols(); ++i) {
      const Eigen::Vector3d d = volume_from_scene * sw.xyz.col(i).cast<double>() - o;
      traverseVoxels(volume.spec(), o, d, 1.0, [&](std::int64_t flat) {
        mask[std::size_t(flat)] = 1;
        return true;
      });
    }
  }
}

OccupancyVolume KeyFrameAnnotator::annotate(const KeyFrameInput& frame, const AnnotationTarget& target,
                                            KeyFrameStats* stats) const {
  KeyFrameStats st;
  const SE3 volume_from_global = target.global_from_volume.inverse();
  const SE3 volume_from_scene = volume_from_global * scene_.global_from_scene;
  VoxelVotes votes(target.spec);
  voteBackground(votes, frame, volume_from_scene, st);
  voteObjects(votes, frame, volume_from_global, st);
  std::vector<std::uint8_t> labels = votes.majority();
  st.unlabelled_voxels = std::count(labels.begin(), labels.end(), kUnlabelled);
  auto occupied = [&] { return std::count_if(labels.begin(), labels.end(), [](std::uint8_t l) { return l < openocc::kFree; }); };
  if (cfg_.steps.label_propagation) {
    const std::int64_t before = occupied();
    propagateLabels(target.spec, labels, cfg_.propagation_radius, cfg_.steps.split);
    st.propagated_voxels = occupied() - before;
  } else {
    std::replace(labels.begin(), labels.end(), kUnlabelled, openocc::kFree);
  }
  if (cfg_.steps.hole_filling) fillGroundHoles(target.spec, labels, cfg_.hole_min_neighbours, cfg_.hole_passes);

  OccupancyVolume volume(target.spec, target.frame, ClassScheme::OpenOcc);
  volume.labels() = std::move(labels);
  if (cfg_.steps.flow && cfg_.steps.split) addFlow(volume, votes, frame, volume_from_global);
  if (cfg_.steps.lidar_mask) markLidar(volume, frame, volume_from_scene);
  if (cfg_.steps.camera_mask) {
    volume.enableCameraMask(0);
    for (const auto& cam : frame.cameras) {
      markCameraVisibility(volume, {cam.camera}, volume_from_global * cam.global_from_ego, cfg_.camera_pixel_stride,
                           cfg_.camera_range_m);
    }
  }
  if (stats) *stats = st;
  return volume;
}

}  // namespace occloop
