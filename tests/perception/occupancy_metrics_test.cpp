// Occupancy metrics in the two conventions, on hand-built volumes whose answers are worked out
// here, and on the real Occ3D frame (against itself and against an eroded copy).

#include "perception/metrics/occupancy_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/formats/occupancy_io.hpp"
#include "perception/metrics/irregular_objects.hpp"
#include "perception/metrics/ssc_evaluation.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

constexpr double kEps = 1e-6;  // OccNet's SSCMetrics epsilon

// gt:   car car free truck ; pred: car free car truck (OpenOcc labels, 4 x 1 x 1 grid).
struct FourVoxels {
  VoxelGridSpec spec = VoxelGridSpec::fromRange({0, 0, 0}, {4, 1, 1}, {1, 1, 1});
  OccupancyVolume gt{spec, VolumeFrame::Ego, ClassScheme::OpenOcc},
      pred{spec, VolumeFrame::Ego, ClassScheme::OpenOcc};
  FourVoxels() {
    gt.setLabel(0, 0, 0, openocc::kCar);
    gt.setLabel(1, 0, 0, openocc::kCar);
    gt.setLabel(3, 0, 0, openocc::kTruck);
    pred.setLabel(0, 0, 0, openocc::kCar);
    pred.setLabel(2, 0, 0, openocc::kCar);
    pred.setLabel(3, 0, 0, openocc::kTruck);
  }
};

// OccNet's code: an absent class is 0 and stays in the 16-class mean; the epsilon is kept.
TEST(OccupancyConfusion, OpenOccConventionCountsAbsentClassesAsZero) {
  FourVoxels f;
  OccupancyConfusion c(ClassScheme::OpenOcc);
  c.add(f.pred, f.gt);
  EXPECT_DOUBLE_EQ(c.iou(openocc::kCar, "openocc"), 1.0 / (3.0 + kEps));  // TP 1, FP 1, FN 1
  EXPECT_DOUBLE_EQ(c.iou(openocc::kTruck, "openocc"), 1.0 / (1.0 + kEps));
  EXPECT_EQ(c.iou(openocc::kBus, "openocc"), 0.0);
  EXPECT_DOUBLE_EQ(c.meanIoU("openocc"), (1.0 / (3.0 + kEps) + 1.0 / (1.0 + kEps)) / 16.0);
  EXPECT_DOUBLE_EQ(c.foregroundMeanIoU("openocc"), (1.0 / (3.0 + kEps) + 1.0 / (1.0 + kEps)) / 10.0);
  EXPECT_DOUBLE_EQ(c.geometricIoU(), 2.0 / 4.0);  // TP 2 (x0, x3), FP 1 (x2), FN 1 (x1)
  // A camera mask that hides voxel 1 removes the false negative from both sides.
  f.gt.enableCameraMask(1)[f.spec.flatIndex(1, 0, 0)] = 0;
  OccupancyConfusion masked(ClassScheme::OpenOcc);
  masked.add(f.pred, f.gt);
  EXPECT_EQ(masked.voxelsCounted(), 3);
  EXPECT_DOUBLE_EQ(masked.iou(openocc::kCar, "openocc"), 1.0 / (2.0 + kEps));
  EXPECT_DOUBLE_EQ(masked.geometricIoU(), 2.0 / 3.0);
  EXPECT_THROW(masked.meanIoU("occ3d"), std::invalid_argument);
  EXPECT_THROW(masked.meanIoU("semantickitti"), std::invalid_argument);
  // Nothing occupied in both: IoU_geo is 0, as in the reference (not NaN).
  OccupancyConfusion empty(ClassScheme::OpenOcc);
  empty.add(OccupancyVolume(f.spec, VolumeFrame::Ego, ClassScheme::OpenOcc), f.gt);
  EXPECT_EQ(empty.geometricIoU(), 0.0);
}

