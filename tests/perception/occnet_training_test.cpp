// Training an OccNet-family model: the losses overfit a few frames, the schedule's worked values,
// checkpoints that reload to identical outputs, and clear errors for the wrong or a corrupt file.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/classes/class_tables.hpp"
#include "perception/metrics/occupancy_metrics.hpp"
#include "perception/occnet/heads.hpp"
#include "perception/occnet/occ_trainer.hpp"
#include "tests/perception/occnet_test_model.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {
using testing_occnet::tinyConfig;
using testing_occnet::tinyInput;

// A scene on the tiny 4 x 8 x 12 grid: ground (driveable surface, 10) in the bottom layer, a car
// (class 3... any object class) block, and a wall (manmade, 13); the rest free (5 classes: 0-4,
// free 5 in the tiny config's scheme).
OccTargets sceneTargets(int classes) {
  auto labels = torch::full({1, 4, 8, 12}, classes, torch::kInt64);
  labels.select(1, 0).fill_(0);                                      // ground
  labels.narrow(1, 1, 2).narrow(2, 2, 3).narrow(3, 4, 3).fill_(1);  // a car
  labels.narrow(1, 1, 3).narrow(2, 6, 2).fill_(2);                  // a wall along one side
  OccTargets t;
  t.labels = labels;
  t.flow = torch::zeros({1, 2, 4, 8, 12});
  t.segmentation = torch::zeros({1, 4, 8, 12});
  t.segmentation.select(1, 0).narrow(1, 0, 6).fill_(1);  // drivable in front of the wall
  return t;
}

double meanIoU(const torch::Tensor& predicted, const torch::Tensor& labels, int classes) {
  // The openocc convention on the tiny scheme's labels: IoU per class present, averaged.
  double sum = 0;
  int n = 0;
  for (int c = 0; c < classes; ++c) {
    const auto p = predicted == c, g = labels == c;
    const double inter = (p & g).sum().item<double>(), uni = (p | g).sum().item<double>();
    if (g.any().item<bool>()) sum += inter / uni, ++n;
  }
  return sum / n;
}

// Two frames (the second with the first's state) learnt from the same cameras: after 150 AdamW
// steps the loss is below a third of its start and the mean IoU over the three present classes
// is above 0.8 (it starts at 0: everything is free at the class prior).
TEST(OccNetTraining, AFewFramesOverfit) {
  torch::manual_seed(11);
  auto config = tinyConfig("occnet");
  config.decoder.channels = {16, 16};
  config.heads.hidden = 32;
  OccNet model(config);
  torch::optim::AdamW opt(model->parameters(), torch::optim::AdamWOptions(1e-2).weight_decay(0.0));
  const OccTargets t = sceneTargets(static_cast<int>(config.heads.classes));
  const auto first = tinyInput(1, 0.0), second = tinyInput(1, 0.0);
  const double occupied = (t.labels < config.heads.classes).sum().item<double>();
  std::vector<double> losses;
  double start_iou = -1;
  for (int step = 0; step < 150; ++step) {
    opt.zero_grad();
    OccNetState state;
    {
      torch::NoGradGuard g;
      state = model->forward(first).state.detached();
    }
    const auto out = model->forward(second, state);
    if (step == 0) start_iou = meanIoU(occupancyLabels(out.occupancy, 0.25), t.labels, 3);
    const auto s = occLossSums(out, t, 0, config);
    const auto loss = s.occupancy / occupied + s.flow / occupied + s.segmentation / t.segmentation.numel();
    loss.backward();
    opt.step();
    losses.push_back(loss.item<double>());
  }
  torch::NoGradGuard g;
  const auto out = model->forward(second, model->forward(first).state);
  const double iou = meanIoU(occupancyLabels(out.occupancy, 0.25), t.labels, 3);
  EXPECT_EQ(start_iou, 0.0);
  EXPECT_LT(losses.back(), losses.front() / 3.0) << losses.front() << " -> " << losses.back();
  EXPECT_GT(iou, 0.8) << losses[10] << " " << losses[50] << " " << losses[100];
}

