// The synthetic logs read back through the same nuScenes reader as real data.

#include "sim/synth/synth_logs.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/classes/class_tables.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/formats/bev_segmentation_io.hpp"
#include "core/formats/npy.hpp"
#include "core/math/hash.hpp"
#include "perception/metrics/bev_segmentation_metrics.hpp"
#include "perception/metrics/ssc_evaluation.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

class SynthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const auto cfg = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
    summary_ = new SynthSummary(generateSynthLogs(cfg, dir_->path(), testing::projectRoot()));
  }
  static void TearDownTestSuite() {
    delete summary_;
    delete dir_;
  }
  static testing::TempDir* dir_;
  static SynthSummary* summary_;
};
testing::TempDir* SynthTest::dir_ = nullptr;
SynthSummary* SynthTest::summary_ = nullptr;

TEST_F(SynthTest, TablesReadBackWithoutProblems) {
  nuscenes::DatasetOptions opts;
  opts.check_files = true;
  const auto ds = nuscenes::Dataset::load(dir_->path(), "v1.0-synth", opts);
  EXPECT_TRUE(ds.problems().empty()) << ds.problems().front();
  const auto& t = ds.tables();
  EXPECT_EQ(t.scene.size(), 2u);
  EXPECT_EQ(t.sample.size(), static_cast<std::size_t>(summary_->key_frames));
  EXPECT_GE(t.sample.size(), 12u);  // 2 scenes of 3 s at 2 Hz: 7 key frames each
  EXPECT_EQ(t.category.size(), 32u);
  EXPECT_EQ(t.lidarseg.size(), t.sample.size());
  EXPECT_GT(t.sample_annotation.size(), 20u);
  EXPECT_EQ(summary_->train_scenes.size(), 1u);
  for (const auto& sc : t.scene) EXPECT_EQ(ds.samplesOf(sc).size(), static_cast<std::size_t>(sc.nbr_samples));
  // The six cameras at every key frame (tiny.yaml renders them at 1/8 scale: 200 x 112).
  int camera_rows = 0;
  for (const auto& sd : t.sample_data) {
    if (ds.sensorOf(sd).modality != "camera") continue;
    ++camera_rows;
    EXPECT_EQ(sd.width, 200);
    EXPECT_EQ(ds.camera(sd).width, 200);
  }
  EXPECT_EQ(camera_rows, 6 * static_cast<int>(t.sample.size()));
  const auto* front = ds.sampleDataOf(t.sample.front(), "CAM_FRONT");
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(ds.loadImage(*front).width, 200);
  // Instance chains: annotations of one instance link prev/next across key frames.
  int linked = 0;
  for (const auto& a : t.sample_annotation) linked += !a.next.empty();
  EXPECT_GT(linked, 0);
}

