#include "planning/raster/rasterizer.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/classes/class_tables.hpp"
#include "planning/costs/footprint.hpp"

namespace occloop {

bool boxClassSelected(const std::string& category, const std::string& subset) {
  if (subset == "all" || subset == "full") return true;
  const bool vehicle = category.rfind("vehicle.", 0) == 0;
  const bool pedestrian = category.rfind("human.pedestrian.", 0) == 0;
  if (subset == "vehicle") return vehicle;
  return vehicle || pedestrian;  // vehicle_pedestrian
}

bool occupancyClassSelected(std::uint8_t l, const std::string& subset) {
  using namespace openocc;
  if (subset == "full" || subset == "all") return isForeground(l) || l == kManmade || l == kVegetation;
  const bool vehicle = l == kCar || l == kTruck || l == kTrailer || l == kBus || l == kConstructionVehicle ||
                       l == kBicycle || l == kMotorcycle;
  if (subset == "vehicle") return vehicle;
  return vehicle || l == kPedestrian;
}

namespace {

// Whether 16 consecutive labels all equal `value` (SSE2, part of every x86-64 CPU).
inline bool allEqual16(const std::uint8_t* p, std::uint8_t value) {
#if defined(__SSE2__)
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  return _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8(static_cast<char>(value)))) == 0xFFFF;
#else
  for (int i = 0; i < 16; ++i) {
    if (p[i] != value) return false;
  }
  return true;
#endif
}

void applyMap(const SceneEstimate& scene, BevLayers& out) {
  if (!scene.map) return;
  const MapRaster& m = *scene.map;
  if (m.grid.nx != out.grid.nx || m.grid.ny != out.grid.ny || m.grid.resolution != out.grid.resolution ||
      m.grid.min_x != out.grid.min_x || m.grid.min_y != out.grid.min_y) {
    throw std::invalid_argument("scene map raster is on another BEV grid than the planner's");
  }
  out.drivable = m.drivable;
  out.lane_divider = m.lane_divider;
}

void fillRect(float* layer, const BevGridSpec& g, const OrientedRect& r) {
  forEachRectRow(g, r, [&](int j, int i0, int i1) {
    float* row = layer + static_cast<std::size_t>(j) * g.nx;
    std::fill(row + i0, row + i1 + 1, 1.f);
  });
}

class BoxesRasterizer : public Rasterizer {
 public:
  explicit BoxesRasterizer(RasterizerParams p) : p_(std::move(p)) {}
  std::string name() const override { return "boxes"; }
  std::optional<EstimatePart> reads() const override { return EstimatePart::boxes; }
  BevLayers rasterize(const SceneEstimate& scene, const BevGridSpec& grid) const override {
    BevLayers out = BevLayers::empty(grid, p_.steps, p_.dt);
    applyMap(scene, out);
    for (const Box3D& b : scene.boxes) {
      if (!boxClassSelected(b.category, p_.classes)) continue;
      const Eigen::Vector3d vel = b.hasVelocity() ? b.velocity : Eigen::Vector3d::Zero();
      const double yaw = b.yaw();
      for (int k = 0; k < p_.steps; ++k) {
        const double t = k * p_.dt;
        const OrientedRect r{b.center.x() + vel.x() * t, b.center.y() + vel.y() * t, std::cos(yaw), std::sin(yaw),
                             0.5 * b.length(), 0.5 * b.width()};
        fillRect(out.obstacleLayer(k), grid, r);
      }
    }
    return out;
  }

 private:
  RasterizerParams p_;
};

// What an OpenOcc label is to the occupancy rasterizer.
enum class LabelRole : std::uint8_t { Ignore, StaticObstacle, MovingObstacle, Drivable, NotDrivable };