// Occ3D's code: 0 / 0 is NaN and the nanmean over labels 0-16 leaves it out.
TEST(OccupancyConfusion, Occ3dConventionLeavesAbsentClassesOut) {
  FourVoxels f;
  const OccupancyVolume gt = f.gt.withScheme(ClassScheme::Occ3D),
                        pred = f.pred.withScheme(ClassScheme::Occ3D);
  OccupancyConfusion c(ClassScheme::Occ3D);
  c.add(pred, gt);
  const int car = openOccToOcc3d(openocc::kCar), truck = openOccToOcc3d(openocc::kTruck);
  EXPECT_DOUBLE_EQ(c.iou(car, "occ3d"), 1.0 / 3.0);
  EXPECT_TRUE(std::isnan(c.iou(occ3d::kOthers, "occ3d")));
  EXPECT_DOUBLE_EQ(c.meanIoU("occ3d"), (1.0 / 3.0 + 1.0) / 2.0);
  EXPECT_EQ(c.averagedLabels("occ3d").size(), 17u);
  EXPECT_EQ(c.iou(truck, "occ3d"), 1.0);
}

std::optional<OccupancyVolume> occ3dFixture() {
  const auto dir = testing::fixture("occ3d-1frame");
  if (!dir) return std::nullopt;
  return readOcc3d(*dir / "labels.npz");
}

// Per label: voxels inside the camera mask.
std::vector<std::int64_t> maskedCounts(const OccupancyVolume& v, const OccupancyVolume& mask_of) {
  std::vector<std::int64_t> n(numLabels(v.scheme()), 0);
  for (std::size_t i = 0; i < v.labels().size(); ++i) n[v.labels()[i]] += mask_of.cameraMask()[i] != 0;
  return n;
}

TEST(OccupancyConfusion, RealFrameAgainstItself) {
  const auto gt = occ3dFixture();
  if (!gt) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  OccupancyConfusion occ3d(ClassScheme::Occ3D);
  occ3d.add(*gt, *gt);
  EXPECT_DOUBLE_EQ(occ3d.meanIoU("occ3d"), 1.0);  // the classes present, each 1; the rest NaN
  EXPECT_DOUBLE_EQ(occ3d.geometricIoU(), 1.0);
  // In OpenOcc labels the absent classes count 0: mIoU = sum over present n / (n + eps) / 16.
  const OccupancyVolume open = gt->withScheme(ClassScheme::OpenOcc);
  OccupancyConfusion c(ClassScheme::OpenOcc);
  c.add(open, open);
  const auto n = maskedCounts(open, open);
  double expected = 0.0;
  int present = 0;
  for (int l = 0; l < 16; ++l) {
    if (n[l] == 0) continue;
    expected += double(n[l]) / (double(n[l]) + kEps) / 16.0;
    ++present;
  }
  EXPECT_GE(present, 8);
  EXPECT_LT(present, 16);  // so the quirk shows: mIoU < 1 for a perfect prediction
  EXPECT_DOUBLE_EQ(c.meanIoU("openocc"), expected);
}

// An eroded copy (an occupied voxel whose +x neighbour is free becomes free) predicts a subset of
// the ground truth with the same labels: IoU_c = |pred_c| / |gt_c| and IoU_geo the same for
// occupied voxels, counted inside the camera mask.
TEST(OccupancyConfusion, RealFrameAgainstAnErodedCopy) {
  const auto gt = occ3dFixture();
  if (!gt) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  OccupancyVolume pred = *gt;
  const auto& s = gt->spec();
  for (int z = 0; z < s.dims.z(); ++z) {
    for (int y = 0; y < s.dims.y(); ++y) {
      for (int x = 0; x + 1 < s.dims.x(); ++x) {
        if (gt->label(x + 1, y, z) == occ3d::kFree) pred.setLabel(x, y, z, occ3d::kFree);
      }
    }
  }
  OccupancyConfusion c(ClassScheme::Occ3D);
  c.add(pred, *gt);
  const auto ng = maskedCounts(*gt, *gt), np = maskedCounts(pred, *gt);
  double sum = 0.0;
  int present = 0;
  std::int64_t occ_gt = 0, occ_pred = 0;
  for (int l = 0; l < occ3d::kFree; ++l) {
    occ_gt += ng[l];
    occ_pred += np[l];
    if (ng[l] == 0) continue;
    EXPECT_DOUBLE_EQ(c.iou(l, "occ3d"), double(np[l]) / double(ng[l])) << l;
    sum += double(np[l]) / double(ng[l]);
    ++present;
  }
  EXPECT_DOUBLE_EQ(c.meanIoU("occ3d"), sum / present);
  EXPECT_DOUBLE_EQ(c.geometricIoU(), double(occ_pred) / double(occ_gt));
  EXPECT_LT(c.geometricIoU(), 0.95);  // the erosion removed something
}

