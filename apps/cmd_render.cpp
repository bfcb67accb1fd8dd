// occloop render DATAROOT --sample TOKEN --out DIR: pictures of one key frame.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/log/log.hpp"
#include "core/viz/bev_render.hpp"

namespace occloop::apps {
namespace {
namespace fs = std::filesystem;

struct RenderArgs {
  std::string dataroot;
  std::string version = "v1.0-mini";
  std::string sample;
  std::string out = "render";
  double range_m = 50.0;
  double pixels_per_m = 8.0;
};

int runRender(const RenderArgs& args) {
  const auto ds = nuscenes::Dataset::load(args.dataroot, args.version);
  const nuscenes::Sample& sample = ds.sampleOrFirst(args.sample);
  fs::create_directories(args.out);
  const std::string stem = sample.token.str();

  // LiDAR BEV in the ego frame of the LiDAR key frame.
  if (const auto* lidar = ds.sampleDataOf(sample, "LIDAR_TOP")) {
    const auto cloud = ds.loadLidar(*lidar);
    const SE3 ego_from_lidar = ds.egoFromSensor(*lidar);
    const Eigen::Matrix3Xf pts = ego_from_lidar.transformPoints(cloud.xyz.cast<double>()).cast<float>();
    const auto boxes = ds.boxes(sample, nuscenes::BoxFrame::Ego, lidar);
    LidarBevOptions opts;
    opts.view.half_range_m = args.range_m;
    opts.view.pixels_per_m = args.pixels_per_m;
    opts.z_min = -1.0;
    opts.z_max = 4.0;
    const auto path = childPath(args.out, stem + "_lidar_bev.png", "sample token");
    writePng(path, renderLidarBev(pts, boxes, opts,
                                  fmt::format("LIDAR_TOP  {} points  {} boxes  (ego frame, colour = height)",
                                              cloud.size(), boxes.size())));
    std::cout << path.string() << "\n";
  } else {
    log().warn("sample {} has no LIDAR_TOP key frame: no BEV picture", stem);
  }

  // Each camera with the boxes projected.
  for (const auto* sd : ds.sampleDataOf(sample)) {
    const auto& sensor = ds.sensorOf(*sd);
    if (sensor.modality != "camera") continue;
    ImageRGB image = ds.loadImage(*sd);
    PinholeCamera cam = ds.camera(*sd);
    cam.width = image.width;
    cam.height = image.height;
    const auto boxes = ds.boxes(sample, nuscenes::BoxFrame::Sensor, sd);
    const int inside = drawBoxesOnImage(image, cam, boxes);
    const auto path = childPath(args.out, stem + "_" + sensor.channel + ".png", "sample token and channel");
    writePng(path, image);
    std::cout << path.string() << "  (" << inside << " box centres in view)\n";
  }
  return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand("render", "BEV picture of the LiDAR sweep and camera images with boxes");
  sub->add_option("dataroot", args->dataroot, "Dataset root")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--version", args->version, "Table version folder")->capture_default_str();
  sub->add_option("--sample", args->sample, "Sample token (default: the first sample)");
  sub->add_option("--out", args->out, "Output folder")->capture_default_str();
  sub->add_option("--range", args->range_m, "Half width of the BEV picture (m)")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(1.0, 1000.0)));
  sub->add_option("--pixels-per-m", args->pixels_per_m, "BEV resolution")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(0.1, 100.0)));
  return {sub, [args] { return runRender(*args); }};
}

}  // namespace occloop::apps
