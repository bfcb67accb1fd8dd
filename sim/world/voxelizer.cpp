#include "sim/world/voxelizer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

namespace occloop {

namespace {

// Overlaps thinner than this (m) are rounding noise of a box that touches a voxel's face.
constexpr double kTouchTolerance = 1e-6;
// Room (m) for rounding in the hollow test's centre bounds: far above the error of a transform
// of coordinates within a grid (~1e-13 m), so a bound that decides agrees with the corner test.
constexpr double kCentreTestMargin = 1e-7;

// The voxel indices along one axis whose half-open range [lo, lo + size) lies within [a, b] of
// the grid (clamped), as a first bound; the exact overlap test follows per voxel.
std::pair<int, int> indexSpan(double a, double b, double origin, double size, int count) {
  const double f0 = std::floor((a - origin) / size), f1 = std::floor((b - origin) / size);
  const int i0 = static_cast<int>(std::clamp(f0, -1.0, double(count)));
  const int i1 = static_cast<int>(std::clamp(f1, -1.0, double(count)));
  return {std::max(i0, 0), std::min(i1, count - 1)};
}

// Whether the open intervals (lo, lo + size) and (a, b) overlap by more than the tolerance.
bool overlaps(double lo, double size, double a, double b) {
  return lo < b - kTouchTolerance && lo + size > a + kTouchTolerance;
}

// A part's box in the volume frame, with the inner box of a shell (empty for a solid part).
struct PartBox {
  Eigen::Vector3d center, half, inner;  // inner: half extents of the hollow, <= 0 where none
  Eigen::Matrix3d volume_from_box;      // columns: the box's axes in the volume frame
  Eigen::Vector3d corner_reach = Eigen::Vector3d::Zero();  // see setVoxelSize
  bool hollow = false;

  PartBox(const WorldPart& part, const SE3& volume_from_world) {
    const Box3D b = part.box.transformed(volume_from_world);
    center = b.center;
    half = 0.5 * b.size;
    volume_from_box = b.rotation.toRotationMatrix();
    inner = (half.array() - double(part.shell)).matrix();
    hollow = part.shell > 0 && (inner.array() > 0).all();
  }
  // Its box axis z is the volume's (up to sign): the box is an upright prism in the volume.
  bool upright() const { return std::abs(volume_from_box(2, 2)) > 1.0 - 1e-14; }
  // How far, along each of the box's axes, a corner of a voxel of `size` lies from the voxel's
  // centre at most (|R^T| size / 2); set once per grid before voxelInHollow.
  void setVoxelSize(const Eigen::Vector3d& size) { corner_reach = volume_from_box.transpose().cwiseAbs() * (0.5 * size); }
  // Whether the closed voxel [lo, lo + size] lies inside the hollow (closed), so it holds no wall:
  // all 8 corners inside. The centre decides first wherever it lies farther than a corner can
  // reach from the hollow's faces (the answer of the corner test, at an eighth of the cost); only
  // voxels about a face take the corner test.
  bool voxelInHollow(const Eigen::Vector3d& lo, const Eigen::Vector3d& size) const {
    if (!hollow) return false;
    const Eigen::Array3d centre = (volume_from_box.transpose() * (lo + 0.5 * size - center)).cwiseAbs().array();
    const Eigen::Array3d reach = corner_reach.array() + kCentreTestMargin;
    if ((centre + reach < inner.array()).all()) return true;   // every corner inside
    if ((centre - reach > inner.array()).any()) return false;  // every corner outside one face pair
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p(lo.x() + ((corner & 1) ? size.x() : 0.0), lo.y() + ((corner & 2) ? size.y() : 0.0),
                              lo.z() + ((corner & 4) ? size.z() : 0.0));
      const Eigen::Vector3d l = volume_from_box.transpose() * (p - center);
      if ((l.cwiseAbs().array() > inner.array()).any()) return false;
    }
    return true;
  }
};

// Separating-axis test of an oriented box against an axis-aligned voxel (centre v, half extents
// e): their interiors overlap unless some axis among the 15 (three of each box, nine cross
// products) separates them, touching counting as separated.
bool boxOverlapsVoxel(const PartBox& box, const Eigen::Vector3d& v, const Eigen::Vector3d& e) {
  const Eigen::Matrix3d& axes = box.volume_from_box;  // column k: the box's axis k
  const Eigen::Vector3d t = box.center - v;
  const auto separated = [&](const Eigen::Vector3d& axis) {
    const double norm = axis.norm();
    if (norm < 1e-9) return false;  // parallel edges: the face axes decide
    const double r_box = (axes.transpose() * axis).cwiseAbs().dot(box.half);
    const double r_voxel = axis.cwiseAbs().dot(e);
    return std::abs(t.dot(axis)) >= r_box + r_voxel - kTouchTolerance * norm;
  };
  for (int k = 0; k < 3; ++k) {
    if (separated(Eigen::Vector3d::Unit(k)) || separated(axes.col(k))) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (separated(Eigen::Vector3d::Unit(i).cross(axes.col(k)))) return false;
    }
  }
  return true;
}

