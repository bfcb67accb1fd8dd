// The nuScenes detection evaluation (perception/metrics/detection_eval.hpp, detection_io.hpp) on
// hand-built cases whose every number is worked out below, the devkit's quirks, the filters, the
// results file, and the real nuScenes fixture frame's annotations scored against themselves.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/formats/nuscenes/dataset.hpp"
#include "perception/metrics/detection_io.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

DetectionBox box(const std::string& sample, double x, double y, DetectionClass c = DetectionClass::Car, double score = -1.0) {
  DetectionBox b;
  b.sample_token = sample;
  b.translation = {x, y, 1.0};
  b.size_wlh = {2.0, 4.5, 1.6};
  b.name = c;
  b.score = score;
  b.ego_dist = std::hypot(x, y);
  return b;
}

// Two cars; three detections: 0.9 at 0.3 m from the first, 0.8 15 m from anything, 0.7 at 0.1 m
// from the second. Every threshold sees TP, FP, TP: precision 1, 1/2, 2/3 at recall 1/2, 1/2, 1.
struct TwoCars {
  EvalBoxes gt, pred;
  TwoCars() {
    gt["s"] = {box("s", 10, 0), box("s", 20, 0)};
    gt["s"][0].attribute = "vehicle.parked";  // the second has none: its attribute error is NaN
    gt["s"][1].velocity = {1.0, 0.0};         // the first's is unknown (NaN)
    auto p0 = box("s", 10.3, 0, DetectionClass::Car, 0.9), p1 = box("s", 35, 0, DetectionClass::Car, 0.8),
         p2 = box("s", 20.1, 0, DetectionClass::Car, 0.7);
    p0.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
    p0.attribute = "vehicle.moving";
    for (auto* p : {&p0, &p1, &p2}) p->velocity = {0.0, 0.0};
    pred["s"] = {p0, p1, p2};
  }
};

// Recall r_i = i / 100 (i = 11..100, the bins AP and the TP errors average). Precision, by
// np.interp on recalls (1/2, 1/2, 1): 1 below 1/2; at 1/2 the last of the equal recalls, 1/2;
// between, 1/2 + (r - 1/2) / 3; at 1, 2/3. AP = sum(max(0, p - 0.1)) / 90 / 0.9 with
// 39 x 0.9 (i < 50) + 0.4 (i = 50) + sum_{k=1..49}(0.4 + k / 300) + (2/3 - 0.1) = 59.75.
constexpr double kTwoCarsAp = 59.75 / 90.0 / 0.9;
// The confidences follow the same way (0.9; 0.8 at 1/2; 0.8 - 0.2 (r - 1/2); 0.7 at 1), all
// non-zero, so the TP errors average bins 11..100. Translation: matches 0.3 then 0.1 m, running
// means 0.3, 0.2 at confidences 0.9, 0.7, interpolated: 0.3 (i < 50), 0.25, 0.25 - 0.001 k,
// 0.2: (11.7 + 0.25 + 12.25 - 1.225 + 0.2) / 90.
constexpr double kTwoCarsAte = 23.175 / 90.0;
// Orientation: 0.2 and 0 rad, means 0.2, 0.1: (7.8 + 0.15 + 7.35 - 1.225 + 0.1) / 90.
constexpr double kTwoCarsAoe = 14.175 / 90.0;
// Velocity: NaN then 1 m/s; the devkit's running mean is 0 before the first number, so 0, 1:
// 0 (i < 50), 0.5, 0.5 + 0.01 k, 1: (0.5 + 24.5 + 12.25 + 1) / 90.
constexpr double kTwoCarsAve = 38.25 / 90.0;