// eval-occ end to end: two frames in the Occ3D folder layout (the real frame, and an eroded copy as
// the second prediction), matched by token, give the numbers of one confusion matrix over both; a
// ground-truth frame without a prediction is an error.
TEST(SscEvaluation, FoldersAreMatchedByTokenIntoOneMatrix) {
  const auto occ = occ3dFixture();
  if (!occ) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  testing::TempDir dir;
  const auto put = [&](const std::string& frame, const OccupancyVolume& v) {
    std::filesystem::create_directories(dir / frame);
    writeOcc3d(dir / frame / "labels.npz", v);
  };
  put("gt/scene-1/tok_a", *occ);
  put("gt/scene-1/tok_b", *occ);
  put("pred/scene-1/tok_a", *occ);
  OccupancyVolume eroded = *occ;
  for (std::size_t i = 0; i + 1 < eroded.labels().size(); i += 2) eroded.labels()[i] = occ3d::kFree;
  put("pred/scene-1/tok_b", eroded);
  const SscEvaluation e = evaluateSsc(dir / "gt", dir / "pred", "occ3d");
  OccupancyConfusion expected(ClassScheme::Occ3D);
  expected.add(*occ, *occ);
  expected.add(eroded, *occ);
  EXPECT_EQ(e.frames, 2);
  EXPECT_DOUBLE_EQ(e.camera_mask.meanIoU("occ3d"), expected.meanIoU("occ3d"));
  EXPECT_EQ(e.camera_mask.voxelsCounted(), expected.voxelsCounted());
  EXPECT_GT(e.all_voxels.voxelsCounted(), e.camera_mask.voxelsCounted());
  const std::string md = toMarkdown(e);
  EXPECT_NE(md.find("| mIoU |"), std::string::npos);
  EXPECT_EQ(toJson(e)["frames"], 2);
  std::filesystem::remove_all(dir / "pred/scene-1/tok_b");
  OCCLOOP_EXPECT_THROW_WITH(evaluateSsc(dir / "gt", dir / "pred", "occ3d"), std::invalid_argument,
                            "no prediction for 1 of the 2 ground-truth samples", "tok_b");
}

// A label set's density against the truth and its flow error: FourVoxels' prediction marks 3
// occupied of the truth's 3 (1.0; 2 of 3 with one car dropped); flow counts the voxels that both
// label foreground: voxel 0 (error 1 m/s) and voxel 3 (error 2 m/s), not voxel 2 (free in the
// truth) or voxel 1 (free in the prediction).
TEST(SscEvaluation, RelativeDensityAndFlowEndPointErrorOnWorkedVoxels) {
  FourVoxels v;
  OccupancyConfusion c(ClassScheme::OpenOcc);
  c.add(v.pred, v.gt, false);
  EXPECT_DOUBLE_EQ(c.relativeDensity(), 1.0);
  OccupancyVolume fewer = v.pred;
  fewer.setLabel(2, 0, 0, openocc::kFree);
  OccupancyConfusion d(ClassScheme::OpenOcc);
  d.add(fewer, v.gt, false);
  EXPECT_DOUBLE_EQ(d.relativeDensity(), 2.0 / 3.0);
  EXPECT_TRUE(std::isnan(OccupancyConfusion(ClassScheme::OpenOcc).relativeDensity()));

  auto& gf = v.gt.enableFlow();
  gf[0] = {1, 0};
  gf[1] = {1, 0};
  gf[3] = {0, 2};
  auto& pf = v.pred.enableFlow();
  pf[0] = {1, 1};
  pf[2] = {5, 5};
  testing::TempDir dir;
  for (const auto& [side, vol] : {std::pair{"gt", &v.gt}, std::pair{"pred", &v.pred}}) {
    std::filesystem::create_directories(dir / side / "scene-1");
    writeOpenOccV1(dir / side / "scene-1" / "000", *vol);
    OpenOccIndex index;
    index.spec = v.spec;
    index.frame = VolumeFrame::Ego;
    index.entries.push_back({"scene-1", "tok", "scene-1/000_occ.npy", "scene-1/000_flow.npy", {}});
    writeOpenOccIndex(dir / side / "index.json", index);
  }
  const SscEvaluation e = evaluateSsc(dir / "gt" / "index.json", dir / "pred" / "index.json", "openocc");
  EXPECT_EQ(e.flow.voxels, 2);
  EXPECT_NEAR(e.flow.mean(), 1.5, 1e-6);
  EXPECT_NEAR(toJson(e)["flow_epe"]["mean_m_per_s"].get<double>(), 1.5, 1e-6);
  EXPECT_DOUBLE_EQ(toJson(e)["all_voxels"]["relative_density"].get<double>(), 1.0);
}

