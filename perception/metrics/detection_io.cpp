#include "perception/metrics/detection_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"

namespace occloop {
namespace fs = std::filesystem;

const std::array<std::string_view, 8> kDetectionAttributes = {
    "pedestrian.moving", "pedestrian.sitting_lying_down", "pedestrian.standing", "cycle.with_rider",
    "cycle.without_rider", "vehicle.moving", "vehicle.parked", "vehicle.stopped"};

namespace {

constexpr double kMovingSpeed = 0.2;  // m/s, mmdetection3d's attribute rule
constexpr std::array<const char*, kNumTpMetrics> kTpShortNames = {"mATE", "mASE", "mAOE", "mAVE", "mAAE"};

bool knownAttribute(std::string_view a) {
  return a.empty() || std::find(kDetectionAttributes.begin(), kDetectionAttributes.end(), a) != kDetectionAttributes.end();
}

template <std::size_t N>
std::array<double, N> finiteNumbers(const nlohmann::ordered_json& d, const char* key, const std::string& where) {
  if (!d.contains(key) || !d[key].is_array() || d[key].size() != N) {
    throw std::runtime_error(where + ": '" + key + "' must be a list of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!d[key][i].is_number()) throw std::runtime_error(where + ": '" + key + "' must hold numbers");
    a[i] = d[key][i].get<double>();
    if (!std::isfinite(a[i])) throw std::runtime_error(where + ": '" + key + "' is not finite");
  }
  return a;
}

DetectionBox resultBox(const nlohmann::ordered_json& d, const std::string& token, const std::string& where) {
  DetectionBox b;
  const std::string own = d.value("sample_token", std::string());
  if (own != token) throw std::runtime_error(where + ": 'sample_token' is '" + own + "', not the key's " + token);
  b.sample_token = token;
  const auto t = finiteNumbers<3>(d, "translation", where);
  const auto s = finiteNumbers<3>(d, "size", where);
  const auto q = finiteNumbers<4>(d, "rotation", where);
  b.translation = {t[0], t[1], t[2]};
  b.size_wlh = {s[0], s[1], s[2]};
  b.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const auto& v = d.contains("velocity") ? d["velocity"] : nlohmann::ordered_json();
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
    throw std::runtime_error(where + ": 'velocity' must be a list of 2 numbers");
  }
  b.velocity = {v[0].get<double>(), v[1].get<double>()};
  const std::string name = d.value("detection_name", std::string());
  const auto c = detectionClassNamed(name);
  if (!c) throw std::runtime_error(where + ": unknown detection_name '" + name + "'");
  b.name = *c;
  if (d.contains("detection_score")) {  // the devkit's default: -1
    if (!d["detection_score"].is_number()) throw std::runtime_error(where + ": 'detection_score' must be a number");
    b.score = d["detection_score"].get<double>();
    if (std::isnan(b.score)) throw std::runtime_error(where + ": 'detection_score' is NaN");
  }
  if (!d.contains("attribute_name") || !d["attribute_name"].is_string()) {
    throw std::runtime_error(where + ": 'attribute_name' must be a string ('' for none)");
  }
  b.attribute = d["attribute_name"].get<std::string>();
  if (!knownAttribute(b.attribute)) throw std::runtime_error(where + ": unknown attribute_name '" + b.attribute + "'");
  b.num_pts = d.value("num_pts", -1);
  return b;
}

std::string number(double v, int digits = 4) { return std::isnan(v) ? "nan" : fmt::format("{:.{}f}", v, digits); }

}  // namespace

std::string_view detectionAttribute(DetectionClass c, double speed) {
  using D = DetectionClass;
  const bool vehicle = c == D::Car || c == D::ConstructionVehicle || c == D::Bus || c == D::Truck || c == D::Trailer;
  const bool cycle = c == D::Bicycle || c == D::Motorcycle;
  if (speed > kMovingSpeed) {
    if (vehicle) return "vehicle.moving";
    if (cycle) return "cycle.with_rider";
  } else {
    if (c == D::Pedestrian) return "pedestrian.standing";
    if (c == D::Bus) return "vehicle.stopped";
  }
  // mmdetection3d's DefaultAttribute.
  switch (c) {
    case D::Pedestrian: return "pedestrian.moving";
    case D::Bus: return "vehicle.moving";
    case D::Bicycle:
    case D::Motorcycle: return "cycle.without_rider";
    case D::Barrier:
    case D::TrafficCone: return "";
    default: return "vehicle.parked";
  }
}

DetectionGroundTruth loadDetectionGroundTruth(const nuscenes::Dataset& ds, const std::vector<std::string>& scenes) {
  const std::set<std::string> wanted(scenes.begin(), scenes.end());
  std::unordered_map<std::string, std::string> attribute_name;
  for (const auto& a : ds.tables().attribute) attribute_name[a.token.str()] = a.name;
  DetectionGroundTruth gt;
  for (const auto& s : ds.tables().sample) {
    if (!wanted.empty() && !wanted.count(ds.sceneOf(s).name)) continue;
    auto& boxes = gt.boxes[s.token.str()];
    for (const nuscenes::SampleAnnotation* ann : ds.annotationsOf(s)) {
      const Box3D box = ds.box(*ann);
      if (box.category == "static_object.bicycle_rack") gt.bike_racks[s.token.str()].push_back(box);
      const auto c = detectionClassOfCategory(box.category);
      if (!c) continue;
      if (ann->attribute_tokens.size() > 1) {
        throw nuscenes::DatasetError("sample_annotation " + ann->token.str() + ": more than one attribute (the detection evaluation allows one)");
      }
      DetectionBox b;
      b.sample_token = s.token.str();
      b.translation = box.center;
      b.size_wlh = {ann->size[0], ann->size[1], ann->size[2]};
      b.rotation = Eigen::Quaterniond(ann->rotation[0], ann->rotation[1], ann->rotation[2], ann->rotation[3]);
      b.velocity = box.velocity.head<2>();
      b.name = *c;
      if (!ann->attribute_tokens.empty()) {
        const auto it = attribute_name.find(ann->attribute_tokens[0].str());
        if (it == attribute_name.end()) {
          throw nuscenes::DatasetError("sample_annotation " + ann->token.str() + ": attribute token " +
                                       ann->attribute_tokens[0].str() + " is not in the attribute table");
        }
        b.attribute = it->second;
      }
      b.num_pts = ann->num_lidar_pts + ann->num_radar_pts;
      boxes.push_back(std::move(b));
    }
  }
  return gt;
}

EvalBoxes readDetectionResults(const fs::path& file, const DetectionEvalConfig& config) {
  if (!fs::exists(file)) throw std::runtime_error("detection results not found: " + file.string());
  requireRegularFileIfPresent(file);
  nlohmann::ordered_json j;
  try {
    std::ifstream in(file);
    j = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  if (!j.contains("results") || !j["results"].is_object()) {
    throw std::runtime_error(file.string() + ": no 'results' object (the nuScenes detection results format)");
  }
  if (!j.contains("meta") || !j["meta"].is_object()) throw std::runtime_error(file.string() + ": no 'meta' object");
  EvalBoxes boxes;
  for (const auto& [token, list] : j["results"].items()) {
    const std::string where = file.string() + ": results['" + token + "']";
    if (!list.is_array()) throw std::runtime_error(where + " is not a list");
    if (static_cast<int>(list.size()) > config.max_boxes_per_sample) {
      throw std::runtime_error(fmt::format("{}: {} boxes, at most {} per sample are allowed", where, list.size(),
                                           config.max_boxes_per_sample));
    }
    auto& out = boxes[token];
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(resultBox(list[i], token, fmt::format("{}[{}]", where, i)));
  }
  return boxes;
}

void addCenterDistance(const nuscenes::Dataset& ds, EvalBoxes& boxes) {
  for (const auto& token : boxes.sampleTokens()) {
    const auto index = ds.sampleIndex(nuscenes::Token::fromString(token));
    if (!index) throw std::runtime_error("detection eval: sample " + token + " is not in the dataset");
    const nuscenes::SampleData* lidar = ds.sampleDataOf(ds.tables().sample[*index], "LIDAR_TOP");
    if (!lidar) throw std::runtime_error("detection eval: sample " + token + " has no LIDAR_TOP key frame");
    const Eigen::Vector3d ego = ds.globalFromEgo(*lidar).translation();
    for (auto& b : boxes[token]) b.ego_dist = (b.translation - ego).head<2>().norm();
  }
}

DetectionMetrics evaluateDetectionResults(const nuscenes::Dataset& ds, const std::vector<std::string>& scenes,
                                          const fs::path& results, const DetectionEvalConfig& config) {
  DetectionGroundTruth gt = loadDetectionGroundTruth(ds, scenes);
  EvalBoxes pred = readDetectionResults(results, config);
  checkSameSamples(gt.boxes, pred, results.string());
  addCenterDistance(ds, gt.boxes);
  addCenterDistance(ds, pred);
  filterEvalBoxes(pred, config, gt.bike_racks);
  filterEvalBoxes(gt.boxes, config, gt.bike_racks);
  return evaluateDetections(gt.boxes, pred, config);
}

void writeDetectionResults(const fs::path& file, const EvalBoxes& boxes, const nlohmann::ordered_json& meta) {
  nlohmann::ordered_json results = nlohmann::ordered_json::object();
  for (const auto& token : boxes.sampleTokens()) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& b : boxes.at(token)) {
      if (!b.velocity.allFinite()) {  // the devkit cannot read a null velocity
        throw std::invalid_argument("writeDetectionResults: a box of sample " + token + " has no finite velocity");
      }
      const Eigen::Quaterniond& q = b.rotation;
      list.push_back({{"sample_token", token},
                      {"translation", {b.translation.x(), b.translation.y(), b.translation.z()}},
                      {"size", {b.size_wlh.x(), b.size_wlh.y(), b.size_wlh.z()}},
                      {"rotation", {q.w(), q.x(), q.y(), q.z()}},
                      {"velocity", {b.velocity.x(), b.velocity.y()}},
                      {"detection_name", std::string(toString(b.name))},
                      {"detection_score", b.score},
                      {"attribute_name", b.attribute}});
    }
    results[token] = std::move(list);
  }
  const auto meta_object = meta.is_null() ? nlohmann::ordered_json::object() : meta;  // `{}` reads as null
  writeJsonFile(file, nlohmann::ordered_json{{"meta", meta_object}, {"results", results}});
}

