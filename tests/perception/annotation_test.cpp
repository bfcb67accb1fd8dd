// The OpenOcc annotation pipeline (perception/annotation/): box interpolation, the majority vote,
// label propagation and hole filling on worked cases, a hand-built log whose moving car
// accumulates sharp in its box frame and smeared in the global frame, bad input, and the real
// fixture frame read back through the OpenOcc v1 and Occ3D readers.

#include <gtest/gtest.h>

#include <cmath>

#include "core/classes/class_tables.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/lidar_io.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/nuscenes/table_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "perception/annotation/annotate_occ.hpp"
#include "perception/annotation/box_track.hpp"
#include "perception/annotation/key_frame_annotator.hpp"
#include "perception/annotation/scene_sweeps.hpp"
#include "perception/annotation/voxel_votes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {
namespace fs = std::filesystem;
namespace ns = nuscenes;

Box3D carBox(double x, double yaw = 0.0) {
  Box3D b;
  b.center = {x, 5.0, 0.85};
  b.size = {4.0, 2.0, 1.7};
  b.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  b.velocity = {10.0, 0.0, 0.0};
  return b;
}

TEST(BoxTrack, InterpolatesPositionLinearlyAndYawSphericallyAndHoldsTheEnds) {
  BoxTrack track;
  track.add(1'500'000, carBox(15.0, 0.4));
  track.add(1'000'000, carBox(10.0, 0.0));
  const auto mid = track.at(1'250'000, 0);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->center.x(), 12.5, 1e-9);
  EXPECT_NEAR(mid->yaw(), 0.2, 1e-9);
  EXPECT_NEAR(track.at(1'100'000, 0)->center.x(), 11.0, 1e-9);
  EXPECT_NEAR(track.at(900'000, 200'000)->center.x(), 10.0, 1e-9);  // held before the first key
  EXPECT_FALSE(track.at(900'000, 50'000));                          // too long before it
  EXPECT_FALSE(track.at(1'800'000, 250'000));
}

// A 5 x 5 x 3 grid of 1 m voxels.
VoxelGridSpec smallGrid() { return VoxelGridSpec::fromRange({0, 0, 0}, {5, 5, 3}, {1, 1, 1}); }

TEST(VoxelVotes, TheMajorityOfLabelledPointsWinsAndUnlabelledOnlyVoxelsWait) {
  const VoxelGridSpec g = smallGrid();
  VoxelVotes votes(g);
  const std::int64_t a = g.flatIndex(1, 1, 0), b = g.flatIndex(3, 3, 1), c = g.flatIndex(2, 2, 2);
  for (int i = 0; i < 3; ++i) votes.add(a, openocc::kSidewalk);
  for (int i = 0; i < 2; ++i) votes.add(a, openocc::kDriveableSurface);
  for (int i = 0; i < 9; ++i) votes.add(a, kUnlabelled);  // unlabelled points do not vote
  votes.add(b, openocc::kManmade);
  votes.add(b, openocc::kVegetation);  // a tie: the lower class
  votes.add(c, kUnlabelled);
  const auto labels = votes.majority();
  EXPECT_EQ(labels[a], openocc::kSidewalk);
  EXPECT_EQ(labels[b], openocc::kManmade);
  EXPECT_EQ(labels[c], kUnlabelled);
  EXPECT_EQ(labels[g.flatIndex(0, 0, 0)], openocc::kFree);
}

TEST(VoxelVotes, ObjectPointsRememberTheObjectWithTheMostPoints) {
  const VoxelGridSpec g = smallGrid();
  VoxelVotes votes(g);
  const std::int64_t v = g.flatIndex(2, 2, 1);
  votes.addObjectPoint(v, openocc::kCar, 4);
  for (int i = 0; i < 3; ++i) votes.addObjectPoint(v, openocc::kCar, 7);
  votes.addObjectPoint(v, openocc::kCar, 9);
  EXPECT_EQ(votes.dominantObject(v), 7);
  EXPECT_EQ(votes.dominantObject(g.flatIndex(0, 0, 0)), -1);
}

TEST(VoxelVotes, PropagationTakesTheNearestShellsMajorityAndDropsWhatHasNone) {
  const VoxelGridSpec g = smallGrid();
  std::vector<std::uint8_t> labels(std::size_t(g.numVoxels()), openocc::kFree);
  labels[g.flatIndex(2, 2, 1)] = kUnlabelled;
  // Shell 1: one terrain voxel; shell 2: two vegetation voxels. The nearest shell decides.
  labels[g.flatIndex(3, 2, 1)] = openocc::kTerrain;
  labels[g.flatIndex(0, 2, 1)] = openocc::kVegetation;
  labels[g.flatIndex(4, 2, 1)] = openocc::kVegetation;
  labels[g.flatIndex(0, 0, 2)] = kUnlabelled;  // 2 voxels from vegetation (0,2,1): found at radius 2
  labels[g.flatIndex(4, 4, 0)] = kUnlabelled;  // nothing labelled within 1 voxel
  std::vector<std::uint8_t> r1 = labels, r2 = labels;
  propagateLabels(g, r1, 1);
  propagateLabels(g, r2, 2);
  EXPECT_EQ(r1[g.flatIndex(2, 2, 1)], openocc::kTerrain);
  EXPECT_EQ(r1[g.flatIndex(0, 0, 2)], openocc::kFree);
  EXPECT_EQ(r2[g.flatIndex(0, 0, 2)], openocc::kVegetation);
  EXPECT_EQ(r1[g.flatIndex(4, 4, 0)], openocc::kFree);
}

TEST(VoxelVotes, HoleFillingFillsAOneVoxelHoleAndNotAKerb) {
  const VoxelGridSpec g = VoxelGridSpec::fromRange({0, 0, 0}, {8, 8, 2}, {1, 1, 1});
  std::vector<std::uint8_t> labels(std::size_t(g.numVoxels()), openocc::kFree);
  // Layer 0: road over x < 4 with a hole at (2, 3); layer 1: a sidewalk (kerb) over x >= 5.
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 4; ++x) labels[g.flatIndex(x, y, 0)] = openocc::kDriveableSurface;
    for (int x = 5; x < 8; ++x) labels[g.flatIndex(x, y, 1)] = openocc::kSidewalk;
  }
  labels[g.flatIndex(2, 3, 0)] = openocc::kFree;
  fillGroundHoles(g, labels, 6, 2);
  EXPECT_EQ(labels[g.flatIndex(2, 3, 0)], openocc::kDriveableSurface);
  EXPECT_EQ(labels[g.flatIndex(4, 3, 0)], openocc::kFree);  // beside the road's edge: 3 of 8
  EXPECT_EQ(labels[g.flatIndex(4, 3, 1)], openocc::kFree);  // in front of the kerb: 3 of 8
  EXPECT_EQ(labels[g.flatIndex(6, 3, 0)], openocc::kFree);  // under the sidewalk: no ground beside it
}

