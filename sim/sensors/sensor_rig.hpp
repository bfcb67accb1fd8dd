#pragma once
// The sensor rig of the synthetic ego: LIDAR_TOP and six pinhole cameras with nuScenes' real
// extrinsics and intrinsics (configs/sensors/nuscenes_rig.yaml).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/geometry/camera.hpp"
#include "core/geometry/transform.hpp"

namespace occloop {

struct LidarSpec {
  std::string channel = "LIDAR_TOP";
  std::array<double, 3> translation = {0.9437130093574524, 0.0, 1.8402299880981445};
  std::array<double, 4> rotation = {0.7077955191216102, -0.006492242234382663, 0.010646214453855012,
                                    -0.7063073070696231};
  int beams = 32;
  std::array<double, 2> vertical_fov_deg = {-30.67, 10.67};
  int azimuth_steps = 1084;
  double max_range_m = 70.0;
  double range_noise_m = 0.02;
  double dropout = 0.05;
  SE3 egoFromLidar() const { return SE3::fromNuScenes(translation, rotation); }
  template <class A>
  void visit(A& a) {
    a.fileName("channel", channel);
    a("translation", translation);
    a("rotation", rotation);
    a("beams", beams, Domain::closed(1, 1024));
    a("vertical_fov_deg", vertical_fov_deg, Domain::closed(-90, 90).ordered());
    a("azimuth_steps", azimuth_steps, Domain::closed(1, 100000));
    a("max_range_m", max_range_m, Domain::openClosed(0, 1000));
    a("range_noise_m", range_noise_m, Domain::nonNegative());
    a("dropout", dropout, Domain::fraction());
  }
};

struct CameraSpec {
  std::string channel;
  std::array<double, 3> translation{};
  std::array<double, 4> rotation{1, 0, 0, 0};
  std::array<double, 9> intrinsic{};
  int width = 1600, height = 900;
  PinholeCamera camera(double scale = 1.0) const;
  template <class A>
  void visit(A& a) {
    a.fileName("channel", channel, true);
    a.required("translation", translation);
    a.required("rotation", rotation);
    a.required("intrinsic", intrinsic);
    a("width", width, Domain::closed(1, 20000));
    a("height", height, Domain::closed(1, 20000));
  }
};

struct SensorRig {
  LidarSpec lidar;
  std::vector<CameraSpec> cameras;
  template <class A>
  void visit(A& a) {
    a("lidar", lidar);
    a("cameras", cameras);
  }
  static SensorRig load(const std::filesystem::path& yaml);
};

}  // namespace occloop