// Each label's role for a class subset: the subset's classes are obstacles (foreground ones
// move with their flow), driveable surface is drivable, sidewalk / terrain / other flat are not.
std::array<LabelRole, 256> labelRoles(ClassScheme scheme, const std::string& classes) {
  std::array<LabelRole, 256> role{};
  for (int l = 0; l < numLabels(scheme); ++l) {
    std::optional<std::uint8_t> o = scheme == ClassScheme::OpenOcc ? std::optional<std::uint8_t>(l)
                                                                   : occ3dToOpenOcc(static_cast<std::uint8_t>(l));
    if (!o || *o == openocc::kFree) continue;
    if (occupancyClassSelected(*o, classes)) {
      role[l] = openocc::isForeground(*o) ? LabelRole::MovingObstacle : LabelRole::StaticObstacle;
    } else if (*o == openocc::kDriveableSurface) {
      role[l] = LabelRole::Drivable;
    } else if (*o == openocc::kSidewalk || *o == openocc::kTerrain || *o == openocc::kOtherFlat) {
      role[l] = LabelRole::NotDrivable;
    }
  }
  return role;
}

// One volume squeezed onto the BEV grid: static obstacles into one layer (copied into every time
// step at the end), moving ones marked at their flowed position at each step, ground columns into
// the drivable layer where the volume saw ground.
class OccupancySqueeze {
 public:
  OccupancySqueeze(const RasterizerParams& p, const OccupancyVolume& vol, const SE3& ego_from_occupancy, BevLayers& out)
      : p_(p), vol_(vol), spec_(vol.spec()), T_(ego_from_occupancy), R_(T_.rotationMatrix()), R2_(R_.topLeftCorner<2, 2>()),
        grid_(out.grid), out_(out), role_(labelRoles(vol.scheme(), p.classes)),
        flow_(vol.hasFlow() ? vol.flow() : no_flow_), inv_res_(1.0 / grid_.resolution),
        ground_state_(static_cast<std::size_t>(grid_.numCells()), -1.f),
        static_only_(static_cast<std::size_t>(grid_.numCells()), 0.f) {
    upright_ = std::abs(R_(2, 2)) > 1.0 - 1e-6;
    // Sub-points of a voxel's footprint, so that voxels smaller than a cell still mark it.
    const double q = 0.25 * spec_.voxel_size.x();
    offsets_ = {Eigen::Vector2d(-q, -q), Eigen::Vector2d(q, -q), Eigen::Vector2d(-q, q), Eigen::Vector2d(q, q)};
    // One sample per voxel suffices when voxels are no larger than cells and the volume's axes
    // are aligned with the grid (each cell then holds at least one voxel centre); otherwise four
    // sub-points per voxel keep thin structures from falling between cells.
    const bool axis_aligned = std::abs(R_(0, 0)) > 1 - 1e-6 || std::abs(R_(0, 1)) > 1 - 1e-6;
    single_point_ = axis_aligned && spec_.voxel_size.head<2>().maxCoeff() <= grid_.resolution + 1e-9;
    step_x_ = R_.col(0) * spec_.voxel_size.x();
  }

  void run() {
    if (upright_ && single_point_) {
      uprightColumns();
    } else {
      everyVoxel();
    }
    for (int k = 0; k < p_.steps; ++k) {
      float* layer = out_.obstacleLayer(k);
      for (std::size_t c = 0; c < static_only_.size(); ++c) layer[c] = std::max(layer[c], static_only_[c]);
    }
    for (std::size_t c = 0; c < ground_state_.size(); ++c) {
      if (ground_state_[c] >= 0.f) out_.drivable[c] = ground_state_[c];
    }
  }

 private:
  int cellIndex(double x, double y) const {
    const int i = footprint_detail::fastFloor((x - grid_.min_x) * inv_res_);
    const int j = footprint_detail::fastFloor((y - grid_.min_y) * inv_res_);
    return (i >= 0 && j >= 0 && i < grid_.nx && j < grid_.ny) ? j * grid_.nx + i : -1;
  }

  void mark(float* layer, double x, double y) const {
    if (single_point_) {
      if (const int c = cellIndex(x, y); c >= 0) layer[c] = 1.f;
      return;
    }
    for (const auto& o : offsets_) {
      if (const int c = cellIndex(x + o.x(), y + o.y()); c >= 0) layer[c] = 1.f;
    }
  }