// The x range [a, b] that the footprint (a convex polygon) covers inside the strip y0 <= y <= y1,
// or none where the two share no area.
std::optional<std::pair<double, double>> footprintInStrip(const std::array<Eigen::Vector2d, 4>& poly, double y0,
                                                          double y1) {
  double ymin = poly[0].y(), ymax = poly[0].y();
  for (const auto& p : poly) ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  if (!overlaps(y0, y1 - y0, ymin, ymax)) return std::nullopt;
  double a = INFINITY, b = -INFINITY;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d& p = poly[k];
    const Eigen::Vector2d& q = poly[(k + 1) % poly.size()];
    if (p.y() >= y0 && p.y() <= y1) a = std::min(a, p.x()), b = std::max(b, p.x());
    for (const double yb : {y0, y1}) {
      if ((p.y() - yb) * (q.y() - yb) < 0) {  // the edge crosses the strip's border
        const double x = p.x() + (yb - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
        a = std::min(a, x), b = std::max(b, x);
      }
    }
  }
  if (!(a <= b)) return std::nullopt;
  return std::make_pair(a, b);
}

// Calls mark(x, y, z) for every voxel the box overlaps with positive volume (by the separating
// axes alone where `general`, else by a prism's rows for an upright box).
template <class Mark>
void forOverlappedVoxels(PartBox& box, const VoxelGridSpec& spec, bool general, Mark&& mark) {
  const Eigen::Vector3d& size = spec.voxel_size;
  box.setVoxelSize(size);
  const Eigen::Vector3d reach = box.volume_from_box.cwiseAbs() * box.half;
  const Eigen::Vector3d lo = box.center - reach, hi = box.center + reach;
  const auto [x0, x1] = indexSpan(lo.x(), hi.x(), spec.min.x(), size.x(), spec.dims.x());
  const auto [y0, y1] = indexSpan(lo.y(), hi.y(), spec.min.y(), size.y(), spec.dims.y());
  const auto [z0, z1] = indexSpan(lo.z(), hi.z(), spec.min.z(), size.z(), spec.dims.z());
  const auto voxelMin = [&](int x, int y, int z) {
    return Eigen::Vector3d(spec.min.x() + x * size.x(), spec.min.y() + y * size.y(), spec.min.z() + z * size.z());
  };
  if (general || !box.upright()) {
    for (int z = z0; z <= z1; ++z) {
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector3d vmin = voxelMin(x, y, z);
          if (!boxOverlapsVoxel(box, vmin + 0.5 * size, 0.5 * size)) continue;
          if (box.hollow && box.voxelInHollow(vmin, size)) continue;
          mark(x, y, z);
        }
      }
    }
    return;
  }
  // An upright prism: the z extent is an interval, and per row of voxels the footprint's x range
  // inside the row's strip gives the overlapped ones.
  const Eigen::Vector2d ax = box.volume_from_box.col(0).head<2>() * box.half.x();
  const Eigen::Vector2d ay = box.volume_from_box.col(1).head<2>() * box.half.y();
  const Eigen::Vector2d c = box.center.head<2>();
  const std::array<Eigen::Vector2d, 4> footprint = {c + ax + ay, c - ax + ay, c - ax - ay, c + ax - ay};
  for (int z = z0; z <= z1; ++z) {
    const double zmin = spec.min.z() + z * size.z();
    if (!overlaps(zmin, size.z(), lo.z(), hi.z())) continue;
    for (int y = y0; y <= y1; ++y) {
      const double ymin = spec.min.y() + y * size.y();
      const auto range = footprintInStrip(footprint, ymin, ymin + size.y());
      if (!range) continue;
      const auto [xa, xb] = indexSpan(range->first, range->second, spec.min.x(), size.x(), spec.dims.x());
      for (int x = xa; x <= xb; ++x) {
        if (!overlaps(spec.min.x() + x * size.x(), size.x(), range->first, range->second)) continue;
        if (box.hollow && box.voxelInHollow(voxelMin(x, y, z), size)) continue;
        mark(x, y, z);
      }
    }
  }
}

}  // namespace

