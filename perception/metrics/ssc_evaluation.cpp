#include "perception/metrics/ssc_evaluation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "core/formats/occupancy_io.hpp"
#include "core/log/log.hpp"
#include "core/math/random.hpp"
#include "perception/metrics/irregular_objects.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

std::vector<OccupancyFrame> indexFrames(const fs::path& json) {
  const auto index = std::make_shared<OpenOccIndex>(readOpenOccIndex(json));
  std::vector<OccupancyFrame> frames;
  for (const auto& e : index->entries) {
    frames.push_back(
        {e.scene, e.sample_token, [json, index, e] { return readOpenOccV1Entry(json, *index, e); }});
  }
  return frames;
}

// <dir>/<scene>/<token>/labels.npz, scenes and tokens in name order.
std::vector<OccupancyFrame> folderFrames(const fs::path& dir) {
  std::map<std::pair<std::string, std::string>, fs::path> found;
  for (const auto& scene : fs::directory_iterator(dir)) {
    if (!scene.is_directory()) continue;
    for (const auto& sample : fs::directory_iterator(scene.path())) {
      const fs::path file = sample.path() / "labels.npz";
      if (sample.is_directory() && fs::is_regular_file(file)) {
        found[{scene.path().filename().string(), sample.path().filename().string()}] = file;
      }
    }
  }
  std::vector<OccupancyFrame> frames;
  for (const auto& [key, file] : found) {
    frames.push_back({key.first, key.second, [file] { return readOccupancyFile(file); }});
  }
  return frames;
}

const char* kSourceForms = "an OpenOcc v1 index .json, or a folder of <scene>/<sample_token>/labels.npz";

OccupancyVolume inScheme(const OccupancyVolume& v, ClassScheme scheme, std::int64_t* others) {
  if (v.scheme() == scheme) return v;
  std::int64_t unmapped = 0;
  OccupancyVolume out = v.withScheme(scheme, &unmapped);
  *others += unmapped;
  return out;
}

// RayIoU and (where the frame has lidarseg labels) the LiDAR segmentation of one frame, from its
// sample in the dataset; volumes in the LiDAR frame get the rays and points in that frame.
void addDatasetMetrics(SscEvaluation& e, const nuscenes::Dataset& ds, const std::string& token,
                       const OccupancyVolume& gt, const OccupancyVolume& pred) {
  const auto index = ds.sampleIndex(nuscenes::Token::fromString(token));
  if (!index) throw std::invalid_argument("sample " + token + ": not in the dataset " + ds.dataroot().string());
  const nuscenes::Sample& sample = ds.tables().sample[*index];
  const nuscenes::SampleData* lidar = ds.sampleDataOf(sample, "LIDAR_TOP");
  if (!lidar) throw std::invalid_argument("sample " + token + ": no LIDAR_TOP key frame");
  std::vector<SE3> global_from_lidar;
  for (const nuscenes::Sample* s : ds.samplesOf(ds.sceneOf(sample))) {
    if (const nuscenes::SampleData* sd = ds.sampleDataOf(*s, "LIDAR_TOP")) global_from_lidar.push_back(ds.globalFromSensor(*sd));
  }
  const SE3 ego_from_lidar = ds.egoFromSensor(*lidar);
  const SE3 volume_from_ego = gt.frame() == VolumeFrame::Lidar ? ego_from_lidar.inverse() : SE3();
  std::vector<Eigen::Vector3d> origins, directions;
  for (const auto& o : rayIoUOrigins(global_from_lidar, ds.globalFromEgo(*lidar))) origins.push_back(volume_from_ego * o);
  for (const auto& d : rayIoUDirections()) directions.push_back(volume_from_ego.rotation() * d);
  if (!e.rays) e.rays.emplace(gt.scheme());
  e.rays->add(gt, pred, origins, directions);
  const auto labels = ds.loadLidarseg(*lidar);
  if (!labels) return;
  if (!e.lidarseg) e.lidarseg.emplace();
  Eigen::Matrix3Xf points = ds.loadLidar(*lidar).xyz;
  if (gt.frame() != VolumeFrame::Lidar) points = ego_from_lidar.transformPoints(points.cast<double>()).cast<float>();
  e.lidarseg->add(points, *labels, pred.scheme() == ClassScheme::OpenOcc ? pred : pred.withScheme(ClassScheme::OpenOcc));
  ++e.lidarseg_frames;
}