std::string detectionMetricsMarkdown(const DetectionMetrics& m) {
  std::string head = "| class | GT | pred |";
  std::string rule = "|---|---|---|";
  for (const double th : m.dist_ths) head += fmt::format(" AP@{}m |", th), rule += "---|";
  head += " AP | ATE | ASE | AOE | AVE | AAE |\n";
  rule += "---|---|---|---|---|---|\n";
  std::string out = fmt::format("mAP {}, NDS {}", number(m.mean_ap), number(m.nds));
  for (int e = 0; e < kNumTpMetrics; ++e) out += fmt::format(", {} {}", kTpShortNames[static_cast<std::size_t>(e)], number(m.tp_errors[static_cast<std::size_t>(e)]));
  out += "\n\n" + head + rule;
  for (const DetectionClass c : kDetectionDevkitOrder) {
    const auto k = static_cast<std::size_t>(c);
    out += fmt::format("| {} | {} | {} |", toString(c), m.gt_boxes[k], m.pred_boxes[k]);
    for (const double ap : m.ap[k]) out += fmt::format(" {} |", number(ap));
    out += fmt::format(" {} |", number(m.class_ap[k]));
    for (const double e : m.tp[k]) out += fmt::format(" {} |", number(e));
    out += "\n";
  }
  return out;
}

