#pragma once
// The nuScenes CAN bus expansion (optional): `can_bus/<scene name>_pose.json` (50 Hz) and
// `<scene name>_steeranglefeedback.json` (100 Hz). Times in microseconds.

#include <array>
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

std::vector<CanBusPose> readCanBusPose(const std::filesystem::path& file);
std::vector<CanBusSteer> readCanBusSteer(const std::filesystem::path& file);
void writeCanBusPose(const std::filesystem::path& file, const std::vector<CanBusPose>& poses);
void writeCanBusSteer(const std::filesystem::path& file, const std::vector<CanBusSteer>& steer);

}  // namespace occloop::nuscenes
