#include "sim/sensors/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/classes/class_tables.hpp"

namespace occloop {

std::uint8_t groundLidarseg(std::uint8_t l) {
  switch (l) {
    case openocc::kDriveableSurface:
      return 24;
    case openocc::kOtherFlat:
      return 25;
    case openocc::kSidewalk:
      return 26;
    default:
      return 27;  // terrain
  }
}

RayScene::RayScene(std::vector<WorldPart> parts, const GroundMap* ground, double cell_size)
    : parts_(std::move(parts)), ground_(ground), cell_(cell_size) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e30), hi = Eigen::Vector2d::Constant(-1e30);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> extents;
  for (const auto& p : parts_) {
    PackedBox b;
    b.local_from_world = p.box.rotation.conjugate().toRotationMatrix();
    b.center = p.box.center;
    b.half = 0.5 * p.box.size;
    boxes_.push_back(b);
    const auto c = p.box.corners();
    const Eigen::Vector2d a = c.topRows<2>().rowwise().minCoeff(), z = c.topRows<2>().rowwise().maxCoeff();
    extents.emplace_back(a, z);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(z);
  }
  if (parts_.empty()) {
    lo = hi = Eigen::Vector2d::Zero();
  }
  min_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_)) + 1);
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (int i = 0; i < static_cast<int>(extents.size()); ++i) {
    const int x0 = static_cast<int>((extents[i].first.x() - min_.x()) / cell_);
    const int x1 = static_cast<int>((extents[i].second.x() - min_.x()) / cell_);
    const int y0 = static_cast<int>((extents[i].first.y() - min_.y()) / cell_);
    const int y1 = static_cast<int>((extents[i].second.y() - min_.y()) / cell_);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) cells_[static_cast<std::size_t>(y) * nx_ + x].push_back(i);
    }
  }
}

bool RayScene::intersect(const PackedBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t,
                         int& axis) const {
  const Eigen::Vector3d lo = b.local_from_world * (o - b.center);
  const Eigen::Vector3d ld = b.local_from_world * d;
  double t0 = 0.0, t1 = t;
  int entry = 2;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(ld[a]) < 1e-12) {
      if (std::abs(lo[a]) > b.half[a]) return false;
      continue;
    }
    const double inv = 1.0 / ld[a];
    double ta = (-b.half[a] - lo[a]) * inv, tb = (b.half[a] - lo[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      entry = a;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  t = t0;
  axis = entry;
  return true;
}

std::optional<RayHit> RayScene::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) const {
  double best = max_range;
  int best_part = -2, best_axis = 2;
  // The ground plane z = 0.
  if (ground_ && d.z() < -1e-12 && o.z() > 0) {
    const double tg = -o.z() / d.z();
    if (tg < best) {
      best = tg;
      best_part = -1;
    }
  }
  if (!boxes_.empty()) {
    // 2-D DDA over the bucket grid.
    const Eigen::Vector2d p = (o.head<2>() - min_) / cell_;
    int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
    const double dx = d.x(), dy = d.y();
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double tdx = std::abs(dx) > 1e-12 ? cell_ / std::abs(dx) : inf;
    const double tdy = std::abs(dy) > 1e-12 ? cell_ / std::abs(dy) : inf;
    double tx = std::abs(dx) > 1e-12 ? ((dx > 0 ? (cx + 1 - p.x()) : (p.x() - cx)) * cell_) / std::abs(dx) : inf;
    double ty = std::abs(dy) > 1e-12 ? ((dy > 0 ? (cy + 1 - p.y()) : (p.y() - cy)) * cell_) / std::abs(dy) : inf;
    double t_enter = 0.0;
    // Enter the grid if the origin lies outside it.
    while (t_enter <= best) {
      if (cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_) {
        for (int i : cells_[static_cast<std::size_t>(cy) * nx_ + cx]) {
          double t = best;
          int axis = 2;
          if (intersect(boxes_[i], o, d, t, axis) && t < best) {
            best = t;
            best_part = i;
            best_axis = axis;
          }
        }
      } else if ((cx < 0 && sx < 0) || (cy < 0 && sy < 0) || (cx >= nx_ && sx > 0) || (cy >= ny_ && sy > 0)) {
        break;  // leaving the grid for good
      }
      if (tx < ty) {
        t_enter = tx;
        tx += tdx;
        cx += sx;
      } else {
        t_enter = ty;
        ty += tdy;
        cy += sy;
      }
      if (!std::isfinite(t_enter)) break;
    }
  }
  if (best_part == -2) return std::nullopt;
  RayHit hit;
  hit.distance = best;
  hit.part = best_part;
  if (best_part == -1) {
    const Eigen::Vector3d g = o + best * d;
    hit.label = ground_->at(g.x(), g.y());
    hit.lidarseg = groundLidarseg(hit.label);
    hit.intensity = hit.label == openocc::kDriveableSurface ? 8.f : hit.label == openocc::kSidewalk ? 20.f : 12.f;
  } else {
    const WorldPart& part = parts_[best_part];
    hit.label = part.label;
    hit.lidarseg = part.lidarseg;
    hit.intensity = part.intensity;
    // The entry face's normal, turned towards the ray's origin.
    const PackedBox& b = boxes_[best_part];
    Eigen::Vector3d n = b.local_from_world.row(best_axis).transpose();
    if (n.dot(d) > 0) n = -n;
    hit.normal = n.cast<float>();
  }
  return hit;
}

}  // namespace occloop