// Two frames of a 2 x 2 grid, two layers: layer 0 predicted 3 cells of which 2 are labelled, of 3
// labelled (IoU 2 / 4); layer 1 never predicted nor labelled (NaN).
TEST(OccNetTraining, SegmentationIoUCountsEveryFrame) {
  BevSegmentationCounts c;
  const auto frame = [](std::vector<float> p0, std::vector<float> t0) {
    auto p = torch::zeros({2, 2, 2}), t = torch::zeros({2, 2, 2});
    p[0] = torch::tensor(p0).view({2, 2});
    t[0] = torch::tensor(t0).view({2, 2});
    return std::make_pair(p, t);
  };
  const auto [p1, t1] = frame({0.9f, 0.7f, 0.2f, 0.f}, {1, 0, 1, 0});  // 1 shared, union 3
  const auto [p2, t2] = frame({0.6f, 0.f, 0.f, 0.f}, {1, 0, 0, 0});    // 1 shared, union 1
  c.add(p1, t1);
  c.add(p2, t2);
  const auto iou = c.iou();
  ASSERT_EQ(iou.size(), 2u);
  EXPECT_DOUBLE_EQ(iou[0], 2.0 / 4.0);
  EXPECT_TRUE(std::isnan(iou[1]));
}

TEST(OccNetTraining, TheScheduleWarmsUpThenFollowsTheCosine) {
  OccTrainConfig t;
  t.warmup_iterations = 10;
  t.warmup_ratio = 0.25;
  t.min_lr_ratio = 0.1;
  // Iteration 0: the warm-up's start (ratio) times the cosine at 0 (1).
  EXPECT_NEAR(occLearningRateFactor(t, 0, 100), 0.25, 1e-12);
  // Iteration 5: cosine(0.05) = 0.1 + 0.9 * (1 + cos(0.05 pi)) / 2, times 1 - 0.5 * 0.75.
  const double c5 = 0.1 + 0.9 * 0.5 * (1 + std::cos(0.05 * M_PI));
  EXPECT_NEAR(occLearningRateFactor(t, 5, 100), c5 * 0.625, 1e-12);
  EXPECT_NEAR(occLearningRateFactor(t, 50, 100), 0.55, 1e-12);  // half way: the mean of 1 and 0.1
  EXPECT_NEAR(occLearningRateFactor(t, 100, 100), 0.1, 1e-12);
}

