// occloop plan-viz: plans once on one input and draws the BEV layers, every candidate coloured by
// cost, the chosen and the refined trajectory.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/occupancy_io.hpp"
#include "planning/planners/planner_config.hpp"
#include "planning/raster/rasterizer.hpp"
#include "planning/viz/plan_render.hpp"

namespace occloop::apps {
namespace {
namespace fs = std::filesystem;

struct PlanVizArgs {
  std::string dataroot, version = "v1.0-mini", sample;
  std::string occupancy;
  std::string lidar_to_ego = "0.943713,0,1.84023,-90";  // nuScenes' usual LIDAR_TOP calibration
  std::string planner_config;
  std::string rasterizer;
  std::string classes = "vehicle_pedestrian";
  double speed = -1;
  std::string command = "forward";
  std::string out = "plan.png";
  double range = 40;
};

int runPlanViz(const PlanVizArgs& args) {
  SceneEstimate scene;
  std::string title;
  double speed = args.speed;
  std::string rasterizer = args.rasterizer;
  if (!args.occupancy.empty()) {
    OccFormat format;
    scene.occupancy = readOccupancyFile(args.occupancy, &format);
    if (scene.occupancy->frame() == VolumeFrame::Lidar) scene.ego_from_occupancy = parsePoseText(args.lidar_to_ego, "--lidar-to-ego");
    if (rasterizer.empty()) rasterizer = "occupancy";
    title = fmt::format("{} ({})", fs::path(args.occupancy).filename().string(), toString(format));
  } else if (!args.dataroot.empty()) {
    const auto ds = nuscenes::Dataset::load(args.dataroot, args.version);
    const nuscenes::Sample& s = ds.sampleOrFirst(args.sample);
    const nuscenes::SampleData* lidar = ds.sampleDataOf(s, "LIDAR_TOP");
    if (!lidar) {
      throw std::runtime_error("sample " + s.token.str() + " has no LIDAR_TOP key frame in sample_data");
    }
    scene.boxes = ds.boxes(s, nuscenes::BoxFrame::Ego, lidar);
    if (speed < 0) {
      // Speed from the neighbouring key frames' ego poses, where they exist.
      const nuscenes::Sample* other = !s.next.empty() ? &ds.sample(s.next) : !s.prev.empty() ? &ds.sample(s.prev) : nullptr;
      if (other) {
        const auto* o = ds.sampleDataOf(*other, "LIDAR_TOP");
        if (o) {
          const double d = (ds.globalFromEgo(*o).translation() - ds.globalFromEgo(*lidar).translation()).head<2>().norm();
          speed = d / (1e-6 * std::abs(double(o->timestamp - lidar->timestamp)));
        }
      }
    }
    if (rasterizer.empty()) rasterizer = "boxes";
    title = "sample " + s.token.str().substr(0, 8);
  } else {
    throw std::invalid_argument("plan-viz needs --occupancy FILE or --dataroot DIR");
  }
  if (speed < 0) speed = 5.0;
  RasterizerParams rp;
  rp.classes = args.classes;
  PlanningInput input;
  input.ego.speed = speed;
  input.command = commandFromString(args.command);
  input.bev = makeRasterizer(rasterizer, rp)->rasterize(scene, BevGridSpec::stp3());
  input.boxes = scene.boxes;
  const PlannerConfig config = args.planner_config.empty() ? PlannerConfig{} : loadPlannerConfig(args.planner_config);
  const auto planner = makePlanner(config);
  const Plan plan = planner->plan(input);
  PlanRenderOptions ro;
  ro.half_range_m = args.range;
  title += fmt::format("  {} on {}  v={:.1f} m/s  {}", planner->name(), rasterizer, speed, args.command);
  writePng(args.out, renderPlan(input, plan, title, ro));
  std::cout << args.out << "\n";
  for (const auto& [k, v] : plan.timings_ms) {
    if (k.rfind("term:", 0) != 0) std::cout << fmt::format("  {:<8} {:8.3f} ms\n", k, v);
  }
  std::cout << fmt::format("  scored in full: {} of {} candidates ({} allowed)\n", plan.costs.scored,
                           plan.candidates.size(), plan.allowed.size());
  const auto& end = plan.trajectory.points.back();
  std::cout << fmt::format("  end of plan: x {:.2f} m, y {:.2f} m, v {:.2f} m/s\n", end.x, end.y, end.v);
  return 0;
}

}  // namespace

Command addPlanVizCommand(CLI::App& app) {
  auto args = std::make_shared<PlanVizArgs>();
  CLI::App* sub = app.add_subcommand("plan-viz", "Plan once and draw the BEV, all candidates by cost and the plan");
  sub->add_option("--occupancy", args->occupancy, "An occupancy file (OpenOcc v1 index/_occ.npy, labels.npz)");
  sub->add_option("--dataroot", args->dataroot, "A nuScenes-layout dataroot (boxes of one sample)");
  sub->add_option("--version", args->version, "Table version folder")->capture_default_str();
  sub->add_option("--sample", args->sample, "Sample token (default: the first)");
  sub->add_option("--lidar-to-ego", args->lidar_to_ego, "Ego-from-LiDAR 'x,y,z,yaw_deg' for LiDAR-frame volumes")
      ->capture_default_str()
      ->check(poseText());
  sub->add_option("--planner", args->planner_config, "Planner config YAML (default: sampling with ST-P3 defaults)");
  sub->add_option("--rasterizer", args->rasterizer, "boxes | occupancy | segmentation (default: from the input)");
  sub->add_option("--classes", args->classes, "Obstacle classes: vehicle_pedestrian, vehicle, all, full")
      ->capture_default_str()
      ->check(CLI::IsMember(rasterizerClassSubsets()));
  sub->add_option("--speed", args->speed, "Ego speed (m/s); default from the log, else 5")
      ->check(inDomain(Domain::closed(0.0, 100.0)));
  sub->add_option("--command", args->command, "left | forward | right")->capture_default_str();
  sub->add_option("--out", args->out, "Output PNG")->capture_default_str();
  sub->add_option("--range", args->range, "Half width of the picture (m)")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(1.0, 1000.0)));
  return {sub, [args] { return runPlanViz(*args); }};
}

}  // namespace occloop::apps
