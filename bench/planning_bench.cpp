// The planning core's hot paths on one core: a whole plan() call and the rasterizers.
//
//   BM_PlanSampling        1800 ST-P3 candidates x 6 poses, all six cost terms, everything per call
//                          (sampling, prefix sums of the BEV stack, scoring, argmin); no refinement.
//   BM_PlanSampling/ceres  the same with the Ceres smoother.
//   BM_PlanSampling/2..4   the learned cost volume (its network on the BEV stack + the
//                          learned_volume term), the GRU refiner, and both (the whole ST-P3
//                          planner), with untrained weights (the same cost as trained ones).
//   BM_PlanLaneKeeping     the closed loop's lane-keeping planner (configs/planners/stp3_lanekeeping.yaml)
//                          on the same street with a route: 2160 ramped candidates, twelve terms;
//                          counters: milliseconds of each stage and term per call, candidates
//                          scored in full; /1 as shipped (branch and bound), /0 scoring all.
//   BM_SampleStp3          the ST-P3 sampler alone (1800 candidates x 6 poses).
//   BM_RasterizeOccupancy  a 200 x 200 x 16 semantic volume with flow -> the 7-layer BEV stack.
//   BM_RasterizeBoxes      60 boxes -> the BEV stack.
//   BM_PlanPython/0        a planner written in Python that keeps its speed (python/examples/
//                          keep_speed.py): what crossing into Python costs per plan (the input's
//                          BEV stack and boxes copied into numpy, the poses back).
//   BM_PlanPython/1        the Python route follower (configs/planners/python_route_follower.yaml).
// Run with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true for medians.

#include <benchmark/benchmark.h>

#include <random>

#include <unistd.h>

#include <filesystem>

#include "planning/gru/gru_refiner.hpp"
#include "planning/gru/learned_cost_volume.hpp"
#include "planning/planners/planner.hpp"
#include "planning/planners/planner_config.hpp"
#include "python/planner/python_planner.hpp"
#include "planning/sampling/trajectory_sampler.hpp"
#include "planning/raster/rasterizer.hpp"

