#include "perception/sources/perception_source.hpp"

#include "perception/sources/prediction_sources.hpp"

#include <algorithm>
#include <stdexcept>

namespace occloop {
namespace {

class GtBoxes : public PerceptionSource {
 public:
  std::string name() const override { return "gt_boxes"; }
  SceneEstimate estimate(const Observation& o) const override {
    SceneEstimate s;
    s.boxes = o.gt_boxes;
    s.map = o.map;
    return s;
  }
};

class GtOccupancy : public PerceptionSource {
 public:
  std::string name() const override { return "gt_occupancy"; }
  bool readsOccupancy() const override { return true; }
  SceneEstimate estimate(const Observation& o) const override {
    require(o);
    SceneEstimate s;
    s.occupancy = o.gt_occupancy;
    s.ego_from_occupancy = o.ego_from_occupancy;
    s.map = o.map;
    return s;
  }
  SceneEstimate estimateTaking(Observation& o) const override {
    require(o);
    SceneEstimate s;
    s.occupancy = std::move(o.gt_occupancy);
    o.gt_occupancy.reset();
    s.ego_from_occupancy = o.ego_from_occupancy;
    s.map = o.map;
    return s;
  }

 private:
  static void require(const Observation& o) {
    if (!o.gt_occupancy) {
      throw std::invalid_argument("gt_occupancy: sample " + o.sample_token + " has no ground-truth occupancy");
    }
  }
};

// BEV segmentation as ST-P3 consumes it: vehicle and pedestrian boxes per future step, plus the map.
class GtSegmentation : public PerceptionSource {
 public:
  std::string name() const override { return "gt_segmentation"; }
  SceneEstimate estimate(const Observation& o) const override {
    SceneEstimate s;
    BevSegmentation seg;
    const auto cells = static_cast<std::size_t>(seg.grid.numCells());
    seg.obstacle.assign(cells * seg.steps, 0.f);
    for (const Box3D& b : o.gt_boxes) {
      const bool vehicle = b.category.rfind("vehicle.", 0) == 0, pedestrian = b.category.rfind("human.pedestrian.", 0) == 0;
      if (!vehicle && !pedestrian) continue;
      const Eigen::Vector3d v = b.hasVelocity() ? b.velocity : Eigen::Vector3d::Zero();
      for (int k = 0; k < seg.steps; ++k) {
        Box3D moved = b;
        moved.center += v * (k * seg.dt);
        const auto c = moved.bevCorners();
        // Fill the cells whose centres lie in the footprint.
        const Eigen::Vector2d lo = c.rowwise().minCoeff(), hi = c.rowwise().maxCoeff();
        const BevGridSpec& g = seg.grid;
        const int i0 = std::max(0, static_cast<int>((lo.x() - g.min_x) / g.resolution));
        const int i1 = std::min(g.nx - 1, static_cast<int>((hi.x() - g.min_x) / g.resolution));
        const int j0 = std::max(0, static_cast<int>((lo.y() - g.min_y) / g.resolution));
        const int j1 = std::min(g.ny - 1, static_cast<int>((hi.y() - g.min_y) / g.resolution));
        for (int j = j0; j <= j1; ++j) {
          for (int i = i0; i <= i1; ++i) {
            const Eigen::Vector2d p = g.centerOf(i, j);
            if (moved.contains(Eigen::Vector3d(p.x(), p.y(), moved.center.z()))) {
              seg.obstacle[k * cells + g.flatIndex(i, j)] = 1.f;
            }
          }
        }
      }
    }
    if (o.map) {
      seg.drivable = o.map->drivable;
      seg.lane_divider = o.map->lane_divider;
    }
    s.segmentation = std::move(seg);
    return s;
  }
};

}  // namespace

Registry<PerceptionSourceFactory>& perceptionSourceRegistry() {
  static Registry<PerceptionSourceFactory> registry("perception source");
  return registry;
}

void registerBuiltinPerceptionSources() {
  auto& r = perceptionSourceRegistry();
  r.add("gt_boxes", [](const SourceOptions&) { return std::make_unique<GtBoxes>(); });
  r.add("gt_occupancy", [](const SourceOptions&) { return std::make_unique<GtOccupancy>(); });
  r.add("gt_segmentation", [](const SourceOptions&) { return std::make_unique<GtSegmentation>(); });
  r.add("pred_boxes", [](const SourceOptions& o) { return makePredictedBoxesSource(o); });
  r.add("pred_occupancy", [](const SourceOptions& o) { return makePredictedOccupancySource(o); });
}

std::unique_ptr<PerceptionSource> makePerceptionSource(const std::string& name, const SourceOptions& options) {
  registerBuiltinPerceptionSources();
  return perceptionSourceRegistry().get(name)(options);
}

std::vector<std::string> perceptionSourceNames() {
  registerBuiltinPerceptionSources();
  return perceptionSourceRegistry().names();
}

}  // namespace occloop
