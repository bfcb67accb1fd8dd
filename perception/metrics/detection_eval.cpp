#include "perception/metrics/detection_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

namespace occloop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// numpy.interp on a non-decreasing xp: the last xp[j] <= x gives the segment; x below xp[0] takes
// `left`, above xp.back() `right`; at an xp value (or the last one) its fp.
double interp(double x, const std::vector<double>& xp, const std::vector<double>& fp, double left, double right) {
  if (std::isnan(x)) return x;
  const std::size_t n = xp.size();
  if (x > xp[n - 1]) return right;
  if (x < xp[0]) return left;
  const std::size_t j = static_cast<std::size_t>(std::upper_bound(xp.begin(), xp.end(), x) - xp.begin()) - 1;
  if (j == n - 1 || xp[j] == x) return fp[j];
  const double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
  double y = slope * (x - xp[j]) + fp[j];
  if (std::isnan(y)) {  // numpy tries the other end, then the equal values
    y = slope * (x - xp[j + 1]) + fp[j + 1];
    if (std::isnan(y) && fp[j] == fp[j + 1]) y = fp[j];
  }
  return y;
}

std::vector<double> interpAll(const std::vector<double>& x, const std::vector<double>& xp, const std::vector<double>& fp,
                              double left, double right) {
  std::vector<double> out;
  out.reserve(x.size());
  for (const double v : x) out.push_back(interp(v, xp, fp, left, right));
  return out;
}

// The devkit's cummean: NaN-skipping running means (0 where nothing is counted yet), all ones
// when every entry is NaN.
std::vector<double> cummean(const std::vector<double>& x) {
  if (std::all_of(x.begin(), x.end(), [](double v) { return std::isnan(v); })) return std::vector<double>(x.size(), 1.0);
  std::vector<double> out;
  double sum = 0.0;
  int count = 0;
  for (const double v : x) {
    if (!std::isnan(v)) sum += v, ++count;
    out.push_back(count != 0 ? sum / count : 0.0);
  }
  return out;
}

// numpy.linspace(0, 1, n): i times the step 1 / (n - 1), the last point set to 1.
std::vector<double> linspace01(int n) {
  std::vector<double> out(static_cast<std::size_t>(n));
  const double step = 1.0 / (n - 1);
  for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = i * step;
  out.back() = 1.0;
  return out;
}

// Python's float modulo (the sign of the divisor).
double pyMod(double a, double b) {
  double r = std::fmod(a, b);
  if (r != 0.0 && ((r < 0.0) != (b < 0.0))) r += b;
  return r;
}

// The devkit's quaternion_yaw: the heading of pyquaternion's rotation_matrix times x, its
// entries as pyquaternion forms them (normalized first unless |1 - |q|^2| < 1e-14).
double quaternionYaw(Eigen::Quaterniond q) {
  if (std::abs(1.0 - q.squaredNorm()) >= 1e-14) q.normalize();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double r00 = x * x + w * w - z * z - y * y;
  const double r10 = y * x + z * w + w * z + x * y;
  return std::atan2(r10, r00);
}

double centerDistance(const DetectionBox& gt, const DetectionBox& pred) {
  return (pred.translation.head<2>() - gt.translation.head<2>()).norm();
}

double attributeError(const DetectionBox& gt, const DetectionBox& pred) {
  if (gt.attribute.empty()) return kNaN;
  return gt.attribute == pred.attribute ? 0.0 : 1.0;
}

// The boxes of class c, in the sets' order, with their samples.
std::vector<const DetectionBox*> boxesOf(const EvalBoxes& boxes, DetectionClass c) {
  std::vector<const DetectionBox*> out;
  for (const auto& token : boxes.sampleTokens()) {
    for (const auto& b : boxes.at(token)) {
      if (b.name == c) out.push_back(&b);
    }
  }
  return out;
}

// Indices of `scores` in the devkit's order: sorted by (score, index) ascending, then reversed.
std::vector<std::size_t> devkitScoreOrder(const std::vector<const DetectionBox*>& boxes) {
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (boxes[a]->score != boxes[b]->score) return boxes[a]->score < boxes[b]->score;
    return a < b;
  });
  std::reverse(order.begin(), order.end());
  return order;
}

