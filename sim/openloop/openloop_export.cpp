#include "sim/openloop/openloop_export.hpp"

#include "core/formats/file_io.hpp"
#include "core/formats/npy.hpp"

namespace occloop {

void exportSample(const std::filesystem::path& dir, const std::string& row, const OpenLoopSample& s,
                  const OpenLoopMetricInput& m) {
  const std::filesystem::path folder = dir / fileSafeName(row);
  std::filesystem::create_directories(folder);
  auto poses = [](const Trajectory& t) {
    std::vector<double> v;
    for (const auto& p : t.points) v.insert(v.end(), {p.x, p.y, p.yaw});
    return v;
  };
  auto track = [](const std::vector<Eigen::Vector2d>& t) {
    std::vector<double> v;
    for (const auto& p : t) v.insert(v.end(), {p.x(), p.y()});
    return v;
  };
  const std::size_t n = m.plan.size();
  NpzArchive npz;
  npz["plan"] = NpyArray::from<double>({n, 3}, poses(m.plan));
  npz["gt"] = NpyArray::from<double>({n, 3}, poses(m.gt));
  npz["plan_lidar"] = NpyArray::from<double>({n, 2}, track(lidarOriginTrack(m.plan, m.ego_from_lidar)));
  npz["gt_lidar"] = NpyArray::from<double>({n, 2}, track(lidarOriginTrack(m.gt, m.ego_from_lidar)));
  std::vector<std::uint8_t> occ;
  for (const auto& layer : m.obstacles_lidar) {
    for (float v : layer) occ.push_back(v > 0.5f ? 1 : 0);
  }
  npz["obstacles"] = NpyArray::from<std::uint8_t>(
      {m.obstacles_lidar.size(), std::size_t(m.grid.ny), std::size_t(m.grid.nx)}, occ);
  const auto command = static_cast<std::int32_t>(s.observation.route.command);
  npz["command"] = NpyArray::from<std::int32_t>({}, std::vector<std::int32_t>{command});
  writeNpz(childPath(folder, s.observation.sample_token + ".npz", "sample token"), npz);
}

}  // namespace occloop
