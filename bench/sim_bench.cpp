// Ray casting, the simulator's hot path: LiDAR sweeps and camera-visibility masks in a generated
// town (3 x 3 grid of 150 m blocks with buildings, trees, poles and construction zones).
//
//   BM_LidarSweep/threads      one 32 x 1084 ray sweep; counter rays_per_s
//   BM_CameraVisibility        six cameras at a stride of 8 px into the Occ3D grid; rays_per_s
//   BM_Voxelize                exact occupancy of the OpenOcc v1 grid with traffic
//   BM_OpenLoop/row/samples    `occloop openloop` on a generated set (OCCLOOP_BENCH_DATAROOT, e.g.
//                              the default set in .cache/synth-*): one row (0 Bbox GT, 1 Occupancy
//                              GT (full)) over the first N validation samples, every metric, results
//                              written; counter samples_per_s. N = 1 measures the fixed cost (loading
//                              the tables, the occupancy index, the map), so that
//                              per-sample cost = (t(N) - t(1)) / (N - 1).
//   BM_ClosedLoop/row/rate_hz/visibility/planner
//                              one 20 s closed-loop episode in dense reactive traffic (4 x 4 grid of
//                              two-lane 200 m roads, a departure every 0.25 s), the ST-P3 planner
//                              (0 the closed-loop variant, 1 the lane-keeping one) on
//                              row 0 Bbox GT or 1 Occupancy GT (full), replanning at rate_hz, with
//                              (1) or without (0) the visibility filter of boxes and occupancy;
//                              counters: real_time_factor (simulated / wall seconds), vehicles (mean
//                              in the simulation) and the wall time per simulated second of each
//                              stage (sumo, observe, visibility, plan, control, metrics) in ms.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdlib>

#include "core/log/log.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "core/grid/camera_visibility.hpp"
#include "sim/sensors/lidar_sim.hpp"
#include "sim/sensors/sensor_rig.hpp"
#include "sim/traffic/scenario_generation.hpp"
#include "sim/world/voxelizer.hpp"