nlohmann::ordered_json detectionMetricsJson(const DetectionMetrics& m) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v); };
  nlohmann::ordered_json classes = nlohmann::ordered_json::object();
  for (const DetectionClass c : kDetectionDevkitOrder) {
    const auto k = static_cast<std::size_t>(c);
    nlohmann::ordered_json ap = nlohmann::ordered_json::object(), tp = nlohmann::ordered_json::object();
    for (std::size_t t = 0; t < m.dist_ths.size(); ++t) ap[fmt::format("{}", m.dist_ths[t])] = num(m.ap[k][t]);
    for (int e = 0; e < kNumTpMetrics; ++e) tp[kTpMetricNames[static_cast<std::size_t>(e)]] = num(m.tp[k][static_cast<std::size_t>(e)]);
    classes[std::string(toString(c))] = {{"gt_boxes", m.gt_boxes[k]}, {"pred_boxes", m.pred_boxes[k]},
                                         {"ap", num(m.class_ap[k])}, {"ap_by_distance", ap}, {"tp_errors", tp}};
  }
  nlohmann::ordered_json errors = nlohmann::ordered_json::object(), scores = nlohmann::ordered_json::object();
  for (int e = 0; e < kNumTpMetrics; ++e) {
    errors[kTpMetricNames[static_cast<std::size_t>(e)]] = num(m.tp_errors[static_cast<std::size_t>(e)]);
    scores[kTpMetricNames[static_cast<std::size_t>(e)]] = m.tp_scores[static_cast<std::size_t>(e)];
  }
  return {{"convention", "nuScenes detection_cvpr_2019 (the devkit's mAP / NDS)"},
          {"mean_ap", m.mean_ap}, {"nd_score", m.nds}, {"tp_errors", errors}, {"tp_scores", scores},
          {"classes", classes}};
}

}  // namespace occloop