namespace {
using namespace occloop;

// A street scene: a 10 m road along x with dividers, buildings and trees beside it, parked and
// moving cars, on the OpenOcc v1 grid in the ego frame.
OccupancyVolume streetVolume() {
  OccupancyVolume v(VoxelGridSpec::fromRange({-50, -50, -1}, {50, 50, 7}, {0.5, 0.5, 0.5}, "bench"), VolumeFrame::Ego,
                    ClassScheme::OpenOcc);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  const auto& s = v.spec();
  auto& flow = v.enableFlow();
  for (int y = 0; y < s.dims.y(); ++y) {
    for (int x = 0; x < s.dims.x(); ++x) {
      const Eigen::Vector3d c = s.centerOf({x, y, 0});
      const double ay = std::abs(c.y());
      v.setLabel(x, y, 0, ay < 5 ? openocc::kDriveableSurface : ay < 8 ? openocc::kSidewalk : openocc::kTerrain);
      int height = 0;
      std::uint8_t label = openocc::kFree;
      if (ay > 12 && u(rng) < 0.6) {
        height = 10;
        label = openocc::kManmade;
      } else if (ay > 8 && ay < 12 && u(rng) < 0.3) {
        height = 6;
        label = openocc::kVegetation;
      }
      for (int z = 1; z <= height && z < s.dims.z(); ++z) v.setLabel(x, y, z, label);
    }
  }
  for (int car = 0; car < 25; ++car) {
    const double cx = -45 + 90 * u(rng), cy = (u(rng) < 0.5 ? -1 : 1) * (1.5 + 2.5 * u(rng));
    const float vx = u(rng) < 0.5 ? 0.f : static_cast<float>(8 * u(rng));
    for (int y = 0; y < s.dims.y(); ++y) {
      for (int x = 0; x < s.dims.x(); ++x) {
        const Eigen::Vector3d c = s.centerOf({x, y, 0});
        if (std::abs(c.x() - cx) > 2.2 || std::abs(c.y() - cy) > 0.9) continue;
        for (int z = 1; z <= 3; ++z) {
          v.setLabel(x, y, z, openocc::kCar);
          flow[s.flatIndex(x, y, z)] = {vx, 0.f};
        }
      }
    }
  }
  return v;
}

PlanningInput streetInput() {
  SceneEstimate scene;
  scene.occupancy = streetVolume();
  RasterizerParams p;
  p.classes = "full";
  PlanningInput in;
  in.bev = makeRasterizer("occupancy", p)->rasterize(scene, BevGridSpec::stp3());
  // Lane dividers at y = 0 (dashed) on the road.
  const BevGridSpec& g = in.bev.grid;
  const int j = g.cellOf({0, 0.1})->y();
  for (int i = 0; i < g.nx; ++i) {
    if ((i / 4) % 2 == 0) in.bev.lane_divider[g.flatIndex(i, j)] = 1.f;
  }
  in.ego.speed = 7.0;
  in.ego.yaw_rate = 0.02;
  return in;
}

// Untrained checkpoints of the GRU and the learned cost volume in a temporary folder (removed at exit).
struct BenchCheckpoints {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("occloop_bench_" + std::to_string(::getpid()));
  BenchCheckpoints() {
    GruRefinerNet gru(GruRefinerParams{});
    saveGruCheckpoint(gru, dir / "gru.pt");
    LearnedCostVolumeNet volume(LearnedCostVolumeParams{});
    saveCostVolumeCheckpoint(volume, dir / "cost_volume.pt");
  }
  ~BenchCheckpoints() { std::filesystem::remove_all(dir); }
};
const std::filesystem::path& benchCheckpoints() {
  static const BenchCheckpoints checkpoints;
  return checkpoints.dir;
}

std::string plannerYaml(int variant) {
  const std::string dir = benchCheckpoints().string();
  const std::string gru = "refiner: {name: gru, checkpoint: " + dir + "/gru.pt}\n";
  const std::string volume = "cost_volume: {name: learned, checkpoint: " + dir + "/cost_volume.pt}\n"
                             "costs: [{name: safety}, {name: headway}, {name: drivable, weight: 5}, {name: lane_divider}, "
                             "{name: comfort, weight: 0.1}, {name: progress, weight: 0.5}, {name: learned_volume}]\n";
  switch (variant) {
    case 0: return "refiner: {name: none}\n";
    case 1: return "refiner: {name: ceres}\n";
    case 2: return volume;
    case 3: return gru;
    default: return volume + gru;
  }
}

void BM_PlanSampling(benchmark::State& state) {
  registerGruRefiner();
  registerLearnedCostVolume();
  const PlanningInput in = streetInput();
  const auto planner = makePlanner("sampling", YAML::Load(plannerYaml(static_cast<int>(state.range(0)))), "bench");
  std::map<std::string, double> ms;
  for (auto _ : state) {
    const Plan plan = planner->plan(in);
    benchmark::DoNotOptimize(plan.chosen);
    for (const auto& [k, v] : plan.timings_ms) ms[k] += v;
  }
  state.counters["candidates"] = 1800;
  for (const auto& [k, v] : ms) state.counters[k + "_ms"] = v / state.iterations();
  static const char* labels[] = {"no refinement", "ceres", "learned cost volume", "gru", "learned cost volume + gru"};
  state.SetLabel(labels[state.range(0)]);
}
BENCHMARK(BM_PlanSampling)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

// The lane-keeping planner (configs/planners/stp3_lanekeeping.yaml) on the street, a route along
// its right lane, the ego accelerating: 1800 + 360 ramped candidates, twelve cost terms; the
// planner keeps its previous plan between calls, as in the closed loop. /1 as shipped (pruning the
// grid terms), /0 with every term on every candidate.
void BM_PlanLaneKeeping(benchmark::State& state) {
  YAML::Node yaml = loadPlannerYaml(std::filesystem::path(OCCLOOP_SOURCE_DIR) / "configs/planners/stp3_lanekeeping.yaml");
  if (state.range(0) == 0) yaml["params"].remove("pruning");
  const auto planner = makePlanner(plannerConfigFromYaml(yaml, "stp3_lanekeeping.yaml"));
  PlanningInput in = streetInput();
  for (double x = -5.0; x <= 80.0; x += 2.0) in.route_centreline.push_back({x, -1.75});
  in.ego.acceleration = 0.5;
  std::map<std::string, double> ms;
  double scored = 0;
  for (auto _ : state) {
    const Plan plan = planner->plan(in);
    benchmark::DoNotOptimize(plan.chosen);
    for (const auto& [k, v] : plan.timings_ms) ms[k] += v;
    scored += plan.costs.scored;
  }
  for (const auto& [k, v] : ms) state.counters[k + "_ms"] = v / state.iterations();
  state.counters["scored"] = scored / state.iterations();
  state.SetLabel(state.range(0) ? "pruning" : "every candidate scored");
}
BENCHMARK(BM_PlanLaneKeeping)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PlanPython(benchmark::State& state) {
  registerPythonPlanner();
  const std::filesystem::path root = OCCLOOP_SOURCE_DIR;
  const auto planner =
      state.range(0) == 0
          ? makePlanner("python", YAML::Load("{module: " + (root / "python/examples/keep_speed.py").string() + ", class: KeepSpeed}"), "bench")
          : makePlanner(loadPlannerConfig(root / "configs/planners/python_route_follower.yaml"));
  PlanningInput in = streetInput();
  for (double x = -5.0; x <= 80.0; x += 2.0) in.route_centreline.push_back({x, 0.0});
  for (auto _ : state) {
    const Plan plan = planner->plan(in);
    benchmark::DoNotOptimize(plan.trajectory.points.data());
  }
  state.SetLabel(state.range(0) == 0 ? "keep speed (the crossing alone)" : "route follower");
}
BENCHMARK(BM_PlanPython)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_SampleStp3(benchmark::State& state) {
  PlanningInput in;
  in.ego.speed = 7.0;
  in.ego.yaw_rate = 0.02;
  const auto sampler = makeStp3Sampler(Stp3SamplerParams{});
  for (auto _ : state) {
    const CandidateSet c = sampler->sample(in);
    benchmark::DoNotOptimize(c.x.data());
  }
}
BENCHMARK(BM_SampleStp3)->Unit(benchmark::kMicrosecond);

void BM_RasterizeOccupancy(benchmark::State& state) {
  SceneEstimate scene;
  scene.occupancy = streetVolume();
  RasterizerParams p;
  p.classes = state.range(0) == 0 ? "vehicle_pedestrian" : "full";
  const auto r = makeRasterizer("occupancy", p);
  for (auto _ : state) {
    BevLayers b = r->rasterize(scene, BevGridSpec::stp3());
    benchmark::DoNotOptimize(b.obstacle.data());
  }
  state.SetLabel(p.classes);
}
BENCHMARK(BM_RasterizeOccupancy)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RasterizeBoxes(benchmark::State& state) {
  SceneEstimate scene;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-45, 45);
  for (int i = 0; i < 60; ++i) {
    Box3D b;
    b.center = {u(rng), u(rng), 0.8};
    b.size = {4.5, 1.9, 1.6};
    b.rotation = quaternionFromYaw(u(rng) / 10);
    b.velocity = {3, 0, 0};
    b.category = "vehicle.car";
    scene.boxes.push_back(b);
  }
  const auto r = makeRasterizer("boxes");
  for (auto _ : state) {
    BevLayers b = r->rasterize(scene, BevGridSpec::stp3());
    benchmark::DoNotOptimize(b.obstacle.data());
  }
}
BENCHMARK(BM_RasterizeBoxes)->Unit(benchmark::kMillisecond);

}  // namespace