  // A moving voxel at ego-frame `e`, marked where its flow takes it at every time step.
  void moving(std::int64_t voxel, const Eigen::Vector3d& e) {
    const Eigen::Vector2d f = R2_ * flow_[voxel].cast<double>();
    for (int k = 0; k < p_.steps; ++k) {
      const double t = k * p_.dt;
      mark(out_.obstacleLayer(k), e.x() + f.x() * t, e.y() + f.y() * t);
    }
  }

  // The cell of every column of an upright volume (a spare entry past the grid for outside ones).
  std::vector<std::int32_t> columnCells(std::int32_t spare) const {
    const int dx = spec_.dims.x(), dy = spec_.dims.y();
    std::vector<std::int32_t> column_cell(static_cast<std::size_t>(dx) * dy);
    for (int y = 0; y < dy; ++y) {
      const double vy = spec_.min.y() + (y + 0.5) * spec_.voxel_size.y();
      Eigen::Vector3d e = T_ * Eigen::Vector3d(spec_.min.x() + 0.5 * spec_.voxel_size.x(), vy, 0.0);
      for (int x = 0; x < dx; ++x, e += step_x_) {
        const int c = cellIndex(e.x(), e.y());
        column_cell[static_cast<std::size_t>(y) * dx + x] = c >= 0 ? c : spare;
      }
    }
    return column_cell;
  }

  // The common case (an upright volume, voxels no larger than cells, axes along the grid's):
  // every voxel of a column lands in the same cell at every height, so the cell of each column
  // is found once and each height layer is a pass over labels. Branch-free per voxel (the labels'
  // mix is unpredictable): cells outside the grid map to a spare entry, and every voxel takes the
  // max of its role's value in the static-obstacle and ground layers; only moving obstacles (rare)
  // branch.
  void uprightColumns() {
    const std::int32_t spare = static_cast<std::int32_t>(grid_.numCells());
    const std::vector<std::int32_t> column_cell = columnCells(spare);
    // Bytes combined with | (no branches): static 1 = a static obstacle; ground bits 1 = not
    // drivable seen, 2 = drivable seen (drivable wins where a column has both).
    std::array<std::uint8_t, 256> static_value{}, ground_code{}, is_moving{};
    for (int l = 0; l < 256; ++l) {
      const LabelRole r = role_[l];
      static_value[l] = r == LabelRole::StaticObstacle || (r == LabelRole::MovingObstacle && flow_.empty()) ? 1 : 0;
      is_moving[l] = r == LabelRole::MovingObstacle && !flow_.empty();
      ground_code[l] = r == LabelRole::Drivable ? 2 : r == LabelRole::NotDrivable ? 1 : 0;
    }
    std::vector<std::uint8_t> statics(static_cast<std::size_t>(spare) + 1, 0), grounds(static_cast<std::size_t>(spare) + 1, 0);
    const std::size_t n = column_cell.size();
    const std::uint8_t free = vol_.freeLabel();
    for (int z = 0; z < spec_.dims.z(); ++z) {
      const double vz = spec_.min.z() + (z + 0.5) * spec_.voxel_size.z();
      const double ez = R_(2, 2) * vz + T_.translation().z();
      const bool obstacles_here = ez >= p_.z_min && ez <= p_.z_max, ground_here = ez <= p_.z_max;
      if (!obstacles_here && !ground_here) continue;
      const std::int64_t base = spec_.flatIndex(0, 0, z);
      const std::uint8_t* layer_labels = vol_.labels().data() + base;
      if (ground_here) {
        for (std::size_t start = 0; start < n; start += 16) {
          const std::size_t end = std::min(n, start + 16);
          if (end - start == 16 && allEqual16(layer_labels + start, free)) continue;
          for (std::size_t col = start; col < end; ++col) grounds[column_cell[col]] |= ground_code[layer_labels[col]];
        }
      }
      if (!obstacles_here) continue;
      bool any_moving = false;
      for (std::size_t start = 0; start < n; start += 16) {
        const std::size_t end = std::min(n, start + 16);
        if (end - start == 16 && allEqual16(layer_labels + start, free)) continue;  // most of a volume is free
        for (std::size_t col = start; col < end; ++col) {
          const std::uint8_t l = layer_labels[col];
          statics[column_cell[col]] |= static_value[l];
          any_moving |= is_moving[l] != 0;
        }
      }
      if (any_moving) movingColumns(layer_labels, is_moving, base, vz);
    }
    for (std::int32_t c = 0; c < spare; ++c) {
      static_only_[c] = statics[c] ? 1.f : 0.f;
      ground_state_[c] = grounds[c] & 2 ? 1.f : grounds[c] ? 0.f : -1.f;
    }
  }