void addFlow(FlowEndPointError& f, const OccupancyVolume& pred, const OccupancyVolume& gt) {
  if (!pred.hasFlow() || !gt.hasFlow()) return;
  const bool masked = gt.hasCameraMask();
  for (std::size_t i = 0; i < gt.labels().size(); ++i) {
    if (masked && gt.cameraMask()[i] == 0) continue;
    if (!isForegroundLabel(gt.scheme(), gt.labels()[i]) || !isForegroundLabel(pred.scheme(), pred.labels()[i])) continue;
    f.sum += double((pred.flow()[i] - gt.flow()[i]).norm());
    ++f.voxels;
  }
}

// The boxes of the frame's sample voxelized on the ground truth's grid, added to their matrices.
void addBoxes(SscEvaluation& e, const nuscenes::Dataset& ds, const SscBoxes& boxes, const std::string& token,
              const OccupancyVolume& gt) {
  const auto index = ds.sampleIndex(nuscenes::Token::fromString(token));
  if (!index) throw std::invalid_argument("sample " + token + ": not in the dataset " + ds.dataroot().string());
  const nuscenes::SampleData* lidar = ds.sampleDataOf(ds.tables().sample[*index], "LIDAR_TOP");
  if (!lidar) throw std::invalid_argument("sample " + token + ": no LIDAR_TOP key frame");
  const SE3 global_from_volume = gt.frame() == VolumeFrame::Lidar ? ds.globalFromSensor(*lidar) : ds.globalFromEgo(*lidar);
  std::int64_t no_others = 0;  // boxes are OpenOcc classes: none is Occ3D's "others"
  const OccupancyVolume voxels = inScheme(voxelizeBoxes(boxes.boxes.at(token), global_from_volume.inverse(), gt.spec(),
                                                        gt.frame(), boxes.min_score),
                                          gt.scheme(), &no_others);
  if (!e.boxes_camera_mask) {
    e.boxes_camera_mask.emplace(gt.scheme());
    e.boxes_all_voxels.emplace(gt.scheme());
  }
  e.boxes_camera_mask->add(voxels, gt, true);
  e.boxes_all_voxels->add(voxels, gt, false);
}

void addFrame(SscEvaluation& e, const OccupancyFrame& gt_frame, const OccupancyFrame& pred_frame,
              const nuscenes::Dataset* dataset, const SscBoxes* boxes) {
  const ClassScheme scheme = sscConventionScheme(e.convention);
  const OccupancyVolume gt = inScheme(gt_frame.load(), scheme, &e.others_to_free);
  const OccupancyVolume pred = inScheme(pred_frame.load(), scheme, &e.others_to_free);
  if (!pred.spec().sameGrid(gt.spec()) || pred.frame() != gt.frame()) {
    throw std::invalid_argument(
        fmt::format("sample {}: the prediction is on {} ({} frame), the ground truth on {} "
                    "({} frame)",
                    gt_frame.sample_token, pred.spec().describe(), toString(pred.frame()),
                    gt.spec().describe(), toString(gt.frame())));
  }
  e.camera_mask.add(pred, gt, true);
  e.all_voxels.add(pred, gt, false);
  e.per_scene.try_emplace(gt_frame.scene, sscConventionScheme(e.convention)).first->second.add(pred, gt, true);
  addFlow(e.flow, pred, gt);
  ++e.frames;
  if (dataset) addDatasetMetrics(e, *dataset, gt_frame.sample_token, gt, pred);
  if (boxes) addBoxes(e, *dataset, *boxes, gt_frame.sample_token, gt);
}

double percent(double v) { return std::isnan(v) ? v : 100.0 * v; }