// num_lidar_pts equals a count made from the stored .pcd.bin files, not the generator's memory.
TEST_F(SynthTest, NumLidarPtsMatchesTheStoredSweeps) {
  const auto ds = nuscenes::Dataset::load(dir_->path(), "v1.0-synth");
  int checked = 0, with_points = 0;
  for (const auto& s : ds.tables().sample) {
    const auto* sd = ds.sampleDataOf(s, "LIDAR_TOP");
    ASSERT_NE(sd, nullptr);
    const auto cloud = ds.loadLidar(*sd);
    const Eigen::Matrix3Xd pts = ds.globalFromSensor(*sd).transformPoints(cloud.xyz.cast<double>());
    ASSERT_EQ(ds.loadLidarseg(*sd)->size(), cloud.size());
    for (const auto* a : ds.annotationsOf(s)) {
      const Box3D box = ds.box(*a);
      int n = 0;
      for (Eigen::Index i = 0; i < pts.cols(); ++i) n += box.contains(pts.col(i));
      EXPECT_EQ(n, a->num_lidar_pts) << a->token.str();
      ++checked;
      with_points += n > 0;
    }
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(with_points, 5);
}

TEST_F(SynthTest, OccupancyOfEveryKeyFrameIsIndexed) {
  const auto index_file = dir_->path() / "occupancy/openocc_v1/occ_gt_train.json";
  const OpenOccIndex index = readOpenOccIndex(index_file);
  ASSERT_FALSE(index.entries.empty());
  EXPECT_EQ(index.frame, VolumeFrame::Lidar);
  const OccupancyVolume v = readOpenOccV1Entry(index_file, index, index.entries.front());
  ASSERT_TRUE(v.hasFlow());
  ASSERT_TRUE(v.hasCameraMask());
  const auto counts = v.classCounts();
  EXPECT_GT(counts[openocc::kDriveableSurface], 1000);
  EXPECT_GT(counts[openocc::kManmade], 1000);
  std::int64_t fg = 0, bg = 0;
  for (int l = 0; l < 16; ++l) (openocc::isForeground(l) ? fg : bg) += counts[l];
  EXPECT_GT(bg, fg);  // background dominates
}

// eval-occ with the dataset: the exact occupancy against itself has RayIoU 1 (origins from the
// scene's key frames), and the LiDAR points' lidarseg labels agree with their voxels' classes.
TEST_F(SynthTest, TheExactOccupancyScoresItselfByRaysAndLidarPoints) {
  const auto index_file = dir_->path() / "occupancy/openocc_v1/occ_gt_train.json";
  const auto ds = nuscenes::Dataset::load(dir_->path(), "v1.0-synth");
  const SscEvaluation e = evaluateSsc(index_file, index_file, "openocc", &ds);
  ASSERT_TRUE(e.rays);
  EXPECT_GT(e.rays->rays(), 1000);
  EXPECT_DOUBLE_EQ(e.rays->rayIoU(), 1.0);
  ASSERT_TRUE(e.lidarseg);
  EXPECT_EQ(e.lidarseg_frames, e.frames);
  EXPECT_GT(e.lidarseg->scored(), 10000);
  EXPECT_GT(e.lidarseg->iou(openocc::kDriveableSurface), 0.8);
  EXPECT_GT(e.lidarseg->iou(openocc::kManmade), 0.5);
  const auto j = toJson(e);
  EXPECT_TRUE(j.contains("rayiou") && j["rayiou"].contains("rayiou_2m"));
  EXPECT_NE(toMarkdown(e).find("## RayIoU"), std::string::npos);
}

// eval-occ --segmentation: the key frames' own BEV labels, written as predictions in infer's layout,
// score IoU 1 on every layer they have; emptying the vehicle layer scores it 0.
TEST_F(SynthTest, TheBevSegmentationLabelsScoreThemselves) {
  const auto ds = nuscenes::Dataset::load(dir_->path(), "v1.0-synth");
  BevSegmentationIndex index;
  index.grid.min_x = index.grid.min_y = -50.0;
  index.grid.resolution = 1.0;
  index.grid.nx = index.grid.ny = 100;
  index.layers = bevSegmentationLayers();
  const auto writeIndex = [&](const std::filesystem::path& dir, bool drop_vehicles) {
    BevSegmentationIndex out = index;
    for (const auto& sample : ds.tables().sample) {
      const nuscenes::SampleData* lidar = ds.sampleDataOf(sample, "LIDAR_TOP");
      const auto map = nuscenes::readMapExpansion(dir_->path() / "maps" / "expansion" /
                                                  (ds.log(ds.sceneOf(sample).log_token).location + ".json"));
      auto labels = bevSegmentationLabels(&map, ds.globalFromSensor(*lidar), ds.boxes(sample, nuscenes::BoxFrame::Sensor, lidar),
                                          index.grid);
      if (drop_vehicles) labels[2].assign(labels[2].size(), 0.f);
      NpzArchive npz;
      for (std::size_t l = 0; l < labels.size(); ++l) npz[index.layers[l]] = NpyArray::from<float>({100, 100}, labels[l]);
      std::filesystem::create_directories(dir);
      writeNpz(dir / (sample.token.str() + ".npz"), npz);
      out.samples[sample.token.str()] = {ds.sceneOf(sample).name, sample.token.str() + ".npz", ds.egoFromSensor(*lidar)};
    }
    writeBevSegmentationIndex(dir / "index.json", out);
    return evaluateBevSegmentation(ds, dir / "index.json");
  };
  const BevSegmentationEvaluation self = writeIndex(dir_->path() / "seg_self", false);
  EXPECT_EQ(self.frames, static_cast<std::int64_t>(ds.tables().sample.size()));
  const auto iou = self.confusion.iou();
  ASSERT_EQ(iou.size(), 4u);
  EXPECT_DOUBLE_EQ(iou[0], 1.0);  // drivable area
  EXPECT_DOUBLE_EQ(iou[2], 1.0);  // vehicles
  EXPECT_GT(self.confusion.unions()[0], 1000.0);
  const BevSegmentationEvaluation blind = writeIndex(dir_->path() / "seg_blind", true);
  EXPECT_DOUBLE_EQ(blind.confusion.iou()[2], 0.0);
  EXPECT_DOUBLE_EQ(blind.confusion.iou()[0], 1.0);
  EXPECT_NE(toMarkdown(blind).find("| vehicle | 0.00 |"), std::string::npos) << toMarkdown(blind);
}

TEST_F(SynthTest, RerunReusesFinishedScenes) {
  const auto cfg = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
  const SynthSummary again = generateSynthLogs(cfg, dir_->path(), testing::projectRoot());
  EXPECT_EQ(again.scenes_written, 0);
  EXPECT_EQ(again.scenes_reused, 2);
  EXPECT_EQ(again.key_frames, summary_->key_frames);
}

// A DONE marker is checked against its part, not trusted: a garbled marker, or a part whose tables
// lost a file, makes that scene be generated again (and only that one).
TEST_F(SynthTest, BrokenFinishedPartsAreGeneratedAgain) {
  const auto cfg = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
  const auto part0 = dir_->path() / ".parts/synth-0000", part1 = dir_->path() / ".parts/synth-0001";
  testing::writeText(part0 / "DONE", "7 x\n");
  SynthSummary again = generateSynthLogs(cfg, dir_->path(), testing::projectRoot());
  EXPECT_EQ(again.scenes_written, 1);
  EXPECT_EQ(again.scenes_reused, 1);
  EXPECT_EQ(again.key_frames, summary_->key_frames);
  std::filesystem::remove(part1 / "tables/sample_annotation.json");
  again = generateSynthLogs(cfg, dir_->path(), testing::projectRoot());
  EXPECT_EQ(again.scenes_written, 1);
  EXPECT_EQ(again.annotations, summary_->annotations);
  EXPECT_EQ(again.lidar_points, summary_->lidar_points);
}

// A lidarseg label that no category's index holds is an error naming the file and the point.
TEST_F(SynthTest, LidarsegLabelsOutsideTheCategoriesAreRefused) {
  const auto ds = nuscenes::Dataset::load(dir_->path(), "v1.0-synth");
  const nuscenes::Lidarseg& seg = ds.tables().lidarseg.front();
  const auto file = dir_->path() / seg.filename;
  const std::string original = testing::readText(file);
  std::string bad = original;
  bad[3] = static_cast<char>(200);
  testing::writeText(file, bad);
  const auto& sd = ds.sampleData(seg.sample_data_token);
  const std::string where = "point 3 of " + file.string();
  OCCLOOP_EXPECT_THROW_WITH(ds.loadLidarseg(sd), nuscenes::DatasetError, where.c_str(), "has label 200");
  testing::writeText(file, original);
  EXPECT_EQ(ds.loadLidarseg(sd)->size(), original.size());
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// The exact occupancy on a second grid (0.25 m, for the voxel-size study): indexed like the first,
// on its own grid, about 4-8 times as many occupied voxels; the default set's resolved text (its
// cache key) does not name the option.
TEST(SynthGrids, TheExactOccupancyIsWrittenOnEveryConfiguredGrid) {
  auto cfg = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
  EXPECT_EQ(synthResolvedText(cfg).find("occupancy_grids"), std::string::npos);
  cfg.scenes = 1;
  cfg.scene_seconds = 1.0;
  cfg.occupancy_grids = {"openocc_v1", "openocc_v1_0.25"};
  EXPECT_NE(synthResolvedText(cfg).find("openocc_v1_0.25"), std::string::npos);
  EXPECT_EQ(synthGridsProblem(cfg), "");
  testing::TempDir dir;
  generateSynthLogs(cfg, dir.path(), testing::projectRoot());
  const auto coarse_file = dir.path() / "occupancy/openocc_v1/occ_gt_val.json";
  const auto fine_file = dir.path() / "occupancy/openocc_v1_0.25/occ_gt_val.json";
  const OpenOccIndex coarse = readOpenOccIndex(coarse_file), fine = readOpenOccIndex(fine_file);
  ASSERT_EQ(coarse.entries.size(), fine.entries.size());
  ASSERT_FALSE(fine.entries.empty());
  EXPECT_EQ(fine.entries[0].sample_token, coarse.entries[0].sample_token);
  EXPECT_TRUE(fine.spec.sameGrid(VoxelGridSpec::preset("openocc_v1_0.25")));
  const double ratio = double(readOpenOccV1Entry(fine_file, fine, fine.entries[0]).numOccupied()) /
                       double(readOpenOccV1Entry(coarse_file, coarse, coarse.entries[0]).numOccupied());
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 9.0);
  cfg.occupancy_grids = {"openocc_v1_0.25"};
  EXPECT_NE(synthGridsProblem(cfg).find("must hold openocc_v1"), std::string::npos);
  cfg.occupancy_grids = {"openocc_v1", "occ3d"};
  EXPECT_NE(synthGridsProblem(cfg).find("'occ3d' is not one of"), std::string::npos);
}

// The set the tiny models train on (configs/synth/occnet_train.yaml) is a valid config of the
// default set's world (its trips and static world resolve to the same text) with cameras in every
// scene, under another seed: its cache key differs and no scene seed (seed x 1000003 + index) is
// one of the default set's, so the main job's validation scenes stay unseen.
TEST(SynthConfigs, TheTrainingSetIsTheDefaultWorldUnderOtherSeeds) {
  const auto root = testing::projectRoot();
  const auto train = loadYamlFile<SynthConfig>(root / "configs/synth/occnet_train.yaml");
  const auto main = loadYamlFile<SynthConfig>(root / "configs/synth/default.yaml");
  EXPECT_EQ(synthGridsProblem(train), "");
  EXPECT_NE(fnv1a64(synthResolvedText(train)), fnv1a64(synthResolvedText(main)));
  EXPECT_EQ(emitYaml(toYaml(train.trips)), emitYaml(toYaml(main.trips)));
  EXPECT_EQ(emitYaml(toYaml(train.world)), emitYaml(toYaml(main.world)));
  EXPECT_EQ(train.camera_scenes, "all");
  EXPECT_GE(train.scenes * (1 + static_cast<int>(train.scene_seconds / train.keyframe_interval)), 5000);
  for (int i = 0; i < train.scenes; ++i) {
    const std::uint64_t seed = train.seed * 1000003ULL + static_cast<std::uint64_t>(i);
    EXPECT_FALSE(seed >= main.seed * 1000003ULL && seed < main.seed * 1000003ULL + static_cast<std::uint64_t>(main.scenes)) << i;
  }
}

}  // namespace
}  // namespace occloop
