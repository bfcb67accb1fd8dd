#include "perception/metrics/ray_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace occloop {

namespace {

constexpr int kMaxSteps = 1000;  // the reference's MAX_STEP

double nanMean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (const double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<Eigen::Vector3d> rayIoUDirections() {
  std::vector<double> pitches;
  for (int k = 0; k < 10; ++k) pitches.push_back(-(M_PI / 2.0 - std::atan(k + 1.0)));
  const double gap = pitches[9] - pitches[8];
  while (pitches.back() < 0.21) pitches.push_back(pitches.back() + gap);
  std::vector<Eigen::Vector3d> out;
  for (const double p : pitches) {
    for (int a = 0; a < 360; ++a) {
      const double az = a * M_PI / 180.0;
      out.emplace_back(std::cos(p) * std::cos(az), std::cos(p) * std::sin(az), std::sin(p));
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> rayIoUOrigins(const std::vector<SE3>& global_from_lidar, const SE3& global_from_ego) {
  const SE3 ego_from_global = global_from_ego.inverse();
  std::vector<Eigen::Vector3d> kept;
  for (const SE3& lidar : global_from_lidar) {
    const Eigen::Vector3d p = ego_from_global * lidar.translation();
    if (std::abs(p.x()) < kRayOriginRange && std::abs(p.y()) < kRayOriginRange) kept.push_back(p);
  }
  if (static_cast<int>(kept.size()) <= kRayMaxOrigins) return kept;
  std::vector<Eigen::Vector3d> out;
  const double last = static_cast<double>(kept.size() - 1);
  // (n - 1) i / 7 is never a half for integers n, i: NumPy's half-to-even rounding needs no care.
  for (int i = 0; i < kRayMaxOrigins; ++i) {
    out.push_back(kept[static_cast<std::size_t>(std::lround(last * i / (kRayMaxOrigins - 1)))]);
  }
  return out;
}

VolumeRayHit castRay(const OccupancyVolume& volume, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  const VoxelGridSpec& g = volume.spec();
  const double size = g.voxel_size.x();
  const Eigen::Vector3d o = (origin - g.min) / size;  // voxel units
  Eigen::Vector3i voxel(static_cast<int>(std::floor(o.x())), static_cast<int>(std::floor(o.y())),
                        static_cast<int>(std::floor(o.z())));
  if (!g.contains(voxel)) return {volume.label(0, 0, 0), -1.0};
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    const double d = direction[a];
    step[a] = d > 0 ? 1 : d < 0 ? -1 : 0;
    t_delta[a] = step[a] != 0 ? 1.0 / std::abs(d) : std::numeric_limits<double>::infinity();
    t_max[a] = step[a] > 0   ? (voxel[a] + 1 - o[a]) / d
               : step[a] < 0 ? (o[a] - voxel[a]) / -d
                             : std::numeric_limits<double>::infinity();
  }
  const std::uint8_t free = volume.freeLabel();
  VolumeRayHit last;
  for (int k = 0; k < kMaxSteps; ++k) {
    const int axis = t_max.x() < t_max.y() ? (t_max.x() < t_max.z() ? 0 : 2) : (t_max.y() < t_max.z() ? 1 : 2);
    const double exit = t_max[axis];  // where the ray leaves this voxel
    last = {volume.label(voxel.x(), voxel.y(), voxel.z()), exit * size};
    if (last.label != free) return last;
    voxel[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (!g.contains(voxel)) break;
  }
  return last;
}

RayIoUAccumulator::RayIoUAccumulator(ClassScheme scheme)
    : scheme_(scheme), classes_(freeLabel(scheme)), gt_count_(classes_, 0), pred_count_(classes_, 0) {
  for (auto& tp : tp_) tp.assign(static_cast<std::size_t>(classes_), 0);
}

void RayIoUAccumulator::add(const OccupancyVolume& gt, const OccupancyVolume& pred, const std::vector<Eigen::Vector3d>& origins,
                            const std::vector<Eigen::Vector3d>& directions) {
  if (gt.scheme() != scheme_ || pred.scheme() != scheme_) throw std::invalid_argument("RayIoU: a volume of another class scheme");
  if (!gt.spec().sameGrid(pred.spec(), 1e-9)) throw std::invalid_argument("RayIoU: ground truth and prediction are on different grids");
  const Eigen::Vector3d& s = gt.spec().voxel_size;
  if (std::abs(s.x() - s.y()) > 1e-9 || std::abs(s.x() - s.z()) > 1e-9) throw std::invalid_argument("RayIoU: the voxels are not cubes");
  for (const auto& origin : origins) {
    for (const auto& direction : directions) {
      const VolumeRayHit g = castRay(gt, origin, direction);
      if (g.label == gt.freeLabel()) continue;  // the ground truth hits nothing: not scored
      const VolumeRayHit p = castRay(pred, origin, direction);
      ++rays_;
      if (g.label < classes_) ++gt_count_[g.label];
      if (p.label < classes_) ++pred_count_[p.label];
      if (p.label != g.label || g.label >= classes_) continue;
      for (std::size_t t = 0; t < kRayIoUThresholds.size(); ++t) {
        if (std::abs(p.distance_m - g.distance_m) < kRayIoUThresholds[t]) ++tp_[t][g.label];
      }
    }
  }
}

double RayIoUAccumulator::iou(std::size_t t, int c) const {
  const auto tp = static_cast<double>(tp_.at(t).at(static_cast<std::size_t>(c)));
  const double denominator = static_cast<double>(gt_count_[c] + pred_count_[c]) - tp;
  return denominator > 0 ? tp / denominator : std::numeric_limits<double>::quiet_NaN();
}

double RayIoUAccumulator::rayIoU(std::size_t t) const {
  std::vector<double> values;
  for (int c = 0; c < classes_; ++c) values.push_back(iou(t, c));
  return nanMean(values);
}

double RayIoUAccumulator::rayIoU() const {
  std::vector<double> values;
  for (std::size_t t = 0; t < kRayIoUThresholds.size(); ++t) {
    for (int c = 0; c < classes_; ++c) values.push_back(iou(t, c));
  }
  return nanMean(values);
}

}  // namespace occloop