TEST(DetectionEval, ACaseWorkedByHand) {
  const TwoCars c;
  const DetectionCurves curves = accumulateDetections(c.gt, c.pred, DetectionClass::Car, 0.5);
  EXPECT_DOUBLE_EQ(curves.precision[49], 1.0);
  EXPECT_DOUBLE_EQ(curves.precision[50], 0.5);
  EXPECT_NEAR(curves.precision[80], 0.5 + 0.3 / 3.0, 1e-12);
  EXPECT_NEAR(curves.precision[100], 2.0 / 3.0, 1e-12);
  EXPECT_EQ(curves.maxRecallIndex(), 100);
  EXPECT_NEAR(detectionAp(curves, 0.1, 0.1), kTwoCarsAp, 1e-12);
  EXPECT_NEAR(detectionTpError(curves, 0.1, TpMetric::Trans), kTwoCarsAte, 1e-12);
  EXPECT_NEAR(detectionTpError(curves, 0.1, TpMetric::Scale), 0.0, 1e-12);
  EXPECT_NEAR(detectionTpError(curves, 0.1, TpMetric::Orient), kTwoCarsAoe, 1e-12);
  EXPECT_NEAR(detectionTpError(curves, 0.1, TpMetric::Vel), kTwoCarsAve, 1e-12);
  // Attribute: wrong (1), then NaN: running means 1, 1.
  EXPECT_NEAR(detectionTpError(curves, 0.1, TpMetric::Attr), 1.0, 1e-12);

  const DetectionMetrics m = evaluateDetections(c.gt, c.pred);
  const auto car = static_cast<std::size_t>(DetectionClass::Car);
  for (const double ap : m.ap[car]) EXPECT_NEAR(ap, kTwoCarsAp, 1e-12);  // the FP is 15 m from both cars
  EXPECT_NEAR(m.mean_ap, kTwoCarsAp / 10.0, 1e-12);  // the nine classes without GT score 0
  // TP errors: 1 for a class without GT; NaN (skipped) for the cone's orientation, velocity and
  // attribute and the barrier's velocity and attribute.
  EXPECT_TRUE(std::isnan(m.tp[static_cast<std::size_t>(DetectionClass::TrafficCone)][2]));
  EXPECT_DOUBLE_EQ(m.tp[static_cast<std::size_t>(DetectionClass::Barrier)][2], 1.0);
  EXPECT_NEAR(m.tp_errors[0], (kTwoCarsAte + 9.0) / 10.0, 1e-12);
  EXPECT_NEAR(m.tp_errors[1], 9.0 / 10.0, 1e-12);
  EXPECT_NEAR(m.tp_errors[2], (kTwoCarsAoe + 8.0) / 9.0, 1e-12);
  EXPECT_NEAR(m.tp_errors[3], (kTwoCarsAve + 7.0) / 8.0, 1e-12);
  EXPECT_NEAR(m.tp_errors[4], 1.0, 1e-12);
  double scores = 0.0;
  for (const double e : m.tp_errors) scores += std::max(0.0, 1.0 - e);
  EXPECT_NEAR(m.nds, (5.0 * kTwoCarsAp / 10.0 + scores) / 10.0, 1e-12);
  EXPECT_GT(m.nds, 0.07);
}

