// occloop render-occ IN --out FILE.png: a top-down picture of an occupancy volume.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/viz/bev_render.hpp"

namespace occloop::apps {
namespace {

struct RenderOccArgs {
  std::string in;
  std::string out = "occupancy_bev.png";
  int pixels_per_voxel = 4;
};

int runRenderOcc(const RenderOccArgs& args) {
  OccFormat format;
  const OccupancyVolume v = readOccupancyFile(args.in, &format);
  OccupancyBevOptions opts;
  opts.pixels_per_voxel = args.pixels_per_voxel;
  const std::string title = fmt::format("{} ({} frame, {} classes): {} occupied voxels", toString(format),
                                        toString(v.frame()), toString(v.scheme()), v.numOccupied());
  writePng(args.out, renderOccupancyBev(v, {}, opts, title));
  std::cout << args.out << "\n";
  return 0;
}

}  // namespace

Command addRenderOccCommand(CLI::App& app) {
  auto args = std::make_shared<RenderOccArgs>();
  CLI::App* sub = app.add_subcommand("render-occ", "Top-down PNG of an occupancy volume in class colours");
  sub->add_option("in", args->in, "An OpenOcc index .json or folder, an _occ.npy, or a labels.npz")->required();
  sub->add_option("--out", args->out, "Output PNG")->capture_default_str();
  sub->add_option("--pixels-per-voxel", args->pixels_per_voxel, "Picture scale")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(1, 64)));
  return {sub, [args] { return runRenderOcc(*args); }};
}

}  // namespace occloop::apps