std::string cell(double v) { return std::isnan(v) ? std::string("nan") : fmt::format("{:.2f}", 100.0 * v); }

std::string_view className(ClassScheme scheme, int label) {
  return scheme == ClassScheme::OpenOcc ? openocc::kNames[label] : occ3d::kNames[label];
}

std::string interval(const std::array<double, 2>& ci) { return fmt::format("[{}, {}]", cell(ci[0]), cell(ci[1])); }

// The irregular-object study: the boxes' and the prediction's IoU of truck, trailer and
// construction vehicle, with the camera mask and on all voxels.
struct IrregularRow {
  const char* what;
  const char* voxels;
  IrregularObjectScores s;
};
std::vector<IrregularRow> irregularRows(const SscEvaluation& e) {
  const std::string& c = e.convention;
  return {{"boxes", "camera_mask", irregularObjectScores(*e.boxes_camera_mask, c)},
          {"prediction", "camera_mask", irregularObjectScores(e.camera_mask, c)},
          {"boxes", "all_voxels", irregularObjectScores(*e.boxes_all_voxels, c)},
          {"prediction", "all_voxels", irregularObjectScores(e.all_voxels, c)}};
}

nlohmann::ordered_json irregularObjectsJson(const SscEvaluation& e) {
  nlohmann::ordered_json j = {{"boxes", e.boxes_source}};
  for (const IrregularRow& r : irregularRows(e)) {
    j[r.voxels][r.what] = {{"truck", percent(r.s.iou[0])}, {"trailer", percent(r.s.iou[1])},
                           {"construction_vehicle", percent(r.s.iou[2])}, {"miou", percent(r.s.miou)},
                           {"car_for_reference", percent(r.s.car)}};
  }
  return j;
}

std::string irregularObjectsMarkdown(const SscEvaluation& e) {
  std::string md = fmt::format("\n## Irregular objects (the OccNet paper's table)\n\nBoxes: {}, voxelized on the ground "
                               "truth's grid (a voxel whose centre lies in a box); car, a regular object, for reference.\n\n| | voxels | "
                               "truck | trailer | construction_vehicle | mIoU | car |\n|---|---|---|---|---|---|---|\n",
                               e.boxes_source);
  for (const IrregularRow& r : irregularRows(e)) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.what, r.voxels, cell(r.s.iou[0]), cell(r.s.iou[1]),
                      cell(r.s.iou[2]), cell(r.s.miou), cell(r.s.car));
  }
  return md;
}

// The intervals over scenes and each scene's numbers.
std::string sceneMarkdown(const SscEvaluation& e) {
  const SscSceneIntervals ci = sceneIntervals(e);
  std::string md = fmt::format("\n## Over scenes (camera mask)\n\n95% intervals over the {} scenes ({} scene-bootstrap "
                               "resamples): mIoU {}, foreground mIoU {}, IoU_geo {}.\n\n| scene | voxels | mIoU | "
                               "foreground mIoU | IoU_geo |\n|---|---|---|---|---|\n",
                               ci.scenes, ci.resamples, interval(ci.miou), interval(ci.foreground_miou), interval(ci.iou_geo));
  for (const auto& [scene, c] : e.per_scene) {
    md += fmt::format("| {} | {} | {} | {} | {} |\n", scene, c.voxelsCounted(), cell(c.meanIoU(e.convention)),
                      cell(c.foregroundMeanIoU(e.convention)), cell(c.geometricIoU()));
  }
  return md;
}

