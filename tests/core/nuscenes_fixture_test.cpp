// The reader on one real nuScenes key frame (shared/fixtures/nuscenes-1frame, see its README).

#include <gtest/gtest.h>

#include <map>

#include "core/formats/nuscenes/dataset.hpp"
#include "tests/support/test_support.hpp"

namespace occloop::nuscenes {
namespace {

class NuScenesFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::fixture("nuscenes-1frame");
    if (!root_) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
    ds_ = std::make_unique<Dataset>(Dataset::load(*root_, "v1.0-mini"));
  }
  std::optional<std::filesystem::path> root_;
  std::unique_ptr<Dataset> ds_;
};

TEST_F(NuScenesFixture, CountsTablesAndLinks) {
  const auto& t = ds_->tables();
  EXPECT_EQ(t.scene.size(), 1u);
  EXPECT_EQ(t.sample.size(), 1u);
  EXPECT_EQ(t.sample_data.size(), 7u);
  EXPECT_EQ(t.sample_annotation.size(), 68u);
  EXPECT_TRUE(ds_->problems().empty()) << ds_->problems().front();
  const Sample& s = ds_->sample(Token::fromString("ca9a282c9e77460f8360f564131a8af5"));
  EXPECT_EQ(ds_->sampleDataOf(s).size(), 7u);
  EXPECT_EQ(ds_->annotationsOf(s).size(), 68u);
  EXPECT_EQ(ds_->samplesOf(ds_->sceneOf(s)).size(), 1u);
  ASSERT_NE(ds_->sampleDataOf(s, "LIDAR_TOP"), nullptr);
  EXPECT_EQ(ds_->sampleDataOf(s, "RADAR_FRONT"), nullptr);
  EXPECT_TRUE(ds_->sweepsBefore(*ds_->sampleDataOf(s, "LIDAR_TOP"), 10).empty());
  const auto lidar = ds_->loadLidar(*ds_->sampleDataOf(s, "LIDAR_TOP"));
  EXPECT_EQ(lidar.size(), 34688u);
  EXPECT_FALSE(ds_->loadLidarseg(*ds_->sampleDataOf(s, "LIDAR_TOP")));
  // No neighbouring annotations: the devkit's velocity is NaN.
  EXPECT_FALSE(ds_->box(*ds_->annotationsOf(s).front()).hasVelocity());
}

TEST_F(NuScenesFixture, LidarPointsInBoxesMatchNumLidarPts) {
  const Sample& s = ds_->tables().sample.front();
  const SampleData& sd = *ds_->sampleDataOf(s, "LIDAR_TOP");
  const auto cloud = ds_->loadLidar(sd);
  // LiDAR -> ego -> global, as the annotation counts were made.
  const Eigen::Matrix3Xd global = ds_->globalFromEgo(sd).transformPoints(
      ds_->egoFromSensor(sd).transformPoints(cloud.xyz.cast<double>()));
  int exact = 0, close = 0;
  for (const SampleAnnotation* a : ds_->annotationsOf(s)) {
    const Box3D box = ds_->box(*a);
    int n = 0;
    for (Eigen::Index i = 0; i < global.cols(); ++i) n += box.contains(global.col(i));
    exact += n == a->num_lidar_pts;
    const int tol = std::max(2, static_cast<int>(std::ceil(0.1 * a->num_lidar_pts)));
    close += std::abs(n - a->num_lidar_pts) <= tol;
    EXPECT_LE(std::abs(n - a->num_lidar_pts), tol) << a->token.str() << ": " << n << " vs " << a->num_lidar_pts;
  }
  EXPECT_GE(exact, 60);
  EXPECT_EQ(close, 68);
}

TEST_F(NuScenesFixture, AnnotationCentresProjectToTheListedPixels) {
  struct Expected {
    const char* channel;
    const char* token;
    double u, v, depth;
  };
  const Expected expected[] = {
      {"CAM_FRONT", "54a8ce646ac809527d07274597e37ef5", 429.7, 450.7, 14.52},
      {"CAM_FRONT", "12f631c68c3c613c275243c64a99fab2", 623.4, 526.4, 16.09},
      {"CAM_FRONT", "1064a0362b272a835b8a8915981a5e01", 1525.8, 582.0, 12.65},
      {"CAM_BACK", "a5b00400bf3d448fdf07f038068ea767", 427.9, 538.9, 18.60},
      {"CAM_BACK", "606a8a61a11c1c6c02aa8ac82acfd138", 1069.9, 527.6, 12.73},
      {"CAM_BACK", "1c522ffdfacc09995ee3177ae294ff07", 702.7, 495.3, 52.89},
  };
  const Sample& s = ds_->tables().sample.front();
  for (const auto& e : expected) {
    const SampleData& cam_sd = *ds_->sampleDataOf(s, e.channel);
    const PinholeCamera cam = ds_->camera(cam_sd);
    const Box3D box = ds_->box(ds_->annotation(Token::fromString(e.token)));
    const Eigen::Vector3d p_cam = ds_->globalFromSensor(cam_sd).inverse() * box.center;
    const auto px = cam.project(p_cam);
    ASSERT_TRUE(px) << e.token;
    EXPECT_NEAR(px->pixel.x(), e.u, 2.0) << e.token;
    EXPECT_NEAR(px->pixel.y(), e.v, 2.0) << e.token;
    EXPECT_NEAR(px->depth, e.depth, 0.05) << e.token;
  }
}

TEST_F(NuScenesFixture, EightyCentresFallInsideAnImage) {
  const Sample& s = ds_->tables().sample.front();
  std::map<std::string, int> per_channel;
  int total = 0;
  for (const SampleData* sd : ds_->sampleDataOf(s)) {
    if (ds_->sensorOf(*sd).modality != "camera") continue;
    const PinholeCamera cam = ds_->camera(*sd);
    EXPECT_EQ(cam.width, 1600);
    EXPECT_EQ(cam.height, 900);
    for (const Box3D& b : ds_->boxes(s, BoxFrame::Sensor, sd)) {
      const auto px = cam.project(b.center, 1.0);
      if (px && cam.inImage(px->pixel)) {
        ++per_channel[ds_->sensorOf(*sd).channel];
        ++total;
      }
    }
  }
  EXPECT_EQ(total, 80);
  EXPECT_EQ(per_channel["CAM_FRONT"], 46);
  EXPECT_EQ(per_channel["CAM_BACK"], 10);
}

TEST_F(NuScenesFixture, BoxesInEgoAndSensorFramesAgree) {
  const Sample& s = ds_->tables().sample.front();
  const SampleData& sd = *ds_->sampleDataOf(s, "LIDAR_TOP");
  const auto global = ds_->boxes(s, BoxFrame::Global);
  const auto ego = ds_->boxes(s, BoxFrame::Ego, &sd);
  const auto lidar = ds_->boxes(s, BoxFrame::Sensor, &sd);
  ASSERT_EQ(global.size(), ego.size());
  for (std::size_t i = 0; i < global.size(); ++i) {
    OCCLOOP_EXPECT_VEC_NEAR(ds_->globalFromEgo(sd) * ego[i].center, global[i].center, 1e-6);
    OCCLOOP_EXPECT_VEC_NEAR(ds_->egoFromSensor(sd) * lidar[i].center, ego[i].center, 1e-6);
    EXPECT_LT(ego[i].center.head<2>().norm(), 100.0);  // annotated within ~80 m of the ego
  }
}

}  // namespace
}  // namespace occloop::nuscenes
