// Top-down episode pictures: the key moments, a frame that shows actors, their protruding parts
// and the roads, the roads file, and the video (where ffmpeg is installed).

#include "sim/closedloop/episode_bev.hpp"

#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"
#include "core/process/external_tool.hpp"
#include "core/viz/bev_render.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// The ego drives east along y = 0 at 5 m/s; a truck stands 20 m ahead with a load reaching 3 m to
// its left; they touch at step 30.
std::vector<nlohmann::json> straightEpisode() {
  std::vector<nlohmann::json> series;
  for (int k = 0; k < 40; ++k) {
    nlohmann::json line = {{"t", 0.1 * (k + 1)}, {"x", 0.5 * k}, {"y", 0.0}, {"yaw", 0.0}, {"speed", 5.0}};
    line["nearest_actor_m"] = std::abs(15.0 - 0.5 * k);  // 0 at the collision
    line["actors"] = {{{"id", "truck"}, {"category", "vehicle.truck"}, {"body", {20.0, 3.0, 0.0, 8.0, 2.5}},
                       {"parts", {{20.0, 3.0, 0.0, 8.0, 2.5}, {20.0, 0.5, 0.0, 1.0, 3.0}}}}};
    if (k % 5 == 0) line["plan"] = {{0.5 * k + 5.0, 0.0}, {0.5 * k + 10.0, 0.0}};
    if (k == 30) line["collisions"] = {{{"object", "truck"}}};
    series.push_back(line);
  }
  return series;
}

bool drawnAt(const ImageRGB& img, const Eigen::Vector2d& px, const Rgb& background) {
  return img.get(static_cast<int>(px.x()), static_cast<int>(px.y())) != background;
}

TEST(EpisodeBev, KeyMomentsAreStartClosestCollisionAndEnd) {
  const auto m = keyMoments(straightEpisode());
  ASSERT_EQ(m.size(), 3u);  // the collision is also the closest approach: one moment
  EXPECT_EQ(m[0].step, 0u);
  EXPECT_EQ(m[1].step, 30u);
  EXPECT_NE(m[1].label.find("collision with truck"), std::string::npos);
  EXPECT_EQ(m[2].step, 39u);
  EXPECT_TRUE(keyMoments({}).empty());
}

TEST(EpisodeBev, AFrameShowsActorsPartsAndRoadsInTheEgoFrame) {
  const auto series = straightEpisode();
  EpisodeRoads roads;
  roads.lanes.push_back({{{-100.0, -30.0}, {100.0, -30.0}}, 3.2});  // a road 30 m to the ego's right
  const ImageRGB frame = renderEpisodeFrame(series, 0, "t", roads);
  ASSERT_EQ(frame.width, 480);
  BevView view;
  view.half_range_m = 40.0;
  view.pixels_per_m = 6.0;
  const Rgb background = {235, 235, 235};
  EXPECT_TRUE(drawnAt(frame, view.toPixel({20.0, 3.0}), background));    // the truck's body
  EXPECT_TRUE(drawnAt(frame, view.toPixel({20.0, 1.2}), background) || drawnAt(frame, view.toPixel({19.5, 1.0}), background));  // its load's outline
  EXPECT_TRUE(drawnAt(frame, view.toPixel({-10.0, -30.0}), background));  // the road
  EXPECT_FALSE(drawnAt(frame, view.toPixel({-20.0, 20.0}), background));  // nothing there
  // Ten steps on the truck is 5 m nearer in the ego's frame.
  const ImageRGB later = renderEpisodeFrame(series, 10, "t", roads);
  EXPECT_TRUE(drawnAt(later, view.toPixel({13.0, 3.0}), background));
  // A tree of the static world (a vegetation canopy) 10 m ahead and 8 m to the left is drawn;
  // without it that spot is background.
  EXPECT_FALSE(drawnAt(frame, view.toPixel({10.0, 8.0}), background));
  roads.statics.push_back({{10.0, 8.0, 0.0, 4.0, 4.0}, openocc::kVegetation});
  const ImageRGB with_tree = renderEpisodeFrame(series, 0, "t", roads);
  EXPECT_TRUE(drawnAt(with_tree, view.toPixel({10.0, 8.0}), background));
  EXPECT_FALSE(drawnAt(with_tree, view.toPixel({10.0, 11.0}), background));  // past its canopy
}

TEST(EpisodeBev, RoadsFileRoundTripsAndMalformedOnesNameTheField) {
  EpisodeRoads r;
  r.lanes.push_back({{{0, 0}, {10, 0}}, 3.0});
  r.junctions.push_back({{0, 0}, {1, 0}, {1, 1}});
  const EpisodeRoads back = roadsFromJson(nlohmann::json::parse(roadsJson(r).dump()));
  ASSERT_EQ(back.lanes.size(), 1u);
  EXPECT_EQ(back.lanes[0].centre[1], Eigen::Vector2d(10, 0));
  EXPECT_EQ(back.lanes[0].width, 3.0);
  EXPECT_EQ(back.junctions[0].size(), 3u);
  EXPECT_TRUE(back.statics.empty());
  r.statics.push_back({{5.0, 2.0, 0.3, 1.0, 0.5}, openocc::kManmade});
  const EpisodeRoads with_statics = roadsFromJson(nlohmann::json::parse(roadsJson(r).dump()));
  ASSERT_EQ(with_statics.statics.size(), 1u);
  EXPECT_EQ(with_statics.statics[0].rect[2], 0.3);
  EXPECT_EQ(with_statics.statics[0].label, openocc::kManmade);
  OCCLOOP_EXPECT_THROW_WITH(roadsFromJson(nlohmann::json::parse(R"({"statics": [{"rect": [0, 0, 0], "label": 14}]})")),
                            std::invalid_argument, "statics");
  OCCLOOP_EXPECT_THROW_WITH(roadsFromJson(nlohmann::json::parse(R"({"lanes": [{"centre": [[0, 0]]}]})")),
                            std::invalid_argument, "width");
  OCCLOOP_EXPECT_THROW_WITH(roadsFromJson(nlohmann::json::parse(R"({"junctions": [[[0, "a"]]]})")),
                            std::invalid_argument, "junctions[]");
}

TEST(EpisodeBev, StripAndVideoAreWritten) {
  testing::TempDir dir;
  const auto series = straightEpisode();
  writeEpisodeStrip(series, "straight", dir / "e.bev.png");
  ASSERT_TRUE(std::filesystem::exists(dir / "e.bev.png"));
  if (findOnPath("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed (scripts/debian-packages.txt lists it)";
  ASSERT_TRUE(writeEpisodeVideo(series, "straight", dir / "e.mp4"));
  EXPECT_GT(std::filesystem::file_size(dir / "e.mp4"), 1000u);
  EXPECT_FALSE(std::filesystem::exists(dir / "e.mp4.log"));
}

}  // namespace
}  // namespace occloop
