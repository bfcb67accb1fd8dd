#pragma once
// The nuScenes CAN bus expansion (optional): `can_bus/<scene name>_pose.json` (50 Hz) and
// `<scene name>_steeranglefeedback.json` (100 Hz). Times in microseconds.

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iterator>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace occloop::nuscenes {

struct CanBusPose {
  std::int64_t utime = 0;
  std::array<double, 3> pos{};
  std::array<double, 4> orientation{1, 0, 0, 0};  // w, x, y, z
  std::array<double, 3> vel{};                    // ego frame (m/s)
  std::array<double, 3> accel{};                  // ego frame (m/s^2)
  std::array<double, 3> rotation_rate{};          // rad/s
};

struct CanBusSteer {
  std::int64_t utime = 0;
  double value = 0.0;  // steering wheel angle (rad)
};

// The file of one message type of a scene, under `can_bus_dir` (usually <dataroot>/can_bus);
// nullopt when it does not exist (scenes without CAN data). Both "scene-0001_pose.json" and
// "scene_0001_pose.json" spellings are looked for.
std::optional<std::filesystem::path> findCanBusFile(const std::filesystem::path& can_bus_dir,
                                                    const std::string& scene_name, const std::string& message);

// The message (sorted by utime) nearest `t_us`, if within `within_us`; null otherwise.
template <class Message>
const Message* nearestCanBusMessage(const std::vector<Message>& messages, std::int64_t t_us, std::int64_t within_us = 100000) {
  if (messages.empty()) return nullptr;
  const auto it = std::lower_bound(messages.begin(), messages.end(), t_us,
                                   [](const Message& m, std::int64_t t) { return m.utime < t; });
  const Message* best = it == messages.end() ? &messages.back() : &*it;
  if (it != messages.begin() && std::abs(std::prev(it)->utime - t_us) < std::abs(best->utime - t_us)) best = &*std::prev(it);
  return std::abs(best->utime - t_us) <= within_us ? best : nullptr;
}

std::vector<CanBusPose> readCanBusPose(const std::filesystem::path& file);
std::vector<CanBusSteer> readCanBusSteer(const std::filesystem::path& file);
void writeCanBusPose(const std::filesystem::path& file, const std::vector<CanBusPose>& poses);
void writeCanBusSteer(const std::filesystem::path& file, const std::vector<CanBusSteer>& steer);

}  // namespace occloop::nuscenes
