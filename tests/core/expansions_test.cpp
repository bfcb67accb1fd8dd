// The optional nuScenes expansions: CAN bus and map.

#include <gtest/gtest.h>

#include "core/formats/nuscenes/can_bus.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/formats/npy.hpp"
#include "tests/support/test_support.hpp"

namespace occloop::nuscenes {
namespace {

TEST(CanBus, PoseAndSteeringRoundTripAndAreFoundByScene) {
  testing::TempDir dir;
  std::vector<CanBusPose> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].utime = 1000 + 20000 * i;
    poses[i].pos = {1.0 * i, 2, 0};
    poses[i].vel = {5.0 + i, 0, 0};
    poses[i].rotation_rate = {0, 0, 0.1};
  }
  writeCanBusPose(dir / "scene-0061_pose.json", poses);
  writeCanBusSteer(dir / "scene-0061_steeranglefeedback.json", {{1000, 0.25}, {11000, -0.5}});
  const auto found = findCanBusFile(dir.path(), "scene-0061", "pose");
  ASSERT_TRUE(found);
  const auto back = readCanBusPose(*found);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].utime, 41000);
  EXPECT_DOUBLE_EQ(back[1].vel[0], 6.0);
  EXPECT_DOUBLE_EQ(back[0].rotation_rate[2], 0.1);
  EXPECT_DOUBLE_EQ(readCanBusSteer(*findCanBusFile(dir.path(), "scene-0061", "steeranglefeedback"))[1].value, -0.5);
  EXPECT_FALSE(findCanBusFile(dir.path(), "scene-0161", "pose"));  // scenes without CAN data
  testing::writeText(dir / "scene-0001_pose.json", R"([{"utime": 1, "pos": [0, 0]}])");
  OCCLOOP_EXPECT_THROW_WITH(readCanBusPose(dir / "scene-0001_pose.json"), FormatError, "scene-0001_pose.json",
                            "message 0", "'pos'");
}

TEST(MapExpansion, LayersResolveToGeometryAndRoundTrip) {
  testing::TempDir dir;
  testing::writeText(dir / "m.json", R"({
    "version": "1.3",
    "node": [{"token": "n1", "x": 0, "y": 0}, {"token": "n2", "x": 10, "y": 0},
             {"token": "n3", "x": 10, "y": 5}, {"token": "n4", "x": 0, "y": 5}],
    "line": [{"token": "l1", "node_tokens": ["n1", "n2"]}],
    "polygon": [{"token": "p1", "exterior_node_tokens": ["n1", "n2", "n3", "n4"], "holes": []}],
    "drivable_area": [{"token": "d1", "polygon_tokens": ["p1"]}],
    "lane": [{"token": "la1", "polygon_token": "p1", "lane_type": "CAR", "from_edge_line_token": null,
              "left_lane_divider_segments": []}],
    "lane_divider": [{"token": "ld1", "line_token": "l1", "lane_divider_segments": []}]
  })");
  const MapExpansion m = readMapExpansion(dir / "m.json");
  ASSERT_EQ(m.polygonsOf("drivable_area").size(), 1u);
  EXPECT_EQ(m.polygonsOf("drivable_area")[0]->exterior.size(), 4u);
  EXPECT_EQ(m.linesOf("lane_divider")[0]->points[1], Eigen::Vector2d(10, 0));
  EXPECT_EQ(m.layers.at("lane")[0].fields.at("lane_type"), "CAR");
  writeMapExpansion(dir / "out.json", m);
  const MapExpansion back = readMapExpansion(dir / "out.json");
  EXPECT_EQ(back.polygonsOf("lane")[0]->exterior[2], Eigen::Vector2d(10, 5));
  EXPECT_EQ(back.layers.at("lane")[0].fields.at("lane_type"), "CAR");
  EXPECT_EQ(back.layers.at("lane")[0].json_fields.at("left_lane_divider_segments"), "[]");
  EXPECT_EQ(back.linesOf("lane_divider").size(), 1u);
  testing::writeText(dir / "bad.json", R"({"node": [], "line": [{"token": "l", "node_tokens": ["zz"]}], "polygon": []})");
  OCCLOOP_EXPECT_THROW_WITH(readMapExpansion(dir / "bad.json"), FormatError, "bad.json", "line l", "unknown node zz");
}

}  // namespace
}  // namespace occloop::nuscenes