namespace {
using namespace occloop;

struct Town {
  World world;
  std::vector<WorldPart> parts;
  Town() {
    const auto dir = std::filesystem::temp_directory_path() / "occloop-bench-town";
    std::filesystem::create_directories(dir);
    NetGenerationParams p;
    p.grid_number = 3;
    p.grid_length = 150;
    generateNet(p, dir / "grid.net.xml");
    world = buildWorld(SumoNet::load(dir / "grid.net.xml"), WorldParams{});
    for (const auto& o : world.objects) parts.insert(parts.end(), o.parts.begin(), o.parts.end());
    // Traffic: a row of cars along the road the sensors sit on.
    for (int i = 0; i < 20; ++i) {
      ActorState a;
      a.id = "car" + std::to_string(i);
      a.type_id = i % 5 == 0 ? "truck_pipes" : "car";
      a.center = {151.6 + (i % 2 ? 3.2 : 0.0), 20.0 + 6.5 * i, 0};
      a.yaw = M_PI / 2;
      a.length = i % 5 == 0 ? 11.0 : 4.6;
      a.width = 1.9;
      a.height = 1.5;
      for (const auto& part : actorShape(a).parts) parts.push_back(part);
    }
  }
};

const Town& town() {
  static Town t;
  return t;
}

void BM_LidarSweep(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  const RayScene scene(town().parts, &town().world.ground);
  const LidarSpec spec;
  const SE3 pose(quaternionFromYaw(M_PI / 2), Eigen::Vector3d(148.4, 75, 1.84));
  std::size_t points = 0;
  for (auto _ : state) {
    const LidarSweep s = simulateLidar(scene, spec, pose, 1);
    points = s.cloud.size();
    benchmark::DoNotOptimize(points);
  }
  state.counters["rays_per_s"] = benchmark::Counter(double(spec.beams * spec.azimuth_steps) * state.iterations(),
                                                     benchmark::Counter::kIsRate);
  state.counters["points"] = double(points);
}
BENCHMARK(BM_LidarSweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CameraVisibility(benchmark::State& state) {
  const SensorRig rig = SensorRig::load("configs/sensors/nuscenes_rig.yaml");
  std::vector<PinholeCamera> cams;
  for (const auto& c : rig.cameras) cams.push_back(c.camera());
  VoxelizeRequest r;
  r.spec = VoxelGridSpec::preset("occ3d");
  r.world_from_volume = SE3(quaternionFromYaw(M_PI / 2), Eigen::Vector3d(148.4, 75, 0));
  OccupancyVolume v = voxelize(town().world, {}, r);
  for (auto _ : state) {
    v.dropCameraMask();
    markCameraVisibility(v, cams, SE3(), 8);
    benchmark::DoNotOptimize(v.cameraMask().data());
  }
  const double rays = 6.0 * (1600 / 8) * (900 / 8 + 1);
  state.counters["rays_per_s"] = benchmark::Counter(rays * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CameraVisibility)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Voxelize(benchmark::State& state) {
  VoxelizeRequest r;
  r.spec = VoxelGridSpec::preset("openocc_v1");
  r.world_from_volume = SE3(quaternionFromYaw(M_PI / 2), Eigen::Vector3d(148.4, 75, 1.84));
  for (auto _ : state) {
    OccupancyVolume v = voxelize(town().world, {}, r);
    benchmark::DoNotOptimize(v.labels().data());
  }
}
BENCHMARK(BM_Voxelize)->Unit(benchmark::kMillisecond);

}  // namespace

void BM_OpenLoop(benchmark::State& state) {
  const char* root = std::getenv("OCCLOOP_BENCH_DATAROOT");
  if (!root) {
    state.SkipWithError("set OCCLOOP_BENCH_DATAROOT to a generated set (e.g. .cache/synth-<hash>)");
    return;
  }
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  setLogLevel("warn");
  OpenLoopConfig cfg;
  cfg.samples.occupancy_index = "occupancy/openocc_v1/occ_gt_val.json";
  cfg.max_samples = static_cast<int>(state.range(1));
  cfg.bootstrap = 0;
  RowConfig row;
  row.name = state.range(0) == 0 ? "Bbox GT" : "Occupancy GT (full)";
  row.pipeline.source = state.range(0) == 0 ? "gt_boxes" : "gt_occupancy";
  row.pipeline.rasterizer = state.range(0) == 0 ? "boxes" : "occupancy";
  row.pipeline.classes = state.range(0) == 0 ? "vehicle_pedestrian" : "full";
  row.pipeline.planner = std::string(OCCLOOP_SOURCE_DIR) + "/configs/planners/stp3.yaml";
  cfg.rows = {row};
  cfg.report.snapshots = 0;
  const auto out = std::filesystem::temp_directory_path() / "occloop-bench-openloop";
  for (auto _ : state) {
    std::filesystem::remove_all(out);
    const auto rows = runOpenLoop(cfg, root, out);
    benchmark::DoNotOptimize(rows.data());
  }
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * cfg.max_samples,
                                                       benchmark::Counter::kIsRate);
  state.SetLabel(row.name);
}
BENCHMARK(BM_OpenLoop)->Args({0, 1})->Args({0, 100})->Args({1, 1})->Args({1, 100})->Unit(benchmark::kMillisecond)->UseRealTime();

const BuiltScenario& denseTraffic() {
  static const BuiltScenario scenario = [] {
    ScenarioConfig c;
    c.name = "bench_dense_traffic";
    c.seed = 7;
    c.duration = 20.0;
    NetGenerationParams net;
    net.kind = "grid";
    net.grid_number = 4;
    net.grid_length = 200;
    net.lanes = 2;
    net.sidewalks = false;
    net.crossings = false;
    c.net.generate = net;
    TripGenerationParams trips;
    trips.end = 200;
    trips.vehicle_period = 0.25;
    trips.pedestrians = false;
    c.random_trips = trips;
    c.ego.route = {"A0B0", "B0C0", "C0D0"};
    c.ego.position = 20;
    c.ego.speed = 5;
    const auto dir = std::filesystem::temp_directory_path() / "occloop-bench-closedloop";
    return buildScenario(c, dir / "scenario.yaml", dir);
  }();
  return scenario;
}

void BM_ClosedLoop(benchmark::State& state) {
  setLogLevel("warn");
  const BuiltScenario& s = denseTraffic();
  PipelineConfig p;
  p.source = state.range(0) == 0 ? "gt_boxes" : "gt_occupancy";
  p.rasterizer = state.range(0) == 0 ? "boxes" : "occupancy";
  p.classes = state.range(0) == 0 ? "vehicle_pedestrian" : "full";
  const bool lane_keeping = state.range(3) == 1;
  p.planner = std::string(OCCLOOP_SOURCE_DIR) + "/configs/planners/" +
              (lane_keeping ? "stp3_lanekeeping.yaml" : "stp3_closedloop.yaml");
  const PlanningStack stack(p);
  ClosedLoopParams params;
  params.replan_rate_hz = static_cast<double>(state.range(1));
  params.end_on_collision = false;
  params.visibility.boxes = params.visibility.occupancy = state.range(2) == 1;
  params.visibility.sensor_rig = std::string(OCCLOOP_SOURCE_DIR) + "/configs/sensors/nuscenes_rig.yaml";
  EpisodeResult r;
  double wall = 0, simulated = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    r = runEpisode(s, stack, params, ScoringConfig{}, ExpertRun{s.route_length, {}});
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += r.steps.size() * 0.1;
  }
  state.counters["real_time_factor"] = simulated / wall;
  const double sim_s = r.steps.size() * 0.1;
  for (const auto& [stage, ms] : r.stage_ms) state.counters[stage + "_ms_per_s"] = ms / sim_s;
  state.SetLabel(p.source + (state.range(1) == 10 ? " @ 10 Hz" : " @ 2 Hz") + (state.range(2) == 1 ? ", visibility" : "") +
                 (lane_keeping ? ", lane-keeping" : ""));
}
BENCHMARK(BM_ClosedLoop)
    ->Args({0, 10, 0, 0})
    ->Args({0, 2, 0, 0})
    ->Args({1, 10, 0, 0})
    ->Args({1, 2, 0, 0})
    ->Args({1, 10, 1, 0})
    ->Args({1, 2, 1, 0})
    ->Args({0, 10, 0, 1})
    ->Args({0, 2, 0, 1})
    ->Args({1, 10, 0, 1})
    ->Args({1, 2, 0, 1})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