// ---- A hand-built log: a static ego, a car passing at 10 m/s, sweeps at 10 Hz between key frames
// at 1.0 s and 1.5 s; lidarseg at the key frames only.

constexpr std::uint8_t kSegCar = 17, kSegRoad = 24, kSegManmade = 28;
const Eigen::Vector3d kLidar(0.94, 0.0, 1.84);

// Points on the car's faces towards the LiDAR (its -y side and its top), box frame; each sweep
// gets its own offset so that sweeps together are denser than one.
std::vector<Eigen::Vector3d> carSurface(int sweep) {
  std::vector<Eigen::Vector3d> pts;
  const double off = 0.2 * (sweep % 5);
  for (double x = -1.95 + off; x < 2.0; x += 1.0) {
    for (double z = -0.8 + off; z < 0.85; z += 0.8) pts.emplace_back(x, -1.0, z);
    for (double y = -0.95; y < 1.0; y += 0.5) pts.emplace_back(x, y, 0.85);
  }
  return pts;
}

// An animal (a category no class evaluates) standing 0.15 m from the car's path, annotated at both
// samples; it comes before the car in the tables.
void addAnimalBesideThePath(ns::Tables& t, const ns::Token& s0, const ns::Token& s1) {
  using ns::Token;
  const Token animal = Token::fromName("animal"), dog = Token::fromName("dog"), d0 = Token::fromName("d0"),
              d1 = Token::fromName("d1");
  t.category.push_back({animal, "animal", "animals", 1});
  t.category.push_back({Token::fromName("manmade"), "static.manmade", "a post", kSegManmade});
  t.instance.push_back({dog, animal, 2, d0, d1});
  for (int k = 0; k < 2; ++k) {
    t.sample_annotation.push_back({k ? d1 : d0, k ? s1 : s0, dog, Token::fromString("4"), {}, {15.0, 3.6, 0.25},
                                   {0.5, 1.0, 0.5}, {1, 0, 0, 0}, k ? d0 : Token{}, k ? Token{} : d1, 0, 0});
  }
}