TEST(DetectionEval, EqualScoresTakeTheLaterBoxFirst) {
  EvalBoxes gt, pred;
  gt["s"] = {box("s", 10, 0)};
  pred["s"] = {box("s", 10.4, 0, DetectionClass::Car, 0.5), box("s", 10.2, 0, DetectionClass::Car, 0.5)};
  // The devkit sorts (score, index) and reverses: index 1 (0.2 m) matches, index 0 is the FP.
  const DetectionCurves c = accumulateDetections(gt, pred, DetectionClass::Car, 2.0);
  EXPECT_NEAR(detectionTpError(c, 0.1, TpMetric::Trans), 0.2, 1e-12);
  std::swap(pred["s"][0], pred["s"][1]);
  EXPECT_NEAR(detectionTpError(accumulateDetections(gt, pred, DetectionClass::Car, 2.0), 0.1, TpMetric::Trans), 0.4, 1e-12);
  // A match needs distance < threshold: exactly 0.5 m misses at 0.5.
  EvalBoxes at_half;
  at_half["s"] = {box("s", 10.5, 0, DetectionClass::Car, 0.5)};
  EXPECT_DOUBLE_EQ(detectionAp(accumulateDetections(gt, at_half, DetectionClass::Car, 0.5), 0.1, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(detectionAp(accumulateDetections(gt, at_half, DetectionClass::Car, 1.0), 0.1, 0.1), 1.0);
}

TEST(DetectionEval, NoMatchOrNoGroundTruthScoresZeroAndOnes) {
  EvalBoxes gt, pred;
  gt["s"] = {box("s", 10, 0)};
  pred["s"] = {box("s", 30, 0, DetectionClass::Car, 0.9), box("s", 10, 0, DetectionClass::Truck, 0.9)};
  const DetectionCurves car = accumulateDetections(gt, pred, DetectionClass::Car, 4.0);
  EXPECT_DOUBLE_EQ(detectionAp(car, 0.1, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(detectionTpError(car, 0.1, TpMetric::Trans), 1.0);
  const DetectionCurves truck = accumulateDetections(gt, pred, DetectionClass::Truck, 4.0);  // no truck GT
  EXPECT_DOUBLE_EQ(detectionAp(truck, 0.1, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(truck.recall[35], 35 * 0.01);  // numpy's linspace: i * step
}

TEST(DetectionEval, PairErrorsAsTheDevkit) {
  const Eigen::Quaterniond zero = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond half(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(detectionYawDiff(zero, half, 2 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(detectionYawDiff(zero, half, M_PI), 0.0, 1e-12);  // the barrier's period
  const Eigen::Quaterniond a(Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ())), b(Eigen::AngleAxisd(-3.0, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(detectionYawDiff(a, b, 2 * M_PI), 2 * M_PI - 6.0, 1e-12);
  DetectionBox g = box("s", 0, 0), p = box("s", 0, 0);
  p.size_wlh = {1.0, 4.5, 1.6};  // half the width: IoU 1/2
  EXPECT_NEAR(detectionScaleIou(g, p), 0.5, 1e-12);
  p.size_wlh.x() = 0.0;
  EXPECT_THROW(detectionScaleIou(g, p), std::invalid_argument);
}

TEST(DetectionEval, FiltersByRangePointsAndBikeRacks) {
  EvalBoxes b;
  auto far = box("s", 50, 0), near = box("s", 49.9, 0), empty = box("s", 5, 0), cone = box("s", 30, 0, DetectionClass::TrafficCone);
  empty.num_pts = 0;
  auto racked = box("s", 3, 3, DetectionClass::Bicycle), free_bike = box("s", 8, 3, DetectionClass::Bicycle),
       car_in_rack = box("s", 3, 3.2);
  b["s"] = {far, near, empty, cone, racked, free_bike, car_in_rack};
  Box3D rack;
  rack.center = {3, 3, 1};
  rack.size = {2, 1, 2};
  filterEvalBoxes(b, DetectionEvalConfig{}, {{"s", {rack}}});
  // 50 m is not < 50 (car), 30 m not < 30 (cone); zero points go; the bicycle in the rack goes, the car in it stays.
  ASSERT_EQ(b.at("s").size(), 3u);
  EXPECT_DOUBLE_EQ(b.at("s")[0].translation.x(), 49.9);
  EXPECT_DOUBLE_EQ(b.at("s")[1].translation.x(), 8.0);
  EXPECT_DOUBLE_EQ(b.at("s")[2].translation.y(), 3.2);
}

TEST(DetectionEval, TheSetsMustHoldTheSameSamples) {
  EvalBoxes gt, pred;
  gt["a"] = {};
  gt["b"] = {};
  pred["a"] = {};
  try {
    evaluateDetections(gt, pred);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no entry for sample b"), std::string::npos) << e.what();
  }
}

TEST(DetectionResults, WrittenAndReadInTheirOrderWithClearErrors) {
  testing::TempDir dir;
  EvalBoxes boxes;
  boxes["z"] = {box("z", 1, 2, DetectionClass::Pedestrian, 0.25)};
  boxes["a"] = {};
  boxes["z"][0].attribute = "pedestrian.moving";
  EXPECT_THROW(writeDetectionResults(dir / "r.json", boxes, {}), std::invalid_argument);  // a NaN velocity
  boxes["z"][0].velocity = {0.5, -0.5};
  writeDetectionResults(dir / "r.json", boxes, {{"use_camera", true}});
  const EvalBoxes back = readDetectionResults(dir / "r.json", {});
  EXPECT_EQ(back.sampleTokens(), (std::vector<std::string>{"z", "a"}));
  ASSERT_EQ(back.at("z").size(), 1u);
  EXPECT_EQ(back.at("z")[0].name, DetectionClass::Pedestrian);
  EXPECT_DOUBLE_EQ(back.at("z")[0].score, 0.25);
  EXPECT_EQ(back.at("z")[0].attribute, "pedestrian.moving");
  EXPECT_DOUBLE_EQ(back.at("z")[0].velocity.y(), -0.5);
  auto expectError = [&](const std::string& text, const std::string& message) {
    testing::writeText(dir / "bad.json", text);
    try {
      readDetectionResults(dir / "bad.json", {});
      ADD_FAILURE() << "no error for " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  const std::string ok =
      R"("sample_token":"t1","translation":[0,0,0],"size":[1,1,1],"rotation":[1,0,0,0],"attribute_name":"",)";
  const std::string head = R"({"meta":{},"results":{"t1":[{)";
  expectError(R"({"meta":{}})", "no 'results' object");
  expectError(R"({"results":{}})", "no 'meta' object");
  expectError(head + ok + R"("velocity":[0,0],"detection_name":"tank","detection_score":0.5}]}})",
              "results['t1'][0]: unknown detection_name 'tank'");
  expectError(head + ok + R"("velocity":[0,0],"detection_name":"car","detection_score":"high"}]}})",
              "'detection_score' must be a number");
  expectError(head + ok + R"("detection_name":"car"}]}})", "'velocity' must be a list of 2 numbers");
  expectError(R"({"meta":{},"results":{"t2":[{)" + ok + R"("velocity":[0,0],"detection_name":"car"}]}})",
              "'sample_token' is 't1', not the key's t2");
  expectError(head + R"("sample_token":"t1","translation":[0,0],"detection_name":"car"}]}})",
              "'translation' must be a list of 3 numbers");
  std::string many = R"({"meta":{},"results":{"t1":[)";
  for (int i = 0; i < 501; ++i) {
    if (i > 0) many += ',';
    many += '{';
    many += ok;
    many += R"("velocity":[0,0],"detection_name":"car"})";
  }
  expectError(many + "]}}", "501 boxes, at most 500 per sample");
  // Without a score the devkit's -1.
  testing::writeText(dir / "unscored.json", head + ok + R"("velocity":[0,0],"detection_name":"car"}]}})");
  EXPECT_DOUBLE_EQ(readDetectionResults(dir / "unscored.json", {}).at("t1")[0].score, -1.0);
  EXPECT_THROW(readDetectionResults(dir / "missing.json", {}), std::runtime_error);
}

// The real nuScenes key frame: its annotations with LiDAR or radar points as detections (score 1)
// match themselves, so every class with a box in range scores AP 1 and translation, scale and
// orientation errors 0.
TEST(DetectionResults, TheRealFrameAgainstItself) {
  const auto fixture = testing::fixture("nuscenes-1frame");
  if (!fixture) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  testing::TempDir dir;
  const auto ds = nuscenes::Dataset::load(*fixture, "v1.0-mini");
  DetectionGroundTruth gt = loadDetectionGroundTruth(ds, {});
  ASSERT_EQ(gt.boxes.sampleTokens().size(), 1u);
  ASSERT_GT(gt.boxes.boxCount(), 10u);
  EvalBoxes as_results;
  const std::string token = gt.boxes.sampleTokens()[0];
  for (DetectionBox b : gt.boxes.at(token)) {
    if (b.num_pts == 0) continue;  // the evaluation drops these from the GT
    b.score = 1.0;
    if (!b.velocity.allFinite()) b.velocity.setZero();  // a file holds numbers; its GT's velocity is NaN anyway
    as_results[token].push_back(b);
  }
  writeDetectionResults(dir / "self.json", as_results, {{"use_lidar", true}});
  const DetectionMetrics m = evaluateDetectionResults(ds, {}, dir / "self.json");
  int classes = 0;
  for (int k = 0; k < kNumDetectionClasses; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (m.gt_boxes[i] == 0) continue;
    ++classes;
    EXPECT_NEAR(m.class_ap[i], 1.0, 1e-12) << toString(static_cast<DetectionClass>(k));
    EXPECT_NEAR(m.tp[i][0], 0.0, 1e-12);
    EXPECT_NEAR(m.tp[i][1], 0.0, 1e-12);
  }
  EXPECT_GT(classes, 1);
  EXPECT_NEAR(m.mean_ap, classes / 10.0, 1e-12);
  EXPECT_LT(m.tp_errors[0], 1.0);
  // An empty results file for the same sample: every AP 0, NDS 0 (every TP error 1).
  EvalBoxes none;
  none[token] = {};
  writeDetectionResults(dir / "none.json", none, {});
  const DetectionMetrics zero = evaluateDetectionResults(ds, {}, dir / "none.json");
  EXPECT_DOUBLE_EQ(zero.mean_ap, 0.0);
  EXPECT_DOUBLE_EQ(zero.nds, 0.0);
}

}  // namespace
}  // namespace occloop