// RayIoU and the LiDAR segmentation, where the evaluation had the dataset.
std::string datasetMetricsMarkdown(const SscEvaluation& e) {
  std::string md;
  if (e.rays) {
    const RayIoUAccumulator& r = *e.rays;
    md += fmt::format("\n## RayIoU ({} rays scored)\n\n| | 1 m | 2 m | 4 m |\n|---|---|---|---|\n", r.rays());
    md += fmt::format("| RayIoU | {} | {} | {} |\n", cell(r.rayIoU(0)), cell(r.rayIoU(1)), cell(r.rayIoU(2)));
    for (int c = 0; c < r.classes(); ++c) {
      md += fmt::format("| {} | {} | {} | {} |\n", className(r.scheme(), c), cell(r.iou(0, c)), cell(r.iou(1, c)), cell(r.iou(2, c)));
    }
    md += fmt::format("\nRayIoU {} (SparseOcc's ray_metrics: the nanmean over thresholds and classes; a class absent "
                      "from both is left out).\n", cell(r.rayIoU()));
  }
  if (e.lidarseg) {
    const LidarSegFromOccupancy& l = *e.lidarseg;
    md += fmt::format("\n## Occupancy -> LiDAR segmentation ({} frames, {} points; {} on predicted-free voxels and {} "
                      "outside the grid left out)\n\n| class | IoU |\n|---|---|\n", e.lidarseg_frames, l.scored(),
                      l.predictedFree(), l.outside());
    md += fmt::format("| mIoU | {} |\n", cell(l.meanIoU()));
    for (int c = 0; c < LidarSegFromOccupancy::kClasses; ++c) md += fmt::format("| {} | {} |\n", openocc::kNames[c], cell(l.iou(c)));
    md += "\nOccNet's occupancy2lidarseg: each point takes its voxel's class; IoU = TP / (TP + FP + FN + 1e-6), the mean "
          "over the 16 classes.\n";
  }
  return md;
}

std::array<double, 2> nanInterval() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan};
}