// Class balance among the occupied classes: weight sqrt(n_most / n), clamped to [1, max]; a class
// never seen gets the maximum, the most frequent class and free weigh 1.
TEST(OccNetTraining, ClassWeightsBalanceTheOccupiedClasses) {
  const auto w = occupancyLabelWeights({400, 25, 0, 10000, 90000}, 8.0);
  ASSERT_EQ(w.numel(), 5);
  EXPECT_FLOAT_EQ(w[0].item<float>(), 5.0f);  // sqrt(10000 / 400)
  EXPECT_FLOAT_EQ(w[1].item<float>(), 8.0f);  // sqrt(10000 / 25) = 20, clamped
  EXPECT_FLOAT_EQ(w[2].item<float>(), 8.0f);  // never seen
  EXPECT_FLOAT_EQ(w[3].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(w[4].item<float>(), 1.0f);  // free
  EXPECT_THROW(occupancyLabelWeights({5}, 8.0), std::invalid_argument);
}

// The BEV segmentation's positive weight scales the positive cells' terms of its layer only: on
// the tiny model's output, the sum with weights (1, 3, 1, 1) is the unweighted sum plus twice the
// positive terms of layer 1, -log(sigmoid(x)) over its positive cells.
TEST(OccNetTraining, SegmentationPosWeightScalesThePositiveCellsOfItsLayer) {
  torch::manual_seed(4);
  const auto config = tinyConfig("occnet");
  OccNet model(config);
  torch::NoGradGuard g;
  const auto out = model->forward(tinyInput(1));
  OccTargets t = sceneTargets(static_cast<int>(config.heads.classes));
  t.segmentation.select(1, 1).narrow(1, 0, 3).fill_(1);  // lane dividers in three rows
  const double plain = occLossSums(out, t, 0, config).segmentation.item<double>();
  OccLossBalance balance;
  balance.segmentation_pos_weight = torch::tensor({1.0, 3.0, 1.0, 1.0});
  const double weighted = occLossSums(out, t, 0, config, balance).segmentation.item<double>();
  const auto layer = out.segmentation.select(1, 1);
  const double positive = (-torch::log_sigmoid(layer) * t.segmentation.select(1, 1)).sum().item<double>();
  EXPECT_GT(positive, 1.0);
  EXPECT_NEAR(weighted, plain + 2.0 * positive, 1e-3 * weighted);
}

TEST(OccNetTraining, ACheckpointReloadsToIdenticalOutputs) {
  testing::TempDir dir;
  torch::manual_seed(12);
  const auto config = tinyConfig("occnet");
  OccNet model(config);
  model->eval();
  saveOccNetCheckpoint(model, dir / "model.pt");
  OccNet loaded = loadOccNetCheckpoint(dir / "model.pt", &config);
  torch::NoGradGuard g;
  const auto in = tinyInput(1);
  const auto a = model->forward(in), b = loaded->forward(in);
  EXPECT_TRUE(torch::equal(a.occupancy, b.occupancy));
  EXPECT_TRUE(torch::equal(a.segmentation, b.segmentation));
  EXPECT_TRUE(torch::equal(a.detection.logits.back(), b.detection.logits.back()));
  EXPECT_TRUE(torch::equal(a.detection.codes.back(), b.detection.codes.back()));
  EXPECT_TRUE(torch::equal(model->forward(in, a.state).occupancy, loaded->forward(in, b.state).occupancy));
}

TEST(OccNetTraining, TheWrongConfigOrACorruptFileIsAClearError) {
  testing::TempDir dir;
  const auto config = tinyConfig("occnet");
  OccNet model(config);
  saveOccNetCheckpoint(model, dir / "model.pt");
  auto other = config;
  other.encoder.layers = 2;
  OCCLOOP_EXPECT_THROW_WITH(loadOccNetCheckpoint(dir / "model.pt", &other), std::runtime_error,
                            "model.encoder.layers: 2 here, 1 in the checkpoint");
  // Weights of another architecture under a matching config file: torch's own error, named.
  OccNet bevnet(tinyConfig("bevnet"));
  torch::save(bevnet, (dir / "model.pt").string());
  OCCLOOP_EXPECT_THROW_WITH(loadOccNetCheckpoint(dir / "model.pt"), std::runtime_error, "model.pt: cannot load");
  std::ofstream(dir / "model.pt", std::ios::trunc) << "not a checkpoint";
  OCCLOOP_EXPECT_THROW_WITH(loadOccNetCheckpoint(dir / "model.pt"), std::runtime_error, "model.pt: cannot load");
  std::filesystem::remove(dir / "model.pt.yaml");
  OCCLOOP_EXPECT_THROW_WITH(loadOccNetCheckpoint(dir / "model.pt"), std::runtime_error, "model.pt.yaml is missing");
  EXPECT_THROW(loadOccNetCheckpoint(dir / "absent.pt"), std::runtime_error);
}

// The voxel shuffle deals output block (a, b, c) of each voxel to sub-voxel (2z + a, y, 3x + c):
// with block k scaled by k + 1, each sub-voxel holds its block's multiple of its voxel.
TEST(OccNetUpsample, EachBlockLandsOnItsSubVoxel) {
  VoxelUpsample up(2, std::array<int64_t, 3>{2, 1, 3});
  {
    torch::NoGradGuard g;
    for (int64_t k = 0; k < 6; ++k) up->named_parameters()["linear.weight"].narrow(0, 2 * k, 2).mul_(static_cast<double>(k + 1));
  }
  torch::manual_seed(5);
  const auto x = torch::randn({1, 2, 2, 3, 4});
  const auto y = up->forward(x);
  ASSERT_EQ(y.sizes(), (std::vector<int64_t>{1, 2, 4, 3, 12}));
  for (int64_t a = 0; a < 2; ++a) {
    for (int64_t c = 0; c < 3; ++c) {
      const auto sub = y.slice(2, a, 4, 2).slice(4, c, 12, 3);  // every voxel's sub-voxel (a, 0, c)
      EXPECT_TRUE(torch::allclose(sub, x * static_cast<double>(a * 3 + c + 1), 1e-6, 1e-6)) << a << " " << c;
    }
  }
}

// train.init_from: a model with heads.upsample started from a checkpoint without it copies every
// tensor the checkpoint has and predicts, before any training, the checkpoint's occupancy on the
// finer grid, each voxel's copied to its sub-voxels (and its flow, interpolated as without
// upsampling); a tensor of another shape stays fresh and is named.
TEST(OccNetUpsample, AFineTunedModelStartsAsANearestNeighbourCopyOfItsCheckpoint) {
  testing::TempDir dir;
  auto coarse = tinyConfig("occnet");
  coarse.grid.occupancy = {4, 4, 6};  // the descriptor's own grid: no interpolation
  torch::manual_seed(13);
  OccNet a(coarse);
  a->eval();
  saveOccNetCheckpoint(a, dir / "model.pt");
  auto fine = coarse;
  fine.heads.upsample = {1, 2, 2};
  fine.grid.occupancy = {4, 8, 12};
  OccNet b(fine);
  b->eval();
  const OccInitReport r = initializeFromCheckpoint(b, dir / "model.pt");
  EXPECT_EQ(r.copied, r.tensors - 2);
  EXPECT_EQ(r.fresh, (std::vector<std::string>{"occupancy_upsample.linear.weight", "occupancy_upsample.linear.bias"}));
  EXPECT_TRUE(r.reshaped.empty());
  torch::NoGradGuard g;
  const auto in = tinyInput(1);
  const auto oa = a->forward(in), ob = b->forward(in);
  const auto nearest = [](const torch::Tensor& t) { return t.repeat_interleave(2, 3).repeat_interleave(2, 4); };
  ASSERT_EQ(ob.occupancy.sizes(), (std::vector<int64_t>{1, 5, 4, 8, 12}));
  EXPECT_TRUE(torch::allclose(ob.occupancy, nearest(oa.occupancy), 1e-5, 1e-5));
  const auto trilinear = torch::nn::functional::interpolate(
      oa.flow, torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{4, 8, 12}).mode(torch::kTrilinear).align_corners(false));
  EXPECT_TRUE(torch::allclose(ob.flow, trilinear, 1e-5, 1e-5));  // the flow head stays on the descriptor's grid
  EXPECT_TRUE(torch::equal(ob.segmentation, oa.segmentation));
  auto wider = fine;
  wider.heads.hidden = 16;
  OccNet c(wider);
  const OccInitReport w = initializeFromCheckpoint(c, dir / "model.pt");
  EXPECT_NE(std::find(w.reshaped.begin(), w.reshaped.end(), "occupancy_head.mlp.0.weight"), w.reshaped.end());
  EXPECT_LT(w.copied, r.copied);
  OCCLOOP_EXPECT_THROW_WITH(initializeFromCheckpoint(c, dir / "absent.pt"), std::runtime_error, "absent.pt");
  // Only the image features, into another kind: the backbone and the FPN, nothing else.
  OccNet bevnet(tinyConfig("bevnet"));
  const OccInitReport f = initializeFromCheckpoint(bevnet, dir / "model.pt", {"backbone.", "neck."});
  EXPECT_EQ(f.copied, f.tensors);
  EXPECT_TRUE(torch::equal(bevnet->backbone->named_parameters().begin()->value(),
                           a->backbone->named_parameters().begin()->value()));
  EXPECT_FALSE(torch::equal(bevnet->named_parameters()["camera_embeds"], a->named_parameters()["camera_embeds"]));
  OCCLOOP_EXPECT_THROW_WITH(initializeFromCheckpoint(bevnet, dir / "model.pt", {"no_such."}), std::runtime_error,
                            "no tensor of it fits");
}