  void movingColumns(const std::uint8_t* layer_labels, const std::array<std::uint8_t, 256>& is_moving, std::int64_t base,
                     double vz) {
    const int dx = spec_.dims.x();
    const std::size_t n = static_cast<std::size_t>(dx) * spec_.dims.y();
    for (std::size_t col = 0; col < n; ++col) {
      if (!is_moving[layer_labels[col]]) continue;
      const int x = static_cast<int>(col % dx), y = static_cast<int>(col / dx);
      moving(base + static_cast<std::int64_t>(col), T_ * Eigen::Vector3d(spec_.min.x() + (x + 0.5) * spec_.voxel_size.x(),
                                                                          spec_.min.y() + (y + 0.5) * spec_.voxel_size.y(), vz));
    }
  }

  // Any other volume: every voxel transformed and marked (sub-points where voxels may straddle cells).
  void everyVoxel() {
    const auto& labels = vol_.labels();
    for (int z = 0; z < spec_.dims.z(); ++z) {
      const double vz = spec_.min.z() + (z + 0.5) * spec_.voxel_size.z();
      // With an upright transform the height is the same for the whole layer: decide once
      // whether the layer can hold obstacles (inside the band) or ground (at or below its top).
      bool obstacles_here = true, ground_here = true;
      if (upright_) {
        const double ez = R_(2, 2) * vz + T_.translation().z();
        obstacles_here = ez >= p_.z_min && ez <= p_.z_max;
        ground_here = ez <= p_.z_max;
        if (!obstacles_here && !ground_here) continue;
      }
      for (int y = 0; y < spec_.dims.y(); ++y) {
        const double vy = spec_.min.y() + (y + 0.5) * spec_.voxel_size.y();
        const std::int64_t base = spec_.flatIndex(0, y, z);
        Eigen::Vector3d e = T_ * Eigen::Vector3d(spec_.min.x() + 0.5 * spec_.voxel_size.x(), vy, vz);
        for (int x = 0; x < spec_.dims.x(); ++x, e += step_x_) {
          const LabelRole r = role_[labels[base + x]];
          if (r == LabelRole::Ignore) continue;
          if (r == LabelRole::Drivable || r == LabelRole::NotDrivable) {
            if (!ground_here || e.z() > p_.z_max) continue;
            const int c = cellIndex(e.x(), e.y());
            if (c < 0) continue;
            float& g = ground_state_[c];
            g = std::max(g, r == LabelRole::Drivable ? 1.f : 0.f);  // drivable wins where a column has both
            continue;
          }
          if (!obstacles_here || e.z() < p_.z_min || e.z() > p_.z_max) continue;
          if (r == LabelRole::StaticObstacle || flow_.empty()) {
            mark(static_only_.data(), e.x(), e.y());
            continue;
          }
          moving(base + x, e);
        }
      }
    }
  }

  const RasterizerParams& p_;
  const OccupancyVolume& vol_;
  const VoxelGridSpec& spec_;
  const SE3& T_;
  const Eigen::Matrix3d R_;
  const Eigen::Matrix2d R2_;
  const BevGridSpec& grid_;
  BevLayers& out_;
  const std::array<LabelRole, 256> role_;
  const std::vector<Eigen::Vector2f> no_flow_;
  const std::vector<Eigen::Vector2f>& flow_;
  const double inv_res_;
  std::vector<float> ground_state_;  // per cell: -1 unknown, 0 not drivable, 1 drivable
  std::vector<float> static_only_;
  bool upright_ = false, single_point_ = false;
  std::array<Eigen::Vector2d, 4> offsets_;
  Eigen::Vector3d step_x_;
};