void voxelizeParts(const std::vector<WorldPart>& parts, const SE3& volume_from_world, const Eigen::Vector2f& flow,
                   OccupancyVolume& volume) {
  const VoxelGridSpec& spec = volume.spec();
  auto& labels = volume.labels();
  Eigen::Vector2f* flows = volume.hasFlow() ? volume.enableFlow().data() : nullptr;
  for (const WorldPart& part : parts) {
    PartBox box(part, volume_from_world);
    forOverlappedVoxels(box, spec, /*general=*/false, [&](int x, int y, int z) {
      const std::int64_t flat = spec.flatIndex(x, y, z);
      labels[static_cast<std::size_t>(flat)] = part.label;
      if (flows) flows[flat] = flow;
    });
  }
}

std::vector<std::int64_t> overlappedVoxels(const WorldPart& part, const SE3& volume_from_world, const VoxelGridSpec& spec,
                                           bool separating_axes_only) {
  std::vector<std::int64_t> out;
  PartBox box(part, volume_from_world);
  forOverlappedVoxels(box, spec, separating_axes_only,
                      [&](int x, int y, int z) { out.push_back(spec.flatIndex(x, y, z)); });
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

bool sameGrid(const VoxelGridSpec& a, const VoxelGridSpec& b) {
  return a.min == b.min && a.voxel_size == b.voxel_size && a.dims == b.dims;
}

// An empty volume of the request: `volume` itself, cleared, where it fits; a new one otherwise.
void resetFor(const VoxelizeRequest& r, OccupancyVolume& volume) {
  const bool fits = sameGrid(volume.spec(), r.spec) && volume.frame() == r.frame && volume.scheme() == ClassScheme::OpenOcc &&
                    volume.hasFlow() == r.with_flow && volume.spec().name == r.spec.name;
  if (!fits) {
    volume = OccupancyVolume(r.spec, r.frame, ClassScheme::OpenOcc);
    if (r.with_flow) volume.enableFlow();
    return;
  }
  std::fill(volume.labels().begin(), volume.labels().end(), volume.freeLabel());
  if (r.with_flow) std::fill(volume.enableFlow().begin(), volume.enableFlow().end(), Eigen::Vector2f::Zero());
  volume.dropCameraMask();
  volume.dropLidarMask();
}

}  // namespace

OccupancyVolume voxelize(const World& world, const std::vector<ActorShape>& actors, const VoxelizeRequest& r) {
  OccupancyVolume volume;
  voxelizeInto(world, actors, r, volume);
  return volume;
}

namespace {

// The world (x, y) at height 0 under every column centre of a volume turned about z alone, bit for
// bit what world_from_volume * (cx, cy, 0) gives: Eigen's quaternion rotation (v + 2w (q x v) +
// q x 2(q x v)) with the quaternion's x and y zero splits into terms of the column and terms of the
// row, so a column costs four additions instead of a rotation (and a function call).
class LevelColumns {
 public:
  LevelColumns(const VoxelGridSpec& spec, const SE3& world_from_volume) {
    const Eigen::Quaterniond& q = world_from_volume.rotation();
    const double w = q.w(), qz = q.z();
    for (int x = 0; x < spec.dims.x(); ++x) {
      const double cx = spec.centerOf({x, 0, 0}).x();
      double u1 = qz * cx - 0.0 * 0.0;  // (q x v).y, doubled as Eigen does (uv += uv)
      u1 += u1;
      cx_.push_back(cx), w1_.push_back(w * u1), b0_.push_back(0.0 - qz * u1);
    }
    for (int y = 0; y < spec.dims.y(); ++y) {
      const double cy = spec.centerOf({0, y, 0}).y();
      double u0 = 0.0 * 0.0 - qz * cy;  // (q x v).x, doubled
      u0 += u0;
      cy_.push_back(cy), w0_.push_back(w * u0), d1_.push_back(qz * u0 - 0.0);
    }
    t_ = world_from_volume.translation().head<2>();
  }
  Eigen::Vector2d at(int x, int y) const {
    const auto i = static_cast<std::size_t>(x), j = static_cast<std::size_t>(y);
    return {((cx_[i] + w0_[j]) + b0_[i]) + t_.x(), ((cy_[j] + w1_[i]) + d1_[j]) + t_.y()};
  }