// The 2.5 % and 97.5 % quantiles of bootstrap draws; NaN (an occ3d mean of nothing) sorts last.
std::array<double, 2> centralInterval(std::vector<double>& draws) {
  std::sort(draws.begin(), draws.end(), [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
  const double last = static_cast<double>(draws.size() - 1);
  return {draws[static_cast<std::size_t>(0.025 * last)], draws[static_cast<std::size_t>(0.975 * last)]};
}

// `resamples` draws of `scenes` scene indices with replacement, from one generator seeded by `seed`.
std::vector<std::vector<std::size_t>> sceneDraws(std::size_t scenes, int resamples, std::uint64_t seed) {
  Random rng(seed);
  std::vector<std::vector<std::size_t>> draws(static_cast<std::size_t>(resamples), std::vector<std::size_t>(scenes));
  for (auto& draw : draws) {
    for (auto& i : draw) i = rng.next() % scenes;
  }
  return draws;
}

void requireSameScenes(const SscEvaluation& a, const SscEvaluation& b) {
  if (a.convention != b.convention) {
    throw std::invalid_argument("occupancy comparison: conventions " + a.convention + " and " + b.convention);
  }
  for (const auto& [one, other] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    for (const auto& [scene, c] : one->per_scene) {
      if (!other->per_scene.count(scene)) {
        throw std::invalid_argument("occupancy comparison: scene " + scene + " is in one evaluation, not the other");
      }
    }
  }
}

}  // namespace

std::vector<OccupancyFrame> listOccupancyFrames(const fs::path& source) {
  if (fs::is_regular_file(source) && source.extension() == ".json") return indexFrames(source);
  if (fs::is_directory(source)) {
    auto frames = folderFrames(source);
    if (!frames.empty()) return frames;
    throw std::invalid_argument(source.string() + ": no <scene>/<sample_token>/labels.npz below it (give " +
                                kSourceForms + ")");
  }
  throw std::invalid_argument(source.string() + ": not found or not " + kSourceForms);
}

SscEvaluation evaluateSsc(const fs::path& ground_truth, const fs::path& prediction,
                          const std::string& convention, const nuscenes::Dataset* dataset, const SscBoxes* boxes) {
  if (boxes && !dataset) throw std::invalid_argument("boxes need the frames' dataset (their poses)");
  SscEvaluation e(convention);
  if (boxes) e.boxes_source = boxes->source;
  const auto gt = listOccupancyFrames(ground_truth);
  const auto pred = listOccupancyFrames(prediction);
  std::map<std::string, std::size_t> pred_of;
  for (std::size_t i = 0; i < pred.size(); ++i) pred_of[pred[i].sample_token] = i;
  std::vector<std::string> missing;
  for (const auto& f : gt) {
    if (!pred_of.count(f.sample_token)) missing.push_back(f.sample_token);
  }
  if (!missing.empty()) {
    throw std::invalid_argument(
        fmt::format("{}: no prediction for {} of the {} ground-truth samples (first: {})",
                    prediction.string(), missing.size(), gt.size(), missing.front()));
  }
  Progress progress("eval-occ", static_cast<std::int64_t>(gt.size()));
  for (const auto& f : gt) {
    addFrame(e, f, pred[pred_of.at(f.sample_token)], dataset, boxes);
    progress.advance();
  }
  progress.finish();
  return e;
}

double FlowEndPointError::mean() const {
  return voxels == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / double(voxels);
}

SscSceneIntervals sceneIntervals(const SscEvaluation& e, int resamples, std::uint64_t seed) {
  SscSceneIntervals out;
  out.scenes = e.per_scene.size();
  out.resamples = resamples;
  out.miou = out.foreground_miou = out.iou_geo = nanInterval();
  if (out.scenes < 2 || resamples <= 0) return out;
  std::vector<const OccupancyConfusion*> scenes;
  for (const auto& [name, c] : e.per_scene) scenes.push_back(&c);
  std::vector<double> miou, fg, geo;
  for (const auto& draw : sceneDraws(scenes.size(), resamples, seed)) {
    OccupancyConfusion sum(sscConventionScheme(e.convention));
    for (const std::size_t i : draw) sum += *scenes[i];
    miou.push_back(sum.meanIoU(e.convention));
    fg.push_back(sum.foregroundMeanIoU(e.convention));
    geo.push_back(sum.geometricIoU());
  }
  out.miou = centralInterval(miou);
  out.foreground_miou = centralInterval(fg);
  out.iou_geo = centralInterval(geo);
  return out;
}

SscPairedComparison comparePaired(const SscEvaluation& a, const SscEvaluation& b, int resamples, std::uint64_t seed) {
  requireSameScenes(a, b);
  const std::string& conv = a.convention;
  SscPairedComparison out;
  out.miou = a.camera_mask.meanIoU(conv) - b.camera_mask.meanIoU(conv);
  out.foreground_miou = a.camera_mask.foregroundMeanIoU(conv) - b.camera_mask.foregroundMeanIoU(conv);
  out.iou_geo = a.camera_mask.geometricIoU() - b.camera_mask.geometricIoU();
  out.scenes = a.per_scene.size();
  out.resamples = resamples;
  out.seed = seed;
  std::vector<std::pair<const OccupancyConfusion*, const OccupancyConfusion*>> scenes;
  for (const auto& [name, c] : a.per_scene) {
    const OccupancyConfusion& other = b.per_scene.at(name);
    scenes.emplace_back(&c, &other);
    out.miou_higher += c.meanIoU(conv) > other.meanIoU(conv) ? 1 : 0;
    out.iou_geo_higher += c.geometricIoU() > other.geometricIoU() ? 1 : 0;
  }
  out.miou_ci = out.foreground_miou_ci = out.iou_geo_ci = nanInterval();
  if (out.scenes < 2 || resamples <= 0) return out;
  std::vector<double> miou, fg, geo;
  for (const auto& draw : sceneDraws(scenes.size(), resamples, seed)) {
    OccupancyConfusion sum_a(sscConventionScheme(conv)), sum_b(sscConventionScheme(conv));
    for (const std::size_t i : draw) {
      const auto& [sa, sb] = scenes[i];
      sum_a += *sa;
      sum_b += *sb;
    }
    miou.push_back(sum_a.meanIoU(conv) - sum_b.meanIoU(conv));
    fg.push_back(sum_a.foregroundMeanIoU(conv) - sum_b.foregroundMeanIoU(conv));
    geo.push_back(sum_a.geometricIoU() - sum_b.geometricIoU());
  }
  out.miou_ci = centralInterval(miou);
  out.foreground_miou_ci = centralInterval(fg);
  out.iou_geo_ci = centralInterval(geo);
  return out;
}

nlohmann::ordered_json toJson(const SscPairedComparison& c) {
  const auto pair = [](const std::array<double, 2>& v) { return nlohmann::ordered_json{percent(v[0]), percent(v[1])}; };
  return {{"scenes", c.scenes}, {"resamples", c.resamples}, {"seed", c.seed},
          {"miou_difference", percent(c.miou)}, {"miou_interval", pair(c.miou_ci)},
          {"foreground_miou_difference", percent(c.foreground_miou)}, {"foreground_miou_interval", pair(c.foreground_miou_ci)},
          {"iou_geo_difference", percent(c.iou_geo)}, {"iou_geo_interval", pair(c.iou_geo_ci)},
          {"scenes_miou_higher", c.miou_higher}, {"scenes_iou_geo_higher", c.iou_geo_higher}};
}

std::string toMarkdown(const SscPairedComparison& c, const std::string& against) {
  std::string md = fmt::format("\n## Against {} (camera mask, paired by scene)\n\n| | this - that | 95% interval | "
                               "scenes where this is higher |\n|---|---|---|---|\n", against);
  md += fmt::format("| mIoU | {} | {} | {} of {} |\n", cell(c.miou), interval(c.miou_ci), c.miou_higher, c.scenes);
  md += fmt::format("| foreground mIoU | {} | {} | |\n", cell(c.foreground_miou), interval(c.foreground_miou_ci));
  md += fmt::format("| IoU_geo | {} | {} | {} of {} |\n", cell(c.iou_geo), interval(c.iou_geo_ci), c.iou_geo_higher, c.scenes);
  md += fmt::format("\nThe interval: {} draws of the {} scenes with replacement (seed {}), both predictions' matrices summed "
                    "over the same draw; an interval that excludes 0 says the difference exceeds the scenes' spread.\n",
                    c.resamples, c.scenes, c.seed);
  return md;
}

nlohmann::ordered_json toJson(const SscEvaluation& e) {
  nlohmann::ordered_json j;
  j["convention"] = e.convention;
  j["frames"] = e.frames;
  j["others_to_free"] = e.others_to_free;
  for (const auto& [key, c] :
       {std::pair{"camera_mask", &e.camera_mask}, std::pair{"all_voxels", &e.all_voxels}}) {
    nlohmann::ordered_json m;
    m["voxels"] = c->voxelsCounted();
    m["miou"] = percent(c->meanIoU(e.convention));
    m["foreground_miou"] = percent(c->foregroundMeanIoU(e.convention));
    m["iou_geo"] = percent(c->geometricIoU());
    m["relative_density"] = c->relativeDensity();
    nlohmann::ordered_json per_class;
    for (int l : c->averagedLabels(e.convention))
      per_class[std::string(className(c->scheme(), l))] = percent(c->iou(l, e.convention));
    m["per_class_iou"] = per_class;
    j[key] = m;
  }
  if (e.flow.voxels > 0) j["flow_epe"] = {{"voxels", e.flow.voxels}, {"mean_m_per_s", e.flow.mean()}};
  if (e.boxes_camera_mask) j["irregular_objects"] = irregularObjectsJson(e);
  const SscSceneIntervals ci = sceneIntervals(e);
  const auto pair = [](const std::array<double, 2>& v) { return nlohmann::ordered_json{percent(v[0]), percent(v[1])}; };
  j["camera_mask"]["intervals_over_scenes"] = {{"scenes", ci.scenes}, {"resamples", ci.resamples}, {"miou", pair(ci.miou)},
                                               {"foreground_miou", pair(ci.foreground_miou)}, {"iou_geo", pair(ci.iou_geo)}};
  for (const auto& [scene, c] : e.per_scene) {
    j["camera_mask"]["per_scene"][scene] = {{"voxels", c.voxelsCounted()}, {"miou", percent(c.meanIoU(e.convention))},
                                            {"foreground_miou", percent(c.foregroundMeanIoU(e.convention))},
                                            {"iou_geo", percent(c.geometricIoU())}};
  }
  if (e.rays) {
    const RayIoUAccumulator& r = *e.rays;
    nlohmann::ordered_json rays = {{"rays", r.rays()}, {"rayiou", percent(r.rayIoU())}};
    for (std::size_t t = 0; t < kRayIoUThresholds.size(); ++t) rays[fmt::format("rayiou_{:.0f}m", kRayIoUThresholds[t])] = percent(r.rayIoU(t));
    for (int c = 0; c < r.classes(); ++c) {
      for (std::size_t t = 0; t < kRayIoUThresholds.size(); ++t) rays["per_class"][std::string(className(r.scheme(), c))].push_back(percent(r.iou(t, c)));
    }
    j["rayiou"] = rays;
  }
  if (e.lidarseg) {
    const LidarSegFromOccupancy& l = *e.lidarseg;
    nlohmann::ordered_json seg = {{"frames", e.lidarseg_frames}, {"points", l.scored()}, {"points_predicted_free", l.predictedFree()},
                                  {"points_outside", l.outside()}, {"miou", percent(l.meanIoU())}};
    for (int c = 0; c < LidarSegFromOccupancy::kClasses; ++c) seg["per_class_iou"][std::string(openocc::kNames[c])] = percent(l.iou(c));
    j["lidarseg"] = seg;
  }
  return j;
}

std::string toMarkdown(const SscEvaluation& e) {
  const OccupancyConfusion& m = e.camera_mask;
  const OccupancyConfusion& a = e.all_voxels;
  std::string md = fmt::format("# Occupancy metrics ({} convention, {} frames)\n\n", e.convention, e.frames);
  md += "| | camera mask | all voxels |\n|---|---|---|\n";
  md += fmt::format("| mIoU | {} | {} |\n", cell(m.meanIoU(e.convention)), cell(a.meanIoU(e.convention)));
  md += fmt::format("| foreground mIoU | {} | {} |\n", cell(m.foregroundMeanIoU(e.convention)),
                    cell(a.foregroundMeanIoU(e.convention)));
  md += fmt::format("| IoU_geo | {} | {} |\n", cell(m.geometricIoU()), cell(a.geometricIoU()));
  md += fmt::format("| relative density (predicted / true occupied) | {:.3f} | {:.3f} |\n", m.relativeDensity(),
                    a.relativeDensity());
  for (int l : m.averagedLabels(e.convention)) {
    md += fmt::format("| {} | {} | {} |\n", className(m.scheme(), l), cell(m.iou(l, e.convention)),
                      cell(a.iou(l, e.convention)));
  }
  md +=
      e.convention == "openocc"
          ? "\nOccNet's SSCMetrics: one confusion matrix over all frames; IoU = TP / (TP + FP + FN + 1e-6); "
            "mIoU "
            "the mean over the 16 classes, a class absent from both counting as 0; foreground: classes 0-9.\n"
          : "\nOcc3D's Metric_mIoU: one confusion matrix over all frames; IoU = TP / (TP + FP + FN), nan for "
            "a "
            "class absent from both; mIoU the nanmean over labels 0-16 (others included); IoU_geo is not "
            "part of "
            "Occ3D's code (the openocc formula on Occ3D labels).\n";
  if (e.others_to_free > 0) {
    md += fmt::format("{} voxels of Occ3D class 'others' have no OpenOcc class and were counted as free.\n",
                      e.others_to_free);
  }
  if (e.boxes_camera_mask) md += irregularObjectsMarkdown(e);
  if (e.flow.voxels > 0) {
    md += fmt::format("Flow end-point error: {:.3f} m/s over {} foreground voxels that both label foreground.\n",
                      e.flow.mean(), e.flow.voxels);
  }
  return md + sceneMarkdown(e) + datasetMetricsMarkdown(e);
}

}  // namespace occloop