// The irregular-object study on a worked case: a truck box (x 2.1-6.1, y 3.1-5.1, z 0.6-2.6 on a
// 1 m grid) holds 4 x 2 x 2 voxel centres; the truth's truck is its lower layer (8 voxels) and one
// trailer voxel elsewhere. Truck IoU 8 / 16; trailer 0; construction vehicle absent from both (0 in
// the openocc mean, left out of the occ3d nanmean). A detection below the score floor is dropped.
TEST(IrregularObjects, BoxesVoxelizedByTheirCentresAndScoredOnTheThreeClasses) {
  const VoxelGridSpec g = VoxelGridSpec::fromRange({0, 0, 0}, {8, 8, 4}, {1, 1, 1});
  DetectionBox truck;
  truck.translation = {4.1, 4.1, 1.6};
  truck.size_wlh = {2.0, 4.0, 2.0};
  truck.name = DetectionClass::Truck;
  DetectionBox weak = truck;
  weak.translation = {1.0, 1.0, 1.0};
  weak.name = DetectionClass::Car;
  weak.score = 0.1;
  const OccupancyVolume boxes = voxelizeBoxes({truck, weak}, SE3(), g, VolumeFrame::Ego, 0.3);
  EXPECT_EQ(boxes.classCounts()[openocc::kTruck], 16);
  EXPECT_EQ(boxes.classCounts()[openocc::kCar], 0);
  OccupancyVolume gt(g, VolumeFrame::Ego, ClassScheme::OpenOcc);
  for (int x = 2; x <= 5; ++x) {
    for (int y = 3; y <= 4; ++y) gt.setLabel(x, y, 1, openocc::kTruck);
  }
  gt.setLabel(0, 7, 0, openocc::kTrailer);
  OccupancyConfusion c(ClassScheme::OpenOcc);
  c.add(boxes, gt, false);
  const IrregularObjectScores open = irregularObjectScores(c, "openocc");
  EXPECT_NEAR(open.iou[0], 0.5, 1e-6);
  EXPECT_NEAR(open.iou[1], 0.0, 1e-9);
  EXPECT_NEAR(open.miou, 0.5 / 3, 1e-6);
  OccupancyConfusion c3(ClassScheme::Occ3D);
  c3.add(boxes.withScheme(ClassScheme::Occ3D), gt.withScheme(ClassScheme::Occ3D), false);
  const IrregularObjectScores o3 = irregularObjectScores(c3, "occ3d");
  EXPECT_NEAR(o3.iou[0], 0.5, 1e-9);
  EXPECT_TRUE(std::isnan(o3.iou[2]));
  EXPECT_NEAR(o3.miou, 0.25, 1e-9);
}

