#pragma once
// Top-down pictures of an episode from its stored time series (episodes/<scenario>/<row>.jsonl),
// in the ego's frame at each step (+x up): the actors' boxes in their class colours with the parts
// that stick out of them (loads, booms), the ego, its trail and its current plan, collisions.
// The roads come from the scenario's net and the static objects (buildings, trees, poles, signs,
// cones, barriers: what the ego can hit but SUMO never reports) from its world, stored once per
// scenario beside the series (episodes/<scenario>/roads.json) so that `occloop render-episode`
// can redraw them too.
//
//   writeEpisodeStrip   <row>.bev.png: the key moments side by side (start, closest approach,
//                       first collision, end)
//   writeEpisodeVideo   <row>.mp4: every other step (5 frames a second, real time) through ffmpeg

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/image/image.hpp"
#include "sim/world/sumo_net.hpp"
#include "sim/world/world.hpp"

namespace occloop {

// The roads of a scenario for its pictures (world frame): vehicle lanes and junction areas.
struct EpisodeRoads {
  struct Lane {
    std::vector<Eigen::Vector2d> centre;
    double width = 3.2;
  };
  std::vector<Lane> lanes;
  std::vector<std::vector<Eigen::Vector2d>> junctions;
  // Each part of a static object, top down: [x, y, yaw, length, width] with its OpenOcc class.
  struct Footprint {
    std::array<double, 5> rect{};
    std::uint8_t label = 14;
  };
  std::vector<Footprint> statics;
};
EpisodeRoads roadsOf(const SumoNet& net);
// The same with the world's static objects.
EpisodeRoads roadsOf(const SumoNet& net, const World& world);
nlohmann::ordered_json roadsJson(const EpisodeRoads& roads);
// Throws std::invalid_argument naming the field for a malformed file's content.
EpisodeRoads roadsFromJson(const nlohmann::json& j);

struct KeyMoment {
  std::size_t step = 0;
  std::string label;  // "start", "closest approach 1.4 m", "collision with ...", "end"
};
// In time order, each step once (a collision at the closest approach is one moment).
std::vector<KeyMoment> keyMoments(const std::vector<nlohmann::json>& series);

// The picture of step k (480 x 480 px, 40 m either side of the ego).
ImageRGB renderEpisodeFrame(const std::vector<nlohmann::json>& series, std::size_t k, const std::string& caption,
                            const EpisodeRoads& roads = {});

void writeEpisodeStrip(const std::vector<nlohmann::json>& series, const std::string& title,
                       const std::filesystem::path& png, const EpisodeRoads& roads = {});

// Writes the video with ffmpeg (raw frames through a pipe). Returns false, writing nothing, when
// ffmpeg is not on PATH; throws std::runtime_error with ffmpeg's output when it fails.
bool writeEpisodeVideo(const std::vector<nlohmann::json>& series, const std::string& title,
                       const std::filesystem::path& mp4, const EpisodeRoads& roads = {});

}  // namespace occloop
