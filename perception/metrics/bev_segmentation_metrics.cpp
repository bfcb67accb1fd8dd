#include "perception/metrics/bev_segmentation_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "core/classes/class_tables.hpp"
#include "core/formats/bev_segmentation_io.hpp"
#include "core/formats/file_io.hpp"
#include "core/log/log.hpp"
#include "perception/scene/map_raster.hpp"

namespace occloop {
namespace fs = std::filesystem;

void BevSegmentationConfusion::add(int layer, const std::vector<float>& predicted, const std::vector<float>& target) {
  if (predicted.size() != target.size()) throw std::invalid_argument("BevSegmentationConfusion: layer sizes differ");
  if (layer < 0) throw std::invalid_argument("BevSegmentationConfusion: negative layer");
  const auto l = static_cast<std::size_t>(layer);
  if (intersection_.size() <= l) intersection_.resize(l + 1, 0.0), union_.resize(l + 1, 0.0);
  double inter = 0.0, uni = 0.0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const bool p = predicted[i] >= kBevSegmentationThreshold, t = target[i] >= kBevSegmentationThreshold;
    inter += p && t;
    uni += p || t;
  }
  intersection_[l] += inter;
  union_[l] += uni;
}

std::vector<double> BevSegmentationConfusion::iou() const {
  std::vector<double> out;
  for (std::size_t l = 0; l < intersection_.size(); ++l) {
    out.push_back(union_[l] > 0 ? intersection_[l] / union_[l] : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

std::array<std::vector<float>, kBevSegmentationLayers> bevSegmentationLabels(const nuscenes::MapExpansion* map,
                                                                             const SE3& global_from_frame,
                                                                             const std::vector<Box3D>& boxes,
                                                                             const BevGridSpec& grid) {
  const auto cells = static_cast<std::size_t>(grid.numCells());
  std::array<std::vector<float>, kBevSegmentationLayers> layers;
  for (auto& l : layers) l.assign(cells, 0.f);
  if (map) {
    MapRaster m = rasterizeMap(*map, global_from_frame, grid);
    layers[0] = std::move(m.drivable);
    layers[1] = std::move(m.lane_divider);
  }
  for (const Box3D& b : boxes) {
    const bool vehicle = isVehicleCategory(b.category), pedestrian = isPedestrianCategory(b.category);
    if (!vehicle && !pedestrian) continue;
    const auto c = b.bevCorners();
    std::vector<Eigen::Vector2d> ring;
    for (int k = 0; k < 4; ++k) ring.emplace_back(c.col(k));
    fillPolygon(layers[vehicle ? 2 : 3], grid, ring, 1.f);
  }
  return layers;
}

BevSegmentationEvaluation evaluateBevSegmentation(const nuscenes::Dataset& ds, const fs::path& index_json) {
  const BevSegmentationIndex index = readBevSegmentationIndex(index_json);
  BevSegmentationEvaluation e;
  if (index.frame != "lidar" && index.frame != "ego") {
    throw FormatError(index_json.string() + ": frame '" + index.frame + "' is neither lidar nor ego");
  }
  for (const auto& name : bevSegmentationLayers()) {
    if (std::find(index.layers.begin(), index.layers.end(), name) != index.layers.end()) e.layers.push_back(name);
  }
  if (e.layers.empty()) throw FormatError(index_json.string() + ": none of the layers drivable_area, lane_divider, vehicle, pedestrian");
  std::map<std::string, nuscenes::MapExpansion> maps;
  std::set<std::string> warned;
  Progress progress("eval-occ segmentation", static_cast<std::int64_t>(index.samples.size()));
  for (const auto& [token, entry] : index.samples) {
    const auto at = ds.sampleIndex(nuscenes::Token::fromString(token));
    if (!at) throw std::invalid_argument(index_json.string() + ": sample " + token + " is not in the dataset");
    const nuscenes::Sample& sample = ds.tables().sample[*at];
    const nuscenes::SampleData* lidar = ds.sampleDataOf(sample, "LIDAR_TOP");
    if (!lidar) throw std::invalid_argument("sample " + token + ": no LIDAR_TOP key frame");
    const bool in_lidar = index.frame == "lidar";
    const SE3 global_from_frame = in_lidar ? ds.globalFromSensor(*lidar) : ds.globalFromEgo(*lidar);
    const std::string location = ds.log(ds.sceneOf(sample).log_token).location;
    const fs::path map_file = ds.dataroot() / "maps" / "expansion" / (location + ".json");
    if (!maps.count(location) && fs::exists(map_file)) maps.emplace(location, nuscenes::readMapExpansion(map_file));
    if (!maps.count(location) && warned.insert(location).second) {
      log().warn("eval-occ segmentation: no map expansion {}: drivable area and lane dividers are labelled empty there",
                 map_file.string());
    }
    const auto map = maps.find(location);
    const auto labels = bevSegmentationLabels(map == maps.end() ? nullptr : &map->second, global_from_frame,
                                              ds.boxes(sample, in_lidar ? nuscenes::BoxFrame::Sensor : nuscenes::BoxFrame::Ego, lidar),
                                              index.grid);
    const auto predicted = readBevSegmentationLayers(index_json, index, entry, e.layers);
    for (std::size_t l = 0; l < e.layers.size(); ++l) {
      const auto k = static_cast<std::size_t>(std::find(bevSegmentationLayers().begin(), bevSegmentationLayers().end(), e.layers[l]) -
                                              bevSegmentationLayers().begin());
      e.confusion.add(static_cast<int>(l), predicted[l], labels[k]);
    }
    ++e.frames;
    progress.advance();
  }
  progress.finish();
  return e;
}

nlohmann::ordered_json toJson(const BevSegmentationEvaluation& e) {
  nlohmann::ordered_json iou = nlohmann::ordered_json::object();
  const auto v = e.confusion.iou();
  for (std::size_t l = 0; l < e.layers.size(); ++l) {
    const double x = l < v.size() ? v[l] : std::numeric_limits<double>::quiet_NaN();
    iou[e.layers[l]] = std::isnan(x) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(100.0 * x);
  }
  return {{"frames", e.frames}, {"threshold", kBevSegmentationThreshold}, {"iou", iou}};
}

std::string toMarkdown(const BevSegmentationEvaluation& e) {
  std::string md = fmt::format("\n## BEV segmentation ({} frames)\n\n| layer | IoU |\n|---|---|\n", e.frames);
  const auto v = e.confusion.iou();
  for (std::size_t l = 0; l < e.layers.size(); ++l) {
    const double x = l < v.size() ? v[l] : std::numeric_limits<double>::quiet_NaN();
    md += fmt::format("| {} | {} |\n", e.layers[l], std::isnan(x) ? std::string("nan") : fmt::format("{:.2f}", 100.0 * x));
  }
  return md + "\nCells at probability >= 0.5 against the map's drivable area and lane dividers and the boxes' footprints; "
              "one intersection and union per layer over all frames; nan for a layer neither side has.\n";
}

}  // namespace occloop