// The free score chosen is the candidate best by the objective: a volume of one occupied class
// predicted with one, two or three of its four voxels (a sweep of rising density), where a denser
// prediction gains IoU_geo and a wrong class loses mIoU.
TEST(OccNetCalibration, TheObjectiveChoosesAmongTheCandidates) {
  const VoxelGridSpec spec = VoxelGridSpec::preset("openocc_v1");
  OccupancyVolume gt(spec, VolumeFrame::Lidar, ClassScheme::OpenOcc);
  std::fill(gt.labels().begin(), gt.labels().end(), openocc::kFree);
  for (int i = 0; i < 4; ++i) gt.labels()[static_cast<std::size_t>(i)] = 0;  // barrier
  OccValidation v(ClassScheme::OpenOcc);
  v.free_scores = {0.5, 0.3, 0.1};
  for (int k = 0; k < 3; ++k) {
    OccupancyVolume p(spec, VolumeFrame::Lidar, ClassScheme::OpenOcc);
    std::fill(p.labels().begin(), p.labels().end(), openocc::kFree);
    for (int i = 0; i <= k; ++i) p.labels()[static_cast<std::size_t>(i)] = (k == 2 && i == 2) ? 1 : 0;
    v.by_free_score.emplace_back(ClassScheme::OpenOcc);
    v.by_free_score.back().add(p, gt, false);
  }
  // IoU_geo 1/4, 2/4, 3/4; barrier IoU 1/4, 2/4, 2/4 with a bicycle voxel (IoU 0) in the third.
  EXPECT_EQ(calibratedFreeScore(v, "iou_geo"), 0.1);
  EXPECT_EQ(calibratedFreeScore(v, "miou"), 0.3);
  EXPECT_EQ(calibratedFreeScore(v, "sum"), 0.1);
  v.free_scores.clear();
  EXPECT_THROW(calibratedFreeScore(v, "miou"), std::invalid_argument);
}

}  // namespace
}  // namespace occloop