// Intervals over scenes: the scenes' matrices are resampled whole. Two scenes, one predicted
// exactly and one with the FourVoxels errors: a draw holds 0, 1 or 2 copies of the perfect scene,
// so the interval runs from the imperfect scene alone to the perfect one alone, around the pooled
// value; one scene has no interval.
TEST(SscEvaluation, IntervalsOverScenesResampleWholeScenes) {
  FourVoxels f;
  SscEvaluation e("openocc");
  OccupancyConfusion perfect(ClassScheme::OpenOcc), imperfect(ClassScheme::OpenOcc);
  perfect.add(f.gt, f.gt);
  imperfect.add(f.pred, f.gt);
  e.per_scene.emplace("scene-a", perfect);
  e.camera_mask = perfect;
  const SscSceneIntervals one = sceneIntervals(e);
  EXPECT_EQ(one.scenes, 1u);
  EXPECT_TRUE(std::isnan(one.iou_geo[0]));
  e.per_scene.emplace("scene-b", imperfect);
  e.camera_mask += imperfect;
  const SscSceneIntervals ci = sceneIntervals(e, 400, 7);
  EXPECT_DOUBLE_EQ(ci.iou_geo[0], imperfect.geometricIoU());  // 1 in 4 draws is the imperfect scene twice
  EXPECT_DOUBLE_EQ(ci.iou_geo[1], 1.0);
  EXPECT_LT(ci.iou_geo[0], e.camera_mask.geometricIoU());
  EXPECT_DOUBLE_EQ(e.camera_mask.geometricIoU(), 5.0 / 7.0);  // TP 3 + 2, FP + FN 2
  EXPECT_NEAR(ci.miou[1], perfect.meanIoU("openocc"), 1e-6);  // twice the counts: the epsilon weighs half
  // The same seed, the same interval.
  EXPECT_EQ(sceneIntervals(e, 400, 7).miou, ci.miou);
}

// A prediction against another, paired by scene: A exact on both scenes, B exact on scene-a and
// with the FourVoxels errors on scene-b. Every draw gives A 1; B's IoU_geo runs from 1 (scene-a
// twice, 1 draw in 4: the difference 0) to the imperfect scene alone (scene-b twice: 1 - its
// IoU_geo), so those are the interval's ends around the pooled 1 - 5/7. A higher on scene-b only.
TEST(SscEvaluation, APairedComparisonDrawsTheSameScenesForBoth) {
  FourVoxels f;
  OccupancyConfusion perfect(ClassScheme::OpenOcc), imperfect(ClassScheme::OpenOcc);
  perfect.add(f.gt, f.gt);
  imperfect.add(f.pred, f.gt);
  SscEvaluation a("openocc"), b("openocc");
  a.per_scene.emplace("scene-a", perfect);
  a.per_scene.emplace("scene-b", perfect);
  a.camera_mask = perfect;
  a.camera_mask += perfect;
  b.per_scene.emplace("scene-a", perfect);
  b.per_scene.emplace("scene-b", imperfect);
  b.camera_mask = perfect;
  b.camera_mask += imperfect;
  const SscPairedComparison c = comparePaired(a, b, 400, 7);
  EXPECT_DOUBLE_EQ(c.iou_geo, 1.0 - 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(c.iou_geo_ci[0], 0.0);
  EXPECT_DOUBLE_EQ(c.iou_geo_ci[1], 1.0 - imperfect.geometricIoU());
  EXPECT_GT(c.miou, 0.0);
  EXPECT_EQ(c.miou_higher, 1u);
  EXPECT_EQ(c.iou_geo_higher, 1u);
  EXPECT_EQ(c.scenes, 2u);
  const SscPairedComparison self = comparePaired(b, b, 400, 7);
  EXPECT_EQ(self.miou, 0.0);
  EXPECT_EQ(self.iou_geo_ci, (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(self.miou_higher, 0u);
  EXPECT_NE(toMarkdown(c, "b.json").find("| IoU_geo | 28.57 | [0.00, "), std::string::npos) << toMarkdown(c, "b.json");
  EXPECT_EQ(toJson(c)["scenes_miou_higher"], 1);
  b.per_scene.erase("scene-b");
  b.per_scene.emplace("scene-c", imperfect);
  OCCLOOP_EXPECT_THROW_WITH(comparePaired(a, b), std::invalid_argument, "scene scene-b is in one evaluation");
  OCCLOOP_EXPECT_THROW_WITH(comparePaired(a, SscEvaluation("occ3d")), std::invalid_argument, "conventions openocc and occ3d");
}

}  // namespace
}  // namespace occloop