// Sweep `i`'s points (global frame = the static ego's frame) and their lidarseg categories: the
// road under the car's path, the car at the sweep's time and, with the animal, a post 0.1 m beside
// its box.
void sweepPoints(int i, const BoxTrack& car, bool with_animal, std::vector<Eigen::Vector3d>& pts,
                 std::vector<std::uint8_t>& seg) {
  for (double x = 4.0; x < 22.0; x += 0.5) {
    for (double y = 2.0; y < 8.0; y += 0.5) {
      pts.emplace_back(x + 0.05 * i, y, 0.0);  // the ground the car's box stands on
      seg.push_back(kSegRoad);
    }
  }
  const Box3D box = *car.at(1'000'000 + 100'000 * i, 0);
  for (const auto& p : carSurface(i)) {
    pts.push_back(box.pose() * p);
    seg.push_back(kSegCar);
  }
  if (with_animal) {
    pts.emplace_back(15.0, 3.25, 0.3);
    seg.push_back(kSegManmade);
  }
}

void writeSweepFiles(const fs::path& root, const std::string& file, const std::vector<Eigen::Vector3d>& pts) {
  LidarPointCloud cloud;
  cloud.xyz.resize(3, Eigen::Index(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) cloud.xyz.col(Eigen::Index(k)) = (pts[k] - kLidar).cast<float>();
  cloud.intensity.assign(pts.size(), 10.f);
  cloud.ring.assign(pts.size(), 0);
  fs::create_directories(root / "samples" / "LIDAR_TOP");
  writePcdBin(root / file, cloud);
}

// `with_animal`: addAnimalBesideThePath.
void writeMovingCarLog(const fs::path& root, bool wrong_lidarseg = false, bool with_animal = false) {
  ns::Tables t;
  using ns::Token;
  const Token log = Token::fromName("log"), scene = Token::fromName("scene"), sensor = Token::fromName("lidar"),
              calib = Token::fromName("calib"), car = Token::fromName("car"), inst = Token::fromName("inst");
  t.log.push_back({log, "log", "occloop", "2026-12-24", "test"});
  t.sensor.push_back({sensor, "LIDAR_TOP", "lidar"});
  t.calibrated_sensor.push_back({calib, sensor, {kLidar.x(), kLidar.y(), kLidar.z()}, {1, 0, 0, 0}, {}});
  t.category.push_back({car, "vehicle.car", "cars", kSegCar});
  t.category.push_back({Token::fromName("road"), "flat.driveable_surface", "road", kSegRoad});
  t.visibility.push_back({Token::fromString("4"), "v80-100", "mostly visible"});
  const Token s0 = Token::fromName("s0"), s1 = Token::fromName("s1");
  t.sample.push_back({s0, 1'000'000, Token{}, s1, scene});
  t.sample.push_back({s1, 1'500'000, s0, Token{}, scene});
  t.scene.push_back({scene, log, 2, s0, s1, "scene-0001", "a passing car"});
  const Token a0 = Token::fromName("a0"), a1 = Token::fromName("a1");
  if (with_animal) addAnimalBesideThePath(t, s0, s1);
  t.instance.push_back({inst, car, 2, a0, a1});
  for (int k = 0; k < 2; ++k) {
    const Box3D b = carBox(10.0 + 5.0 * k);
    t.sample_annotation.push_back({k ? a1 : a0, k ? s1 : s0, inst, Token::fromString("4"), {},
                                   {b.center.x(), b.center.y(), b.center.z()}, Box3D::sizeToNuScenes(b.size), {1, 0, 0, 0},
                                   k ? a0 : Token{}, k ? Token{} : a1, 10, 0});
  }
  BoxTrack track;
  track.add(1'000'000, carBox(10.0));
  track.add(1'500'000, carBox(15.0));
  for (int i = 0; i <= 5; ++i) {
    const Token sd = Token::fromName("sd" + std::to_string(i)), ego = Token::fromName("ego" + std::to_string(i));
    const std::int64_t ts = 1'000'000 + 100'000 * i;
    const bool key = i == 0 || i == 5;
    t.ego_pose.push_back({ego, ts, {0, 0, 0}, {1, 0, 0, 0}});
    const std::string file = "samples/LIDAR_TOP/" + std::to_string(i) + ".pcd.bin";
    t.sample_data.push_back({sd, i == 0 ? s0 : s1, ego, calib, ts, "pcd", key, 0, 0, file,
                             i ? Token::fromName("sd" + std::to_string(i - 1)) : Token{},
                             i < 5 ? Token::fromName("sd" + std::to_string(i + 1)) : Token{}});
    std::vector<Eigen::Vector3d> pts;
    std::vector<std::uint8_t> seg;
    sweepPoints(i, track, with_animal, pts, seg);
    writeSweepFiles(root, file, pts);
    if (!key) continue;
    const std::string seg_file = "lidarseg/v1.0-test/" + sd.str() + "_lidarseg.bin";
    fs::create_directories(root / "lidarseg" / "v1.0-test");
    if (wrong_lidarseg && i == 5) seg.pop_back();
    writeLidarseg(root / seg_file, seg);
    t.lidarseg.push_back({Token::fromName("seg" + std::to_string(i)), sd, seg_file});
  }
  ns::writeTables(t, root / "v1.0-test");
}

AnnotationConfig testConfig() {
  AnnotationConfig cfg;
  cfg.steps.camera_mask = false;  // the log has no cameras
  cfg.threads = 1;
  return cfg;
}

// The x extent (m) of the voxels with `label` above the road (z >= 0.5 m in the ego frame) near the car's lane.
struct Extent {
  double lo = 1e9, hi = -1e9;
  int voxels = 0;
  double length() const { return voxels ? hi - lo : 0.0; }
};
Extent occupiedAboveRoad(const OccupancyVolume& v, std::optional<std::uint8_t> label) {
  Extent e;
  for (std::int64_t f = 0; f < v.spec().numVoxels(); ++f) {
    const std::uint8_t l = v.labels()[std::size_t(f)];
    if (l == openocc::kFree || (label && l != *label)) continue;
    const Eigen::Vector3d c = v.spec().centerOf(v.spec().unflatten(f));
    if (c.z() < 0.5 || c.y() < 3.0 || c.y() > 7.0) continue;
    e.lo = std::min(e.lo, c.x());
    e.hi = std::max(e.hi, c.x());
    ++e.voxels;
  }
  return e;
}

OccupancyVolume annotateLastKeyFrame(const ns::Dataset& ds, const AnnotationConfig& cfg) {
  const ns::Scene& scene = ds.tables().scene.front();
  const SceneSweeps sweeps = loadSceneSweeps(ds, scene, cfg);
  const KeyFrameAnnotator annotator(sweeps, cfg);
  const ns::Sample& last = *ds.samplesOf(scene).back();
  KeyFrameInput in;
  for (const auto* a : ds.annotationsOf(last)) in.boxes.push_back(ds.box(*a));
  in.sweep = sweeps.sweeps.size() - 1;
  // An ego-frame grid (the ego stands at the origin) in 0.5 m voxels.
  const AnnotationTarget target{VoxelGridSpec::fromRange({-10, -10, -1}, {30, 10, 3}, {0.5, 0.5, 0.5}), VolumeFrame::Ego, SE3()};
  return annotator.annotate(in, target);
}

TEST(AnnotateOcc, AMovingCarAccumulatesSharpInItsBoxFrameAndSmearsInTheGlobalFrame) {
  testing::TempDir dir;
  writeMovingCarLog(dir.path());
  const ns::Dataset ds = ns::Dataset::load(dir.path(), "v1.0-test");
  AnnotationConfig cfg = testConfig();
  const OccupancyVolume sharp = annotateLastKeyFrame(ds, cfg);
  const Extent car = occupiedAboveRoad(sharp, openocc::kCar);
  // The car at 1.5 s spans x 13-17: its voxels stay within the box and its margin.
  EXPECT_GT(car.voxels, 20);
  EXPECT_GE(car.lo, 12.5);
  EXPECT_LE(car.hi, 17.5);
  EXPECT_EQ(occupiedAboveRoad(sharp, std::nullopt).voxels, car.voxels);  // nothing else above the road
  // Flow: the box's velocity on the car's voxels.
  ASSERT_TRUE(sharp.hasFlow());
  for (std::int64_t f = 0; f < sharp.spec().numVoxels(); ++f) {
    if (sharp.labels()[std::size_t(f)] == openocc::kCar) {
      EXPECT_NEAR(sharp.flow()[std::size_t(f)].x(), 10.0, 1e-4);
    }
  }
  // The object's points of every sweep are denser than those of its key frame alone.
  AnnotationConfig own = cfg;
  own.steps.object_accumulation = false;
  EXPECT_LT(occupiedAboveRoad(annotateLastKeyFrame(ds, own), openocc::kCar).voxels, car.voxels);

  AnnotationConfig no_split = cfg;
  no_split.steps.split = false;
  const Extent smear = occupiedAboveRoad(annotateLastKeyFrame(ds, no_split), std::nullopt);
  EXPECT_GT(smear.length(), car.length() + 3.0);  // the car's path from x 8 to 17
  EXPECT_LT(smear.lo, 10.0);
}

TEST(AnnotateOcc, KeyFrameLidarAloneIsSparserAndRoadLabelsComeFromLidarseg) {
  testing::TempDir dir;
  writeMovingCarLog(dir.path());
  const ns::Dataset ds = ns::Dataset::load(dir.path(), "v1.0-test");
  AnnotationConfig cfg = testConfig();
  const OccupancyVolume full = annotateLastKeyFrame(ds, cfg);
  cfg.steps.accumulate = false;
  const OccupancyVolume sparse = annotateLastKeyFrame(ds, cfg);
  EXPECT_LT(sparse.numOccupied(), full.numOccupied());
  EXPECT_GT(full.classCounts()[openocc::kDriveableSurface], 100);
}

// The box's margin does not reach below its bottom face: the road under and beside the car stays
// background (it would join the car and fill its footprint's ring with car voxels).
TEST(AnnotateOcc, TheGroundUnderABoxStaysBackground) {
  testing::TempDir dir;
  writeMovingCarLog(dir.path());
  const ns::Dataset ds = ns::Dataset::load(dir.path(), "v1.0-test");
  const SceneSweeps sweeps = loadSceneSweeps(ds, ds.tables().scene.front(), testConfig());
  int road = 0, car = 0;
  for (const SweepPoints& s : sweeps.sweeps) {
    for (std::size_t i = 0; i < s.label.size(); ++i) {
      if (s.label[i] == openocc::kDriveableSurface) {
        ++road;
        EXPECT_LT(s.object[i], 0) << "a road point at " << s.xyz.col(Eigen::Index(i)).transpose() << " joined the car";
      } else if (s.label[i] == openocc::kCar) {
        car += s.object[i] >= 0;
      }
    }
  }
  EXPECT_GT(road, 500);
  EXPECT_GT(car, 50);  // the car's own points are the car's
  // With a margin below the box too, the road around the wheels joins the car.
  AnnotationConfig below = testConfig();
  below.box_margin_below_m = 0.2;
  const SceneSweeps wide = loadSceneSweeps(ds, ds.tables().scene.front(), below);
  int joined = 0;
  for (const SweepPoints& s : wide.sweeps) {
    for (std::size_t i = 0; i < s.label.size(); ++i) joined += s.label[i] == openocc::kDriveableSurface && s.object[i] >= 0;
  }
  EXPECT_GT(joined, 10);
}

// An object of no evaluated class claims no margin: a post 0.1 m beside the animal's box stays
// background, and the car's side, 0.15 m from it, stays the car's (a point in a box itself goes to
// that box before another's margin).
TEST(AnnotateOcc, AnIgnoredObjectDoesNotTakeTheCarsPointsBesideIt) {
  testing::TempDir dir;
  writeMovingCarLog(dir.path(), false, /*with_animal=*/true);
  const ns::Dataset ds = ns::Dataset::load(dir.path(), "v1.0-test");
  const SceneSweeps sweeps = loadSceneSweeps(ds, ds.tables().scene.front(), testConfig());
  ASSERT_EQ(sweeps.objects.size(), 2u);
  ASSERT_EQ(sweeps.objects[0].label, kIgnoredLabel);  // the animal, first in scene order
  int car_points = 0, posts = 0;
  for (const SweepPoints& s : sweeps.sweeps) {
    for (std::size_t i = 0; i < s.label.size(); ++i) {
      if (s.label[i] == openocc::kManmade) {
        EXPECT_LT(s.object[i], 0) << "the post went to object " << s.object[i];
        ++posts;
      }
      if (s.label[i] != openocc::kCar) continue;
      EXPECT_EQ(s.object[i], 1) << "a car point at " << s.xyz.col(Eigen::Index(i)).transpose() << " went to object "
                                << s.object[i];
      ++car_points;
    }
  }
  EXPECT_GT(car_points, 50);
  EXPECT_EQ(posts, 2);  // the two key frames' (the sweeps between have no lidarseg)
}

TEST(AnnotateOcc, ALidarsegFileOfTheWrongLengthNamesTheSceneAndTheToken) {
  testing::TempDir dir;
  writeMovingCarLog(dir.path(), /*wrong_lidarseg=*/true);
  const ns::Dataset ds = ns::Dataset::load(dir.path(), "v1.0-test");
  try {
    loadSceneSweeps(ds, ds.tables().scene.front(), testConfig());
    FAIL() << "no error";
  } catch (const ns::DatasetError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scene-0001"), std::string::npos) << msg;
    EXPECT_NE(msg.find(ns::Token::fromName("sd5").str()), std::string::npos) << msg;
    EXPECT_NE(msg.find("labels"), std::string::npos) << msg;
  }
}

TEST(AnnotateOcc, ResumesFinishedScenesAndRefusesAFolderOfAnotherConfig) {
  testing::TempDir dir;
  writeMovingCarLog(dir / "data");
  const ns::Dataset ds = ns::Dataset::load(dir / "data", "v1.0-test");
  const AnnotationConfig cfg = testConfig();
  AnnotationRequest req;
  req.out = dir / "out";
  const AnnotationSummary first = annotateDataset(ds, cfg, req);
  EXPECT_EQ(first.scenes_done, 1);
  EXPECT_EQ(first.key_frames, 2);
  const AnnotationSummary again = annotateDataset(ds, cfg, req);
  EXPECT_EQ(again.scenes_reused, 1);
  EXPECT_EQ(again.occupied_voxels, first.occupied_voxels);
  // Both layouts read back.
  const fs::path index_file = req.out / "openocc_v1" / "occ_gt_all.json";
  const OpenOccIndex index = readOpenOccIndex(index_file);
  ASSERT_EQ(index.entries.size(), 2u);
  const OccupancyVolume v1 = readOpenOccV1Entry(index_file, index, index.entries[1]);
  EXPECT_GT(v1.classCounts()[openocc::kCar], 0);
  const OccupancyVolume o3 = readOcc3d(req.out / "occ3d" / "gts" / "scene-0001" / index.entries[1].sample_token / "labels.npz");
  EXPECT_TRUE(o3.hasLidarMask());
  EXPECT_GT(o3.numOccupied(), 0);
  AnnotationConfig other = cfg;
  other.box_margin_m = 0.5;
  EXPECT_THROW(annotateDataset(ds, other, req), std::runtime_error);
}

TEST(AnnotateOcc, AGridThatDoesNotHoldTheEgoNamesTheSceneAndTheTokenAndFinishesNothing) {
  testing::TempDir dir;
  writeMovingCarLog(dir / "data");
  const ns::Dataset ds = ns::Dataset::load(dir / "data", "v1.0-test");
  AnnotationConfig cfg = testConfig();
  cfg.grid = "custom";
  cfg.custom_grid.min = {5, -10, -3};
  cfg.custom_grid.max = {30, 10, 3};
  EXPECT_EQ(annotationConfigProblem(cfg), "");
  AnnotationRequest req;
  req.out = dir / "out";
  try {
    annotateDataset(ds, cfg, req);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scene-0001"), std::string::npos) << msg;
    EXPECT_NE(msg.find(ns::Token::fromName("sd0").str()), std::string::npos) << msg;
    EXPECT_NE(msg.find("does not hold the ego"), std::string::npos) << msg;
  }
  EXPECT_FALSE(fs::exists(req.out / "scenes" / "scene-0001.json"));
  EXPECT_FALSE(fs::exists(req.out / "openocc_v1" / "scene-0001"));
  cfg.custom_grid.max = {5, 10, 3};
  EXPECT_NE(annotationConfigProblem(cfg).find("max[0]"), std::string::npos);
  cfg.grid = "openocc_v2_fine";
  EXPECT_NE(annotationConfigProblem(cfg).find("neither custom nor a grid preset"), std::string::npos);
}

TEST(AnnotateOcc, TheFixtureFrameGetsForegroundFromItsBoxesAndRoundTrips) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  const ns::Dataset ds = ns::Dataset::load(*root, "v1.0-mini");
  testing::TempDir dir;
  AnnotationConfig cfg;
  cfg.threads = 1;
  AnnotationRequest req;
  req.out = dir / "out";
  const AnnotationSummary s = annotateDataset(ds, cfg, req);
  EXPECT_EQ(s.key_frames, 1);
  EXPECT_FALSE(s.warnings.empty());  // one sweep only: no sweeps between key frames
  const fs::path index_file = req.out / "openocc_v1" / "occ_gt_all.json";
  const OpenOccIndex index = readOpenOccIndex(index_file);
  ASSERT_EQ(index.entries.size(), 1u);
  const OccupancyVolume v = readOpenOccV1Entry(index_file, index, index.entries[0]);
  const auto counts = v.classCounts();
  std::int64_t foreground = 0;
  for (int c = 0; c < openocc::kFirstBackground; ++c) foreground += counts[std::size_t(c)];
  EXPECT_GT(foreground, 100);
  EXPECT_GT(counts[openocc::kCar], 0);
  EXPECT_TRUE(fs::exists(req.out / "openocc_v1" / index.entries[0].invalid));  // the camera mask
  const OccupancyVolume o3 = readOcc3d(req.out / "occ3d" / "gts" / index.entries[0].scene / index.entries[0].sample_token / "labels.npz");
  EXPECT_TRUE(o3.hasCameraMask());
}

}  // namespace
}  // namespace occloop
