// The annotation pipeline's key frame (perception/annotation/key_frame_annotator.hpp) by part, on
// a made-up scene of nuScenes' size: 2 s of 20 Hz sweeps of 30,000 points each (ground, two
// building rows and 20 moving cars), the ego driving at 10 m/s, lidarseg at the key frames.
// Rows: the scene's set-up (background tiles and object clouds), the labels alone, and the labels
// with the LiDAR mask or the six cameras' mask, on the OpenOcc v1 grid (0.5 m) and at 0.25 m.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/classes/class_tables.hpp"
#include "perception/annotation/key_frame_annotator.hpp"

namespace {
using namespace occloop;

constexpr int kSweeps = 40, kPointsPerSweep = 30000, kCars = 20;

Box3D carAt(int k, double t) {
  Box3D b;
  b.center = {-40.0 + 4.0 * k + 8.0 * t, (k % 2 ? 4.0 : -4.0), 0.8};
  b.size = {4.5, 1.9, 1.6};
  b.velocity = {8.0, 0.0, 0.0};
  b.instance = "car-" + std::to_string(k);
  return b;
}

SceneSweeps makeScene() {
  SceneSweeps scene;
  scene.scene = "bench";
  for (int k = 0; k < kCars; ++k) {
    SceneObject o;
    o.instance = "car-" + std::to_string(k);
    o.label = openocc::kCar;
    for (int key = 0; key <= 4; ++key) o.track.add(key * 500'000, carAt(k, key * 0.5));
    scene.objects.push_back(std::move(o));
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < kSweeps; ++s) {
    SweepPoints sw;
    sw.timestamp_us = s * 50'000;
    sw.key_frame = s % 10 == 0;
    sw.origin = {10.0 * s * 0.05, 0.0, 1.84};
    sw.xyz.resize(3, kPointsPerSweep);
    std::vector<Eigen::Vector3f> local;
    for (int i = 0; i < kPointsPerSweep; ++i) {
      const double r = 60.0 * std::sqrt(u(rng)), a = 2 * M_PI * u(rng), kind = u(rng);
      Eigen::Vector3d p = sw.origin + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), -1.84);
      std::uint8_t label = openocc::kDriveableSurface;
      std::int32_t object = -1;
      if (kind < 0.25) {  // a building row
        p.y() = p.y() > 0 ? 15.0 : -15.0;
        p.z() = 6.0 * u(rng);
        label = openocc::kManmade;
      } else if (kind < 0.30) {  // a car's surface
        object = std::int32_t(rng() % kCars);
        const Box3D box = *scene.objects[std::size_t(object)].track.at(sw.timestamp_us, 0);
        const Eigen::Vector3d q(box.size.x() * (u(rng) - 0.5), -0.5 * box.size.y(), box.size.z() * (u(rng) - 0.5));
        p = box.pose() * q;
        label = openocc::kCar;
        local.push_back(q.cast<float>());
      }
      sw.xyz.col(i) = p.cast<float>();
      sw.label.push_back(sw.key_frame ? label : kUnlabelled);
      sw.object.push_back(object);
    }
    sw.local.resize(3, Eigen::Index(local.size()));
    for (std::size_t i = 0; i < local.size(); ++i) sw.local.col(Eigen::Index(i)) = local[i];
    scene.sweeps.push_back(std::move(sw));
  }
  return scene;
}

const SceneSweeps& scene() {
  static const SceneSweeps s = makeScene();
  return s;
}

// Six cameras around the ego as nuScenes has them (1600 x 900, focal 1266 px).
std::vector<KeyFrameInput::Camera> cameras(const SE3& global_from_ego) {
  std::vector<KeyFrameInput::Camera> out;
  for (double yaw_deg : {0.0, 55.0, -55.0, 180.0, 110.0, -110.0}) {
    const double a = yaw_deg * M_PI / 180.0;
    Eigen::Matrix3d r;
    r.col(0) = Eigen::Vector3d(std::sin(a), -std::cos(a), 0.0);  // image x: right
    r.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);                  // image y: down
    r.col(2) = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);   // optical axis
    PinholeCamera cam;
    cam.intrinsic << 1266, 0, 800, 0, 1266, 450, 0, 0, 1;
    cam.ego_from_camera = SE3(Eigen::Quaterniond(r), Eigen::Vector3d(1.5, 0.0, 1.6));
    out.push_back({cam, global_from_ego});
  }
  return out;
}

AnnotationConfig configFor(bool lidar_mask, bool camera_mask) {
  AnnotationConfig cfg;
  cfg.steps.lidar_mask = lidar_mask;
  cfg.steps.camera_mask = camera_mask;
  return cfg;
}

void BM_AnnotationSceneSetUp(benchmark::State& state) {
  const AnnotationConfig cfg;
  for (auto _ : state) {
    const KeyFrameAnnotator annotator(scene(), cfg);
    benchmark::ClobberMemory();
  }
  state.counters["points"] = double(scene().points());
}

// range(0): 0 labels only, 1 + LiDAR mask, 2 + camera mask; range(1): voxel size in cm.
void BM_AnnotateKeyFrame(benchmark::State& state) {
  const AnnotationConfig cfg = configFor(state.range(0) == 1, state.range(0) == 2);
  const KeyFrameAnnotator annotator(scene(), cfg);
  const double voxel = state.range(1) / 100.0;
  const std::size_t key = 20;
  const SE3 global_from_lidar(Eigen::Quaterniond::Identity(), scene().sweeps[key].origin);
  KeyFrameInput in;
  in.sweep = key;
  for (int k = 0; k < kCars; ++k) in.boxes.push_back(carAt(k, scene().sweeps[key].timestamp_us * 1e-6));
  in.cameras = cameras(SE3(Eigen::Quaterniond::Identity(), scene().sweeps[key].origin - Eigen::Vector3d(0.94, 0, 1.84)));
  const AnnotationTarget target{VoxelGridSpec::fromRange({-50, -50, -5}, {50, 50, 3}, Eigen::Vector3d::Constant(voxel)),
                                VolumeFrame::Lidar, global_from_lidar};
  std::int64_t occupied = 0;
  for (auto _ : state) {
    const OccupancyVolume v = annotator.annotate(in, target);
    occupied = v.numOccupied();
    benchmark::DoNotOptimize(occupied);
  }
  state.counters["key_frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["occupied"] = double(occupied);
}

}  // namespace

BENCHMARK(BM_AnnotationSceneSetUp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnnotateKeyFrame)
    ->ArgNames({"part", "voxel_cm"})
    ->ArgsProduct({{0, 1, 2}, {50, 25}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
