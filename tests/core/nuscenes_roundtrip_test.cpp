// nuScenes writer -> reader, on the real fixture and on a small made-up log with chains.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/formats/nuscenes/dataset.hpp"
#include "tests/support/test_support.hpp"

namespace occloop::nuscenes {
namespace {

// A two-sample scene with one moving instance (annotations linked prev/next) and LiDAR sweeps.
Tables makeLog() {
  Tables t;
  const Token log = Token::fromName("log"), scene = Token::fromName("scene"), sensor = Token::fromName("lidar"),
              calib = Token::fromName("calib"), cat = Token::fromName("car"), inst = Token::fromName("inst");
  t.log.push_back({log, "synth-log", "occloop", "2026-12-12", "synthetic"});
  t.sensor.push_back({sensor, "LIDAR_TOP", "lidar"});
  t.calibrated_sensor.push_back({calib, sensor, {0.94, 0, 1.84}, {1, 0, 0, 0}, {}});
  t.category.push_back({cat, "vehicle.car", "cars", 17});
  t.attribute.push_back({Token::fromName("moving"), "vehicle.moving", "moving"});
  t.visibility.push_back({Token::fromString("4"), "v80-100", "mostly visible"});
  t.map.push_back({Token::fromName("map"), {log}, "semantic_prior", "maps/none.png"});
  const Token s0 = Token::fromName("s0"), s1 = Token::fromName("s1");
  t.sample.push_back({s0, 1'000'000, Token{}, s1, scene});
  t.sample.push_back({s1, 1'500'000, s0, Token{}, scene});
  t.scene.push_back({scene, log, 2, s0, s1, "scene-0001", "two samples"});
  // Sample data: sweep, key(s0), sweep, key(s1).
  std::vector<Token> sd;
  for (int i = 0; i < 4; ++i) sd.push_back(Token::fromName("sd" + std::to_string(i)));
  for (int i = 0; i < 4; ++i) {
    const Token ego = Token::fromName("ego" + std::to_string(i));
    const std::int64_t ts = 750'000 + 250'000 * i;
    t.ego_pose.push_back({ego, ts, {10.0 * i, 0, 0}, {1, 0, 0, 0}});
    t.sample_data.push_back({sd[i], i < 2 ? s0 : s1, ego, calib, ts, "pcd", i % 2 == 1, 0, 0,
                             "samples/LIDAR_TOP/" + std::to_string(i) + ".pcd.bin", i ? sd[i - 1] : Token{},
                             i < 3 ? sd[i + 1] : Token{}});
  }
  const Token a0 = Token::fromName("a0"), a1 = Token::fromName("a1");
  t.instance.push_back({inst, cat, 2, a0, a1});
  t.sample_annotation.push_back({a0, s0, inst, Token::fromString("4"), {Token::fromName("moving")}, {5, 1, 0.8},
                                 {1.9, 4.6, 1.7}, {1, 0, 0, 0}, Token{}, a1, 120, 0});
  t.sample_annotation.push_back({a1, s1, inst, Token::fromString("4"), {}, {7, 1.5, 0.8}, {1.9, 4.6, 1.7},
                                 {1, 0, 0, 0}, a0, Token{}, 95, 2});
  return t;
}

TEST(NuScenesWriter, MadeUpLogRoundTripsWithLinksAndVelocity) {
  testing::TempDir dir;
  writeTables(makeLog(), dir / "v1.0-synth");
  const Dataset ds = Dataset::load(dir.path(), "v1.0-synth");
  EXPECT_TRUE(ds.problems().empty()) << ds.problems().front();
  const Tables& t = ds.tables();
  ASSERT_EQ(t.sample_data.size(), 4u);
  const Sample& s1 = ds.sample(Token::fromName("s1"));
  const SampleData* key = ds.sampleDataOf(s1, "LIDAR_TOP");
  ASSERT_NE(key, nullptr);
  EXPECT_EQ(key->token, Token::fromName("sd3"));
  const auto sweeps = ds.sweepsBefore(*key, 10);
  ASSERT_EQ(sweeps.size(), 3u);
  EXPECT_EQ(sweeps[0]->token, Token::fromName("sd2"));
  EXPECT_EQ(ds.samplesOf(t.scene[0]).size(), 2u);
  // Velocity from the neighbouring annotation: (2, 0.5, 0) m over 0.5 s.
  const Box3D b = ds.box(ds.annotation(Token::fromName("a1")));
  OCCLOOP_EXPECT_VEC_NEAR(b.velocity, Eigen::Vector3d(4, 1, 0), 1e-9);
  EXPECT_EQ(b.category, "vehicle.car");
  EXPECT_DOUBLE_EQ(b.length(), 4.6);
  EXPECT_EQ(ds.annotation(Token::fromName("a0")).attribute_tokens.size(), 1u);
  EXPECT_EQ(ds.annotation(Token::fromName("a0")).visibility_token.str(), "4");
  EXPECT_EQ(t.category[0].index, 17);
  // Boxes in the ego frame of sd3 (ego at x = 30).
  const auto ego_boxes = ds.boxes(s1, BoxFrame::Ego);
  OCCLOOP_EXPECT_VEC_NEAR(ego_boxes[0].center, Eigen::Vector3d(7 - 30, 1.5, 0.8), 1e-9);
}

// Every table of the real fixture, read and written again, equals the original JSON value by value.
TEST(NuScenesWriter, FixtureTablesRoundTripExactly) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  testing::TempDir dir;
  writeTables(readTables(*root / "v1.0-mini"), dir / "v1.0-mini");
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*root / "v1.0-mini")) {
    const auto name = entry.path().filename();
    const auto original = nlohmann::json::parse(testing::readText(entry.path()));
    ASSERT_TRUE(std::filesystem::exists(dir / "v1.0-mini" / name)) << name;
    const auto written = nlohmann::json::parse(testing::readText(dir / "v1.0-mini" / name));
    EXPECT_EQ(original, written) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 13);
}

}  // namespace
}  // namespace occloop::nuscenes
