#pragma once
// nuScenes detection evaluation: mAP, the five true-positive errors and NDS, the devkit's
// detection_cvpr_2019 protocol (python-sdk/nuscenes/eval/detection), quirks included:
//
//   matching   per class and distance threshold, predictions in descending score (equal scores:
//              the later one first, as the devkit's reversed (score, index) sort); each takes the
//              nearest untaken GT box of its sample and class by BEV centre distance, the first
//              one at equal distance; a match needs distance < threshold
//   curves     precision and confidence interpolated at 101 recalls (np.interp, 0 right of the
//              largest recall); each TP error's running mean (NaN entries skipped, 0 before the
//              first non-NaN one, all ones when all are NaN) interpolated at those confidences
//   AP         mean of max(0, precision - 0.1) over the recalls above 0.1, / 0.9
//   TP error   mean over the recall bins 11 .. the last with non-zero confidence (1 when that is
//              below 11), at the 2 m threshold; NaN for traffic_cone's orientation, velocity
//              and attribute and for barrier's velocity and attribute
//   classes    a class without GT boxes, or without a match, scores AP 0 and TP errors 1
//   sums       sequential, in the devkit's class order (numpy's pairwise summation of its means
//              may differ in the last bits)
//   summary    mAP = mean over classes of the mean over thresholds; each TP error the nanmean
//              over classes; NDS = (5 mAP + sum of max(0, 1 - error)) / 10
//   filtering  (filterEvalBoxes) boxes at an ego distance >= the class range are dropped, then
//              boxes with zero LiDAR + radar points (predictions have -1 unless their file says), then bicycles
//              and motorcycles whose centre lies in a bicycle rack box of their sample
//
// Torch-free; reading the GT from a dataroot and results files is detection_io.hpp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/classes/class_tables.hpp"
#include "core/geometry/box.hpp"

namespace occloop {

// One box of the evaluation (the devkit's DetectionBox), global frame.
struct DetectionBox {
  std::string sample_token;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_wlh = Eigen::Vector3d::Ones();  // width, length, height (nuScenes order)
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector2d velocity = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  DetectionClass name = DetectionClass::Car;
  double score = -1.0;    // GT: -1
  std::string attribute;  // "" when none
  double ego_dist = 0.0;  // BEV distance to the sample's LIDAR_TOP ego pose
  int num_pts = -1;       // GT: LiDAR + radar points; predictions: -1
};

// An evaluation box of a Box3D (its frame's translation, rotation and velocity x, y).
DetectionBox detectionBoxOf(const Box3D& box, DetectionClass name, double score, const std::string& sample_token);

// Boxes by sample, in the order samples were first added (the devkit's EvalBoxes: its order
// breaks ties between equal scores and distances).
class EvalBoxes {
 public:
  std::vector<DetectionBox>& operator[](const std::string& sample_token);  // adds the sample
  const std::vector<DetectionBox>& at(const std::string& sample_token) const;  // empty when absent
  bool contains(const std::string& sample_token) const { return boxes_.count(sample_token) > 0; }
  const std::vector<std::string>& sampleTokens() const { return order_; }
  std::size_t boxCount() const;

 private:
  std::vector<std::string> order_;
  std::unordered_map<std::string, std::vector<DetectionBox>> boxes_;
};

// detection_cvpr_2019.json.
struct DetectionEvalConfig {
  // Metres, in DetectionClass order: car, truck, trailer, bus, construction_vehicle 50; bicycle,
  // motorcycle, pedestrian 40; traffic_cone, barrier 30.
  std::array<double, kNumDetectionClasses> class_range{50, 50, 50, 50, 50, 40, 40, 40, 30, 30};
  std::vector<double> dist_ths{0.5, 1.0, 2.0, 4.0};
  double dist_th_tp = 2.0;
  double min_recall = 0.1;
  double min_precision = 0.1;
  int max_boxes_per_sample = 500;
  double mean_ap_weight = 5.0;
};

// The devkit's class order (detection_cvpr_2019's class_range keys): its sums and tables run in it.
inline constexpr std::array<DetectionClass, kNumDetectionClasses> kDetectionDevkitOrder = {
    DetectionClass::Car,        DetectionClass::Truck,      DetectionClass::Bus,        DetectionClass::Trailer,
    DetectionClass::ConstructionVehicle, DetectionClass::Pedestrian, DetectionClass::Motorcycle,
    DetectionClass::Bicycle,    DetectionClass::TrafficCone, DetectionClass::Barrier};

// The devkit's TP_METRICS, in its order.
enum class TpMetric { Trans = 0, Scale, Orient, Vel, Attr };
inline constexpr int kNumTpMetrics = 5;
inline constexpr std::array<const char*, kNumTpMetrics> kTpMetricNames = {"trans_err", "scale_err", "orient_err",
                                                                          "vel_err", "attr_err"};

// One class's curves at one threshold, 101 points (the devkit's DetectionMetricData).
struct DetectionCurves {
  static constexpr int kPoints = 101;
  std::vector<double> recall, precision, confidence;
  std::array<std::vector<double>, kNumTpMetrics> errors;
  // The last index with a non-zero confidence (0 when none).
  int maxRecallIndex() const;
  static DetectionCurves noPredictions();
};

DetectionCurves accumulateDetections(const EvalBoxes& gt, const EvalBoxes& pred, DetectionClass c, double dist_th);
double detectionAp(const DetectionCurves& curves, double min_recall, double min_precision);
double detectionTpError(const DetectionCurves& curves, double min_recall, TpMetric metric);

struct DetectionMetrics {
  // Per class (DetectionClass order): AP per threshold (config.dist_ths order) and the TP errors.
  std::array<std::vector<double>, kNumDetectionClasses> ap;
  std::array<std::array<double, kNumTpMetrics>, kNumDetectionClasses> tp;
  std::array<double, kNumDetectionClasses> class_ap{};  // mean over thresholds
  std::array<int, kNumDetectionClasses> gt_boxes{}, pred_boxes{};
  double mean_ap = 0.0;
  std::array<double, kNumTpMetrics> tp_errors{}, tp_scores{};
  double nds = 0.0;
  std::vector<double> dist_ths;
};

// The devkit's assertion that both sets hold the same samples: std::invalid_argument naming `what`
// and a sample that one side lacks.
void checkSameSamples(const EvalBoxes& gt, const EvalBoxes& pred, const std::string& what);

// Evaluates filtered boxes (filterEvalBoxes); checkSameSamples first.
DetectionMetrics evaluateDetections(const EvalBoxes& gt, const EvalBoxes& pred, const DetectionEvalConfig& config = {});

// The devkit's filter_eval_boxes; `bike_racks` holds each sample's static_object.bicycle_rack
// boxes (global frame).
void filterEvalBoxes(EvalBoxes& boxes, const DetectionEvalConfig& config,
                     const std::unordered_map<std::string, std::vector<Box3D>>& bike_racks);

// The devkit's pair errors, exposed for the tests.
double detectionYawDiff(const Eigen::Quaterniond& gt, const Eigen::Quaterniond& pred, double period);
double detectionScaleIou(const DetectionBox& gt, const DetectionBox& pred);  // aligned, size > 0 asserted

}  // namespace occloop