struct MatchRecord {
  std::vector<double> tp, fp, conf;  // cumulative tp / fp per prediction
  std::array<std::vector<double>, kNumTpMetrics> errors;
  std::vector<double> match_conf;
};

MatchRecord matchPredictions(const EvalBoxes& gt, const std::vector<const DetectionBox*>& preds, DetectionClass c,
                             double dist_th) {
  MatchRecord m;
  std::set<std::pair<std::string, std::size_t>> taken;
  double tp = 0.0, fp = 0.0;
  for (const std::size_t i : devkitScoreOrder(preds)) {
    const DetectionBox& p = *preds[i];
    const auto& candidates = gt.at(p.sample_token);
    double min_dist = std::numeric_limits<double>::infinity();
    std::size_t match = 0;
    for (std::size_t g = 0; g < candidates.size(); ++g) {
      if (candidates[g].name != c || taken.count({p.sample_token, g})) continue;
      const double d = centerDistance(candidates[g], p);
      if (d < min_dist) min_dist = d, match = g;
    }
    if (min_dist < dist_th) {
      taken.insert({p.sample_token, match});
      const DetectionBox& g = candidates[match];
      tp += 1.0;
      m.errors[static_cast<int>(TpMetric::Trans)].push_back(centerDistance(g, p));
      m.errors[static_cast<int>(TpMetric::Vel)].push_back((p.velocity - g.velocity).norm());
      m.errors[static_cast<int>(TpMetric::Scale)].push_back(1.0 - detectionScaleIou(g, p));
      const double period = c == DetectionClass::Barrier ? M_PI : 2.0 * M_PI;
      m.errors[static_cast<int>(TpMetric::Orient)].push_back(detectionYawDiff(g.rotation, p.rotation, period));
      m.errors[static_cast<int>(TpMetric::Attr)].push_back(attributeError(g, p));
      m.match_conf.push_back(p.score);
    } else {
      fp += 1.0;
    }
    m.tp.push_back(tp);
    m.fp.push_back(fp);
    m.conf.push_back(p.score);
  }
  return m;
}

}  // namespace

DetectionBox detectionBoxOf(const Box3D& box, DetectionClass name, double score, const std::string& sample_token) {
  DetectionBox b;
  b.sample_token = sample_token;
  b.translation = box.center;
  const auto wlh = Box3D::sizeToNuScenes(box.size);
  b.size_wlh = {wlh[0], wlh[1], wlh[2]};
  b.rotation = box.rotation;
  b.velocity = box.velocity.head<2>();
  b.name = name;
  b.score = score;
  return b;
}

std::vector<DetectionBox>& EvalBoxes::operator[](const std::string& sample_token) {
  auto [it, added] = boxes_.try_emplace(sample_token);
  if (added) order_.push_back(sample_token);
  return it->second;
}

const std::vector<DetectionBox>& EvalBoxes::at(const std::string& sample_token) const {
  static const std::vector<DetectionBox> kNone;
  const auto it = boxes_.find(sample_token);
  return it == boxes_.end() ? kNone : it->second;
}

std::size_t EvalBoxes::boxCount() const {
  std::size_t n = 0;
  for (const auto& [token, boxes] : boxes_) n += boxes.size();
  return n;
}

int DetectionCurves::maxRecallIndex() const {
  for (int i = static_cast<int>(confidence.size()) - 1; i >= 0; --i) {
    if (confidence[static_cast<std::size_t>(i)] != 0.0) return i;
  }
  return 0;
}

DetectionCurves DetectionCurves::noPredictions() {
  DetectionCurves c;
  c.recall = linspace01(kPoints);
  c.precision.assign(kPoints, 0.0);
  c.confidence.assign(kPoints, 0.0);
  for (auto& e : c.errors) e.assign(kPoints, 1.0);
  return c;
}

double detectionYawDiff(const Eigen::Quaterniond& gt, const Eigen::Quaterniond& pred, double period) {
  double diff = pyMod(quaternionYaw(gt) - quaternionYaw(pred) + period / 2.0, period) - period / 2.0;
  if (diff > M_PI) diff -= 2.0 * M_PI;
  return std::abs(diff);
}

