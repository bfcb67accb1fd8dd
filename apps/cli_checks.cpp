#include "apps/cli_checks.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace occloop::apps {

SE3 parsePoseText(const std::string& text, const std::string& option) {
  const std::string prefix = option.empty() ? "" : option + ": ";
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(prefix + "'" + text + "' " + why +
                                 " (give 'x,y,z,yaw_deg' or 'x,y,z,qw,qx,qy,qz')");
  };
  std::vector<double> v;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      throw bad("has '" + item + "', which is not a number");
    }
    if (used != item.size() || !std::isfinite(x))
      throw bad("has '" + item + "', which is not a finite number");
    v.push_back(x);
  }
  if (v.size() == 4) return SE3(quaternionFromYaw(v[3] * M_PI / 180.0), Eigen::Vector3d(v[0], v[1], v[2]));
  if (v.size() == 7) {
    const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (std::abs(norm - 1.0) > 1e-3)
      throw bad("has a quaternion of norm " + std::to_string(norm) + ", not 1");
    return SE3(quaternionFromWxyz({v[3], v[4], v[5], v[6]}), Eigen::Vector3d(v[0], v[1], v[2]));
  }
  throw bad("has " + std::to_string(v.size()) + " numbers");
}

}  // namespace occloop::apps