class OccupancyRasterizer : public Rasterizer {
 public:
  explicit OccupancyRasterizer(RasterizerParams p) : p_(std::move(p)) {
    if (p_.classes == "all") p_.classes = "full";
  }
  std::string name() const override { return "occupancy"; }
  std::optional<EstimatePart> reads() const override { return EstimatePart::occupancy; }

  BevLayers rasterize(const SceneEstimate& scene, const BevGridSpec& grid) const override {
    if (!scene.occupancy) throw std::invalid_argument("occupancy rasterizer: the scene estimate has no occupancy volume");
    BevLayers out = BevLayers::empty(grid, p_.steps, p_.dt);
    applyMap(scene, out);
    OccupancySqueeze(p_, *scene.occupancy, scene.ego_from_occupancy, out).run();
    return out;
  }

 private:
  RasterizerParams p_;
};

class SegmentationRasterizer : public Rasterizer {
 public:
  explicit SegmentationRasterizer(RasterizerParams p) : p_(std::move(p)) {}
  std::string name() const override { return "segmentation"; }
  std::optional<EstimatePart> reads() const override { return EstimatePart::segmentation; }
  BevLayers rasterize(const SceneEstimate& scene, const BevGridSpec& grid) const override {
    if (!scene.segmentation) {
      throw std::invalid_argument("segmentation rasterizer: the scene estimate has no BEV segmentation");
    }
    const BevSegmentation& seg = *scene.segmentation;
    if (seg.grid.nx != grid.nx || seg.grid.ny != grid.ny || seg.grid.resolution != grid.resolution ||
        seg.grid.min_x != grid.min_x || seg.grid.min_y != grid.min_y) {
      throw std::invalid_argument("segmentation rasterizer: the segmentation is on another BEV grid than the planner's");
    }
    const auto cells = static_cast<std::size_t>(grid.numCells());
    if (seg.obstacle.size() != cells * seg.steps) {
      throw std::invalid_argument("segmentation rasterizer: obstacle has " + std::to_string(seg.obstacle.size()) +
                                  " values, expected steps x cells = " + std::to_string(cells * seg.steps));
    }
    BevLayers out = BevLayers::empty(grid, p_.steps, p_.dt);
    applyMap(scene, out);
    for (int k = 0; k < p_.steps; ++k) {
      // The segmentation's own time step nearest to t = k dt (its last one beyond its horizon).
      const int src = std::clamp(static_cast<int>(std::lround(k * p_.dt / seg.dt)), 0, seg.steps - 1);
      std::copy_n(seg.obstacle.begin() + src * cells, cells, out.obstacleLayer(k));
    }
    if (seg.drivable) out.drivable = *seg.drivable;
    if (seg.lane_divider) out.lane_divider = *seg.lane_divider;
    return out;
  }

 private:
  RasterizerParams p_;
};

}  // namespace

Registry<RasterizerFactory>& rasterizerRegistry() {
  static Registry<RasterizerFactory> registry("rasterizer");
  return registry;
}

void registerBuiltinRasterizers() {
  auto& r = rasterizerRegistry();
  r.add("boxes", [](const RasterizerParams& p) { return std::make_unique<BoxesRasterizer>(p); });
  r.add("occupancy", [](const RasterizerParams& p) { return std::make_unique<OccupancyRasterizer>(p); });
  r.add("segmentation", [](const RasterizerParams& p) { return std::make_unique<SegmentationRasterizer>(p); });
}

std::unique_ptr<Rasterizer> makeRasterizer(const std::string& name, const RasterizerParams& params) {
  registerBuiltinRasterizers();
  return rasterizerRegistry().get(name)(params);
}

std::vector<std::string> rasterizerNames() {
  registerBuiltinRasterizers();
  return rasterizerRegistry().names();
}

std::vector<std::string> rasterizerClassSubsets() { return {"vehicle_pedestrian", "vehicle", "all", "full"}; }

}  // namespace occloop