double detectionScaleIou(const DetectionBox& gt, const DetectionBox& pred) {
  if ((gt.size_wlh.array() <= 0.0).any()) throw std::invalid_argument("detection eval: a GT box's size is not > 0");
  if ((pred.size_wlh.array() <= 0.0).any()) {
    throw std::invalid_argument("detection eval: a predicted box of sample " + pred.sample_token + " has a size that is not > 0");
  }
  const double intersection = gt.size_wlh.cwiseMin(pred.size_wlh).prod();
  return intersection / (gt.size_wlh.prod() + pred.size_wlh.prod() - intersection);
}

void checkSameSamples(const EvalBoxes& gt, const EvalBoxes& pred, const std::string& what) {
  for (const auto& t : gt.sampleTokens()) {
    if (!pred.contains(t)) throw std::invalid_argument(what + ": the predictions have no entry for sample " + t + " of the split");
  }
  for (const auto& t : pred.sampleTokens()) {
    if (!gt.contains(t)) throw std::invalid_argument(what + ": the predictions hold sample " + t + ", which is not in the split");
  }
}

DetectionCurves accumulateDetections(const EvalBoxes& gt, const EvalBoxes& pred, DetectionClass c, double dist_th) {
  const std::size_t npos = boxesOf(gt, c).size();
  if (npos == 0) return DetectionCurves::noPredictions();
  const auto preds = boxesOf(pred, c);
  if (preds.empty()) return DetectionCurves::noPredictions();
  const MatchRecord m = matchPredictions(gt, preds, c, dist_th);
  if (m.match_conf.empty()) return DetectionCurves::noPredictions();
  std::vector<double> precision, recall;
  for (std::size_t i = 0; i < m.tp.size(); ++i) {
    precision.push_back(m.tp[i] / (m.fp[i] + m.tp[i]));
    recall.push_back(m.tp[i] / static_cast<double>(npos));
  }
  DetectionCurves out;
  out.recall = linspace01(DetectionCurves::kPoints);
  out.precision = interpAll(out.recall, recall, precision, precision.front(), 0.0);
  out.confidence = interpAll(out.recall, recall, m.conf, m.conf.front(), 0.0);
  // Each error's running mean, at the interpolated confidences (both sides ascending).
  std::vector<double> conf_up(out.confidence.rbegin(), out.confidence.rend());
  std::vector<double> match_up(m.match_conf.rbegin(), m.match_conf.rend());
  for (int e = 0; e < kNumTpMetrics; ++e) {
    const std::vector<double> mean = cummean(m.errors[static_cast<std::size_t>(e)]);
    const std::vector<double> mean_up(mean.rbegin(), mean.rend());
    auto values = interpAll(conf_up, match_up, mean_up, mean_up.front(), mean_up.back());
    std::reverse(values.begin(), values.end());
    out.errors[static_cast<std::size_t>(e)] = std::move(values);
  }
  return out;
}

double detectionAp(const DetectionCurves& curves, double min_recall, double min_precision) {
  const auto first = static_cast<std::size_t>(std::lround(100.0 * min_recall) + 1);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = first; i < curves.precision.size(); ++i, ++n) sum += std::max(0.0, curves.precision[i] - min_precision);
  return n == 0 ? kNaN : sum / static_cast<double>(n) / (1.0 - min_precision);
}

double detectionTpError(const DetectionCurves& curves, double min_recall, TpMetric metric) {
  const int first = static_cast<int>(std::lround(100.0 * min_recall)) + 1;
  const int last = curves.maxRecallIndex();
  if (last < first) return 1.0;
  const auto& v = curves.errors[static_cast<std::size_t>(metric)];
  double sum = 0.0;
  for (int i = first; i <= last; ++i) sum += v[static_cast<std::size_t>(i)];
  return sum / (last - first + 1);
}

