// The detection head (perception/occnet/detection_head.hpp): shapes and the reference-point
// refinement, the box code, the targets, the Hungarian matching on a case with a known answer,
// the losses, and a few-step overfit on one BEV where the loss falls and the boxes land.

#include <gtest/gtest.h>

#include <cmath>

#include "perception/occnet/detection_head.hpp"

namespace occloop {
namespace {

DetectionHeadOptions smallHead() {
  DetectionHeadOptions o;
  o.embed_dims = 32;
  o.queries = 30;
  o.layers = 2;
  o.heads = 4;
  o.points = 4;
  o.ffn_dims = 64;
  o.range = {-20, -20, -3, 20, 20, 3};
  return o;
}

Box3D car(double x, double y, double yaw) {
  Box3D b;
  b.center = {x, y, 0.5};
  b.size = {4.5, 2.0, 1.6};
  b.rotation = quaternionFromYaw(yaw);
  b.velocity = {2.0, -1.0, 0.0};
  b.category = "vehicle.car";
  return b;
}

TEST(DetectionHead, ShapesAndCentresInTheRange) {
  torch::manual_seed(0);
  DetectionHead head(smallHead());
  const auto out = head->forward(torch::randn({2, 32, 10, 12}));
  ASSERT_EQ(out.logits.size(), 2u);
  ASSERT_EQ(out.codes.size(), 2u);
  EXPECT_EQ(out.logits[1].sizes(), (std::vector<int64_t>{2, 30, kNumDetectionClasses}));
  EXPECT_EQ(out.codes[1].sizes(), (std::vector<int64_t>{2, 30, kBoxCodeSize}));
  // The centres are refined reference points: inside the range (x, y: entries 0, 1; z: entry 4).
  for (const auto& codes : out.codes) {
    EXPECT_LE(codes.select(2, 0).abs().max().item<double>(), 20.0);
    EXPECT_LE(codes.select(2, 1).abs().max().item<double>(), 20.0);
    EXPECT_LE(codes.select(2, 4).abs().max().item<double>(), 3.0);
  }
  const auto dets = decodeDetections(out, 1, 7);
  ASSERT_EQ(dets.size(), 7u);
  for (std::size_t i = 1; i < dets.size(); ++i) EXPECT_LE(dets[i].score, dets[i - 1].score);
}

TEST(DetectionHead, TheBoxCodeRoundTripsAndTargetsAreFiltered) {
  const Box3D b = car(3.0, -4.0, 2.5);
  const auto code = encodeBox(b);
  EXPECT_NEAR(code[2], std::log(2.0), 1e-6);  // log w, then log l
  EXPECT_NEAR(code[3], std::log(4.5), 1e-6);
  const Box3D back = decodeBox(code.data());
  EXPECT_NEAR((back.center - b.center).norm(), 0.0, 1e-5);
  EXPECT_NEAR((back.size - b.size).norm(), 0.0, 1e-5);
  EXPECT_NEAR(back.yaw(), 2.5, 1e-5);
  EXPECT_NEAR(back.velocity.x(), 2.0, 1e-6);

  Box3D unknown_speed = car(1, 1, 0), outside = car(25, 0, 0), sign = car(2, 2, 0);
  unknown_speed.velocity.setConstant(std::nan(""));
  sign.category = "static_object.bicycle_rack";  // no detection class
  const DetectionTargets t = detectionTargets({b, unknown_speed, outside, sign}, smallHead().range);
  ASSERT_EQ(t.size(), 2);
  EXPECT_EQ(t.labels[0].item<int64_t>(), static_cast<int64_t>(DetectionClass::Car));
  EXPECT_FLOAT_EQ(t.codes[1][8].item<float>(), 0.0f);  // an unknown velocity trains as 0
}

TEST(DetectionHead, TheMatchingIsTheLeastCostAssignment) {
  // Two targets; query 2 is target 0 (car) exactly and query 0 is target 1 (pedestrian); query 1
  // is far from both. Any other assignment pays the L1 box cost of metres of offset.
  const DetectionTargets t = detectionTargets({car(5, 5, 0), [] {
                                                 Box3D p = car(-5, 3, 1.0);
                                                 p.category = "human.pedestrian.adult";
                                                 return p;
                                               }()},
                                              smallHead().range);
  auto codes = torch::zeros({3, kBoxCodeSize});
  codes[2] = t.codes[0];
  codes[0] = t.codes[1];
  codes[1] = t.codes[0] + 8.0;
  auto logits = torch::full({3, kNumDetectionClasses}, -4.0);
  logits[2][static_cast<int64_t>(DetectionClass::Car)] = 4.0;
  logits[0][static_cast<int64_t>(DetectionClass::Pedestrian)] = 4.0;
  const auto pairs = matchDetections(logits, codes, t);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], (std::pair<int64_t, int64_t>{0, 1}));
  EXPECT_EQ(pairs[1], (std::pair<int64_t, int64_t>{2, 0}));
  EXPECT_TRUE(matchDetections(logits, codes, detectionTargets({}, smallHead().range)).empty());
}

TEST(DetectionHead, AFewStepsOnOneBevLearnItsBoxes) {
  torch::manual_seed(3);
  DetectionHead head(smallHead());
  const auto bev = torch::randn({1, 32, 10, 10});
  Box3D ped = car(-6, 8, 0.0);
  ped.category = "human.pedestrian.adult";
  ped.size = {0.8, 0.7, 1.8};
  const DetectionTargets t = detectionTargets({car(6, -4, 0.7), ped}, smallHead().range);
  torch::optim::Adam opt(head->parameters(), torch::optim::AdamOptions(3e-3));
  double first = 0.0, last = 0.0;
  for (int step = 0; step < 150; ++step) {
    opt.zero_grad();
    const auto s = detectionLossSums(head->forward(bev), 0, t);
    const auto loss = (s.classification * 2.0 + s.regression * 0.25) / 2.0;
    loss.backward();
    opt.step();
    (step == 0 ? first : last) = loss.item<double>();
  }
  EXPECT_LT(last, 0.25 * first) << first << " -> " << last;
  torch::NoGradGuard no_grad;
  const auto dets = decodeDetections(head->forward(bev), 0, 2);
  ASSERT_EQ(dets.size(), 2u);
  bool found_car = false, found_ped = false;
  for (const auto& d : dets) {
    found_car |= d.name == DetectionClass::Car && (d.box.center.head<2>() - Eigen::Vector2d(6, -4)).norm() < 1.0;
    found_ped |= d.name == DetectionClass::Pedestrian && (d.box.center.head<2>() - Eigen::Vector2d(-6, 8)).norm() < 1.0;
  }
  EXPECT_TRUE(found_car && found_ped) << dets[0].box.center.transpose() << " / " << dets[1].box.center.transpose();
}

TEST(DetectionHead, AFrameWithoutBoxesTrainsEveryQueryAsNegative) {
  torch::manual_seed(1);
  DetectionHead head(smallHead());
  const auto s = detectionLossSums(head->forward(torch::randn({1, 32, 10, 10})), 0, detectionTargets({}, smallHead().range));
  EXPECT_GT(s.classification.item<double>(), 0.0);
  EXPECT_DOUBLE_EQ(s.regression.item<double>(), 0.0);
}

}  // namespace
}  // namespace occloop
