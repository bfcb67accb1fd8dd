#include "core/formats/nuscenes/can_bus.hpp"


#include "core/formats/json_io.hpp"
#include "core/formats/npy.hpp"  // FormatError

namespace occloop::nuscenes {
namespace fs = std::filesystem;

namespace {
template <std::size_t N>
std::array<double, N> arr(const nlohmann::json& m, const char* key, const fs::path& file, std::size_t i) {
  try {
    return m.at(key).get<std::array<double, N>>();
  } catch (const nlohmann::json::exception&) {
    throw FormatError(file.string() + ": message " + std::to_string(i) + ": field '" + key + "' missing or not " +
                      std::to_string(N) + " numbers");
  }
}
}  // namespace

std::optional<fs::path> findCanBusFile(const fs::path& dir, const std::string& scene, const std::string& message) {
  std::string alt = scene;
  for (char& c : alt) {
    if (c == '-') c = '_';
  }
  for (const auto& name : {scene, alt}) {
    const fs::path p = dir / (name + "_" + message + ".json");
    if (fs::exists(p)) return p;
  }
  return std::nullopt;
}

std::vector<CanBusPose> readCanBusPose(const fs::path& file) {
  const nlohmann::json j = readJsonFile(file);
  if (!j.is_array()) throw FormatError(file.string() + ": expected a list of pose messages");
  std::vector<CanBusPose> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& m = j[i];
    if (!m.contains("utime")) throw FormatError(file.string() + ": message " + std::to_string(i) + ": no 'utime'");
    CanBusPose p;
    p.utime = m["utime"].get<std::int64_t>();
    p.pos = arr<3>(m, "pos", file, i);
    p.orientation = arr<4>(m, "orientation", file, i);
    p.vel = arr<3>(m, "vel", file, i);
    p.accel = arr<3>(m, "accel", file, i);
    p.rotation_rate = arr<3>(m, "rotation_rate", file, i);
    out.push_back(p);
  }
  return out;
}

std::vector<CanBusSteer> readCanBusSteer(const fs::path& file) {
  const nlohmann::json j = readJsonFile(file);
  if (!j.is_array()) throw FormatError(file.string() + ": expected a list of steering messages");
  std::vector<CanBusSteer> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& m = j[i];
    if (!m.contains("utime") || !m.contains("value")) {
      throw FormatError(file.string() + ": message " + std::to_string(i) + ": needs 'utime' and 'value'");
    }
    out.push_back({m["utime"].get<std::int64_t>(), m["value"].get<double>()});
  }
  return out;
}

void writeCanBusPose(const fs::path& file, const std::vector<CanBusPose>& poses) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& p : poses) {
    j.push_back({{"utime", p.utime},
                 {"pos", p.pos},
                 {"orientation", p.orientation},
                 {"vel", p.vel},
                 {"accel", p.accel},
                 {"rotation_rate", p.rotation_rate}});
  }
  writeJsonFile(file, j);
}

void writeCanBusSteer(const fs::path& file, const std::vector<CanBusSteer>& steer) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& s : steer) j.push_back({{"utime", s.utime}, {"value", s.value}});
  writeJsonFile(file, j);
}

}  // namespace occloop::nuscenes
