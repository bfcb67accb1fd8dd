#include "sim/openloop/metric_ground_truth.hpp"

#include "core/config/horizon.hpp"

#include <algorithm>

namespace occloop {
namespace {

std::vector<float> layerOf(const BevLayers& b, int k) {
  return std::vector<float>(b.obstacleLayer(k), b.obstacleLayer(k) + b.cells());
}

RasterizerParams metricRaster(int steps, const std::string& classes) {
  RasterizerParams p;
  p.steps = steps;
  p.dt = Horizon::kStp3Dt;
  p.classes = classes;
  p.z_min = kBevObstacleZMin;
  p.z_max = kBevObstacleZMax;
  return p;
}

// Vehicle + pedestrian (or vehicle) boxes of every future step, held still, in the ego and in the
// LiDAR frame.
void addBoxObstacles(const OpenLoopSample& s, const std::string& classes, OpenLoopMetricInput& in) {
  const auto raster = makeRasterizer("boxes", metricRaster(1, classes));
  const SE3 lidar_from_ego = s.observation.ego_from_lidar.inverse();
  for (const auto& boxes : s.future_boxes) {
    SceneEstimate ego_frame, lidar_frame;
    for (const auto& b : boxes) {
      Box3D still = b;
      still.velocity = Eigen::Vector3d::Zero();
      ego_frame.boxes.push_back(still);
      lidar_frame.boxes.push_back(still.transformed(lidar_from_ego));
    }
    in.obstacles.push_back(layerOf(raster->rasterize(ego_frame, in.grid), 0));
    in.obstacles_lidar.push_back(layerOf(raster->rasterize(lidar_frame, in.grid), 0));
  }
}

// The exact volume's obstacles (full classes) moved by flow, one layer per future step.
std::vector<std::vector<float>> occupancyObstacles(const OpenLoopSample& s, const BevGridSpec& grid) {
  const auto raster = makeRasterizer("occupancy", metricRaster(7, "full"));
  SceneEstimate e;
  e.occupancy = s.observation.gt_occupancy;
  e.ego_from_occupancy = s.observation.ego_from_occupancy;
  const BevLayers b = raster->rasterize(e, grid);
  std::vector<std::vector<float>> layers;
  for (int k = 1; k <= static_cast<int>(s.gt_future.size()); ++k) layers.push_back(layerOf(b, std::min(k, b.steps - 1)));
  return layers;
}

std::vector<int> flags(const std::vector<bool>& v) { return std::vector<int>(v.begin(), v.end()); }

std::vector<int> collisions(const OpenLoopMetricInput& in, const std::string& convention) {
  return flags(stepMetrics(in, convention).collision);
}

}  // namespace

std::vector<float> boxInvisibleCells(const std::vector<float>& occupancy, const std::vector<float>& boxes,
                                     const BevGridSpec& g) {
  std::vector<float> layer = occupancy;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      float& c = layer[g.flatIndex(i, j)];
      if (c < 0.5f) continue;
      for (int dj = -1; dj <= 1 && c > 0.f; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii >= 0 && jj >= 0 && ii < g.nx && jj < g.ny && boxes[g.flatIndex(ii, jj)] > 0.5f) {
            c = 0.f;
            break;
          }
        }
      }
    }
  }
  return layer;
}

MetricGroundTruth metricGroundTruth(const OpenLoopSample& s, const std::string& metric_classes) {
  MetricGroundTruth gt;
  gt.boxes.gt = s.gt_future;
  gt.boxes.ego_from_lidar = s.observation.ego_from_lidar;
  addBoxObstacles(s, metric_classes, gt.boxes);
  if (!s.observation.gt_occupancy) return gt;
  gt.has_occupancy = true;
  const std::vector<std::vector<float>> occ_layers = occupancyObstacles(s, gt.boxes.grid);
  gt.occupancy = gt.boxes;
  gt.occupancy.obstacles = occ_layers;
  gt.occupancy.obstacles_lidar.clear();
  gt.invisible = gt.boxes;
  gt.invisible.obstacles_lidar.clear();
  gt.invisible.obstacles.clear();
  const auto& box_layers = gt.boxes.obstacles;
  for (std::size_t k = 0; k < occ_layers.size(); ++k) {
    gt.invisible.obstacles.push_back(
        boxInvisibleCells(occ_layers[k], box_layers[std::min(k, box_layers.size() - 1)], gt.boxes.grid));
  }
  // Exposure: the expert's path, with a footprint grown by 2 m on every side, against those cells.
  OpenLoopMetricInput expert = gt.invisible;
  expert.plan = s.gt_future;
  EgoFootprint near;
  near.length += 4.0;
  near.width += 4.0;
  for (bool c : stepMetrics(expert, "any", near).gt_collides) gt.expert_exposed = gt.expert_exposed || c;
  return gt;
}

nlohmann::json scorePlan(MetricGroundTruth& gt, const Trajectory& plan) {
  gt.boxes.plan = gt.occupancy.plan = gt.invisible.plan = plan;
  const StepMetrics stp3 = stepMetrics(gt.boxes, "stp3");
  nlohmann::json j = {{"l2", stp3.l2},
                      {"col_stp3", flags(stp3.collision)},
                      {"col_stp3_point", flags(stp3.point_collision)},
                      {"col_stp3_exact", collisions(gt.boxes, "stp3_exact")},
                      {"col_uniad", collisions(gt.boxes, "uniad")},
                      {"col_any", collisions(gt.boxes, "any")}};
  if (gt.has_occupancy) {
    // The occupancy metrics take the exact box: ST-P3's truncated pattern, up to a cell off the
    // box, against roadside occupancy (poles, trees, walls) counts contacts the box does not have
    // (Bbox GT on the default set: 2.70% against 0.48% at 3 s).
    j["col_occ"] = collisions(gt.occupancy, "stp3_exact");
    j["col_invisible"] = collisions(gt.invisible, "stp3_exact");
    j["col_occ_any"] = collisions(gt.occupancy, "any");  // the rotated ego box against the exact occupancy
    j["exposed"] = gt.expert_exposed;
  }
  return j;
}

}  // namespace occloop