 private:
  std::vector<double> cx_, w1_, b0_;  // per column x: centre, w (q x v).y, the cross term of x
  std::vector<double> cy_, w0_, d1_;  // per row y: centre, w (q x v).x, the cross term of y
  Eigen::Vector2d t_;
};

// Ground of a volume turned about z alone, in the layer `iz` of every column. The loop runs along
// whichever volume axis lies nearer the world's x, so the lookups walk the ground raster's rows.
void voxelizeLevelGround(const World& world, const VoxelizeRequest& r, int iz, OccupancyVolume& volume) {
  const VoxelGridSpec& spec = r.spec;
  const LevelColumns columns(spec, r.world_from_volume);
  const Eigen::Vector3d x_axis = r.world_from_volume.rotate(Eigen::Vector3d::UnitX());
  const bool along_x = std::abs(x_axis.x()) >= std::abs(x_axis.y());
  const int outer = along_x ? spec.dims.y() : spec.dims.x(), inner = along_x ? spec.dims.x() : spec.dims.y();
  for (int a = 0; a < outer; ++a) {
    for (int b = 0; b < inner; ++b) {
      const int x = along_x ? b : a, y = along_x ? a : b;
      const Eigen::Vector2d g = columns.at(x, y);
      volume.setLabel(x, y, iz, world.ground.at(g.x(), g.y()));
    }
  }
}

// Ground: in every column, the voxel whose height range holds the ground plane (z = 0 in the world).
void voxelizeGround(const World& world, const VoxelizeRequest& r, OccupancyVolume& volume) {
  const VoxelGridSpec& spec = r.spec;
  const SE3& world_from_volume = r.world_from_volume;
  const double dz_world = world_from_volume.rotate(Eigen::Vector3d::UnitZ()).z();
  const auto layerOf = [&](double z_ground) {
    return static_cast<int>(std::floor((z_ground - spec.min.z()) / spec.voxel_size.z()));
  };
  // A volume turned about z alone (an ego or a level sensor): the rotation leaves heights as they
  // are, so the plane lies at the same height under every column.
  const Eigen::Quaterniond& q = world_from_volume.rotation();
  if (q.x() == 0.0 && q.y() == 0.0 && dz_world == 1.0) {
    const int iz = layerOf(-world_from_volume.translation().z());
    if (iz >= 0 && iz < spec.dims.z()) voxelizeLevelGround(world, r, iz, volume);
    return;
  }
  for (int y = 0; y < spec.dims.y(); ++y) {
    for (int x = 0; x < spec.dims.x(); ++x) {
      const Eigen::Vector3d c = spec.centerOf({x, y, 0});
      // The ground point under the column: solve for z where the world height is 0.
      const Eigen::Vector3d w0 = world_from_volume * Eigen::Vector3d(c.x(), c.y(), 0.0);
      const double z_ground = dz_world != 0 ? -w0.z() / dz_world : 0.0;
      const int iz = layerOf(z_ground);
      if (iz < 0 || iz >= spec.dims.z()) continue;
      const Eigen::Vector3d g = world_from_volume * Eigen::Vector3d(c.x(), c.y(), z_ground);
      volume.setLabel(x, y, iz, world.ground.at(g.x(), g.y()));
    }
  }
}

}  // namespace

void voxelizeInto(const World& world, const std::vector<ActorShape>& actors, const VoxelizeRequest& r,
                  OccupancyVolume& volume) {
  resetFor(r, volume);
  const VoxelGridSpec& spec = r.spec;
  const SE3 volume_from_world = r.world_from_volume.inverse();
  voxelizeGround(world, r, volume);
  // Static objects, then actors (whose parts win where they overlap).
  const Eigen::Vector3d lo = spec.min, hi = spec.max();
  auto nearby = [&](const Box3D& world_box) {
    const Eigen::Vector3d c = volume_from_world * world_box.center;
    const double reach = 0.5 * world_box.size.norm();
    return (c.array() + reach >= lo.array()).all() && (c.array() - reach <= hi.array()).all();
  };
  std::vector<WorldPart> near_parts;
  for (const auto& o : world.objects) {
    for (const auto& p : o.parts) {
      if (nearby(p.box)) near_parts.push_back(p);
    }
  }
  voxelizeParts(near_parts, volume_from_world, Eigen::Vector2f::Zero(), volume);
  for (const auto& a : actors) {
    const Eigen::Vector3d v = volume_from_world.rotate(a.velocity);
    std::vector<WorldPart> parts;
    for (const auto& p : a.parts) {
      if (nearby(p.box)) parts.push_back(p);
    }
    voxelizeParts(parts, volume_from_world, Eigen::Vector2f(static_cast<float>(v.x()), static_cast<float>(v.y())),
                  volume);
  }
}

}  // namespace occloop