namespace {

// The TP metrics the devkit does not evaluate for a class.
bool tpMetricUndefined(DetectionClass c, TpMetric m) {
  if (c == DetectionClass::TrafficCone) return m == TpMetric::Attr || m == TpMetric::Vel || m == TpMetric::Orient;
  if (c == DetectionClass::Barrier) return m == TpMetric::Attr || m == TpMetric::Vel;
  return false;
}

double nanmean(const std::vector<double>& v) {
  double sum = 0.0;
  int n = 0;
  for (const double x : v) {
    if (!std::isnan(x)) sum += x, ++n;
  }
  return n == 0 ? kNaN : sum / n;
}

}  // namespace

DetectionMetrics evaluateDetections(const EvalBoxes& gt, const EvalBoxes& pred, const DetectionEvalConfig& config) {
  checkSameSamples(gt, pred, "detection eval");
  DetectionMetrics m;
  m.dist_ths = config.dist_ths;
  std::array<std::vector<double>, kNumTpMetrics> per_metric;
  double ap_sum = 0.0;
  for (const DetectionClass c : kDetectionDevkitOrder) {
    const int k = static_cast<int>(c);
    m.gt_boxes[static_cast<std::size_t>(k)] = static_cast<int>(boxesOf(gt, c).size());
    m.pred_boxes[static_cast<std::size_t>(k)] = static_cast<int>(boxesOf(pred, c).size());
    auto& ap = m.ap[static_cast<std::size_t>(k)];
    std::optional<DetectionCurves> at_tp;  // the TP threshold's curves, when it is one of dist_ths (the devkit's: 2 m)
    for (const double th : config.dist_ths) {
      DetectionCurves curves = accumulateDetections(gt, pred, c, th);
      ap.push_back(detectionAp(curves, config.min_recall, config.min_precision));
      if (th == config.dist_th_tp) at_tp = std::move(curves);
    }
    m.class_ap[static_cast<std::size_t>(k)] = std::accumulate(ap.begin(), ap.end(), 0.0) / static_cast<double>(ap.size());
    ap_sum += m.class_ap[static_cast<std::size_t>(k)];
    if (!at_tp) at_tp = accumulateDetections(gt, pred, c, config.dist_th_tp);
    for (int e = 0; e < kNumTpMetrics; ++e) {
      const auto metric = static_cast<TpMetric>(e);
      const double v = tpMetricUndefined(c, metric) ? kNaN : detectionTpError(*at_tp, config.min_recall, metric);
      m.tp[static_cast<std::size_t>(k)][static_cast<std::size_t>(e)] = v;
      per_metric[static_cast<std::size_t>(e)].push_back(v);
    }
  }
  m.mean_ap = ap_sum / kNumDetectionClasses;
  double total = config.mean_ap_weight * m.mean_ap;
  for (int e = 0; e < kNumTpMetrics; ++e) {
    const auto i = static_cast<std::size_t>(e);
    m.tp_errors[i] = nanmean(per_metric[i]);
    // Python's max(0.0, NaN) is 0.0.
    m.tp_scores[i] = std::isnan(m.tp_errors[i]) ? 0.0 : std::max(0.0, 1.0 - m.tp_errors[i]);
    total += m.tp_scores[i];
  }
  m.nds = total / (config.mean_ap_weight + kNumTpMetrics);
  return m;
}

void filterEvalBoxes(EvalBoxes& boxes, const DetectionEvalConfig& config,
                     const std::unordered_map<std::string, std::vector<Box3D>>& bike_racks) {
  for (const auto& token : boxes.sampleTokens()) {
    auto& list = boxes[token];
    const auto racks = bike_racks.find(token);
    std::vector<DetectionBox> kept;
    for (auto& b : list) {
      if (!(b.ego_dist < config.class_range[static_cast<std::size_t>(b.name)])) continue;
      if (b.num_pts == 0) continue;
      if ((b.name == DetectionClass::Bicycle || b.name == DetectionClass::Motorcycle) && racks != bike_racks.end() &&
          std::any_of(racks->second.begin(), racks->second.end(), [&](const Box3D& r) { return r.contains(b.translation); })) {
        continue;
      }
      kept.push_back(std::move(b));
    }
    list = std::move(kept);
  }
}

}  // namespace occloop
