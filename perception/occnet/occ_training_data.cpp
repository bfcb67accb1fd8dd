#include "perception/occnet/occ_training_data.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "perception/metrics/bev_segmentation_metrics.hpp"
#include "perception/occnet/volume_tensor.hpp"
#include "perception/scene/map_raster.hpp"

namespace occloop {
namespace F = torch::nn::functional;

torch::Tensor matrixTensor(const Eigen::Matrix4d& m) {
  auto t = torch::empty({4, 4}, torch::kFloat64);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) t[r][c] = m(r, c);
  }
  return t.to(torch::kFloat32);
}

CameraTensors cameraTensors(const ImageRGB& image, const Eigen::Matrix4d& img_from_frame, const std::array<int64_t, 2>& size) {
  // The intrinsics follow the resize: pixel coordinates scale by the size ratios.
  Eigen::Matrix4d scale = Eigen::Matrix4d::Identity();
  scale(0, 0) = static_cast<double>(size[1]) / image.width;
  scale(1, 1) = static_cast<double>(size[0]) / image.height;
  return {imageTensor(image, size), matrixTensor(scale * img_from_frame)};
}

BevGridSpec modelSegmentationGrid(const OccNetConfig& c) {
  const auto& r = c.grid.range;
  const double res_x = (r[3] - r[0]) / static_cast<double>(c.grid.segmentation[1]);
  const double res_y = (r[4] - r[1]) / static_cast<double>(c.grid.segmentation[0]);
  if (std::abs(res_x - res_y) > 1e-9) {
    throw std::invalid_argument("model.grid.segmentation: the cells over grid.range must be square");
  }
  BevGridSpec g;
  g.min_x = r[0];
  g.min_y = r[1];
  g.resolution = res_x;
  g.nx = static_cast<int>(c.grid.segmentation[1]);
  g.ny = static_cast<int>(c.grid.segmentation[0]);
  return g;
}

ResampleRule resampleRuleOf(const OccDataConfig& data) {
  return resampleRuleNamed(data.resample, data.min_foreground_fraction);
}

VoxelGridSpec modelVoxelGrid(const OccNetConfig& c) {
  const auto& r = c.grid.range;
  const auto& d = c.grid.occupancy;  // Z, H, W
  const Eigen::Vector3d min(r[0], r[1], r[2]), max(r[3], r[4], r[5]);
  const Eigen::Vector3d size((r[3] - r[0]) / static_cast<double>(d[2]), (r[4] - r[1]) / static_cast<double>(d[1]),
                             (r[5] - r[2]) / static_cast<double>(d[0]));
  return VoxelGridSpec::fromRange(min, max, size, "model");
}

torch::Tensor imageTensor(const ImageRGB& image, const std::array<int64_t, 2>& size) {
  auto t = torch::from_blob(const_cast<std::uint8_t*>(image.pixels.data()), {image.height, image.width, 3},
                            torch::kUInt8)
               .permute({2, 0, 1})
               .to(torch::kFloat32)
               .div(255.0)
               .unsqueeze(0);
  if (t.size(2) != size[0] || t.size(3) != size[1]) {
    t = F::interpolate(t, F::InterpolateFuncOptions()
                              .size(std::vector<int64_t>{size[0], size[1]})
                              .mode(torch::kBilinear)
                              .align_corners(false));
  }
  const auto mean = torch::tensor({kImageMean[0], kImageMean[1], kImageMean[2]}, torch::kFloat32).view({1, 3, 1, 1});
  const auto std = torch::tensor({kImageStd[0], kImageStd[1], kImageStd[2]}, torch::kFloat32).view({1, 3, 1, 1});
  return ((t - mean) / std).squeeze(0);
}

OccFrameSet OccFrameSet::build(const nuscenes::Dataset& ds, const std::filesystem::path& index_json,
                               const std::vector<std::string>& scenes, const std::vector<std::string>& channels,
                               int64_t max_frames, VolumeFrame frame) {
  OccFrameSet set;
  set.index_json_ = index_json;
  set.index_.frame = frame;
  if (!index_json.empty()) {
    set.index_ = readOpenOccIndex(index_json);
    if (set.index_.frame != frame) {
      throw std::invalid_argument(index_json.string() + ": the occupancy is in the " + std::string(toString(set.index_.frame)) +
                                  " frame, model.grid.frame is " + std::string(toString(frame)));
    }
  }
  std::map<std::string, std::size_t> entry_of;
  for (std::size_t i = 0; i < set.index_.entries.size(); ++i) entry_of[set.index_.entries[i].sample_token] = i;
  const std::set<std::string> wanted(scenes.begin(), scenes.end());
  for (const auto& scene : ds.tables().scene) {
    if (!wanted.count(scene.name)) continue;
    const std::string location = ds.log(scene.log_token).location;
    const auto map_file = ds.dataroot() / "maps" / "expansion" / (location + ".json");
    if (!set.map_by_location_.count(location) && std::filesystem::exists(map_file)) {
      set.map_by_location_.emplace(location, nuscenes::readMapExpansion(map_file));
    }
    const auto map_it = set.map_by_location_.find(location);
    int previous = -1;
    for (const nuscenes::Sample* s : ds.samplesOf(scene)) {
      if (max_frames > 0 && static_cast<int64_t>(set.frames_.size()) >= max_frames) return set;
      const auto entry = entry_of.find(s->token.str());
      if (!index_json.empty() && entry == entry_of.end()) continue;  // the index covers this split's frames only
      const nuscenes::SampleData* lidar = ds.sampleDataOf(*s, "LIDAR_TOP");
      if (!lidar) throw std::runtime_error("sample " + s->token.str() + ": no LIDAR_TOP key frame");
      OccFrame f;
      f.scene = scene.name;
      f.sample_token = s->token.str();
      f.entry = entry == entry_of.end() ? 0 : entry->second;
      const SE3 global_from_frame =
          set.index_.frame == VolumeFrame::Lidar ? ds.globalFromSensor(*lidar) : ds.globalFromEgo(*lidar);
      f.world_from_frame = global_from_frame.matrix();
      set.ego_from_frame_.push_back(ds.globalFromEgo(*lidar).inverse() * global_from_frame);
      for (const auto& channel : channels) {
        const nuscenes::SampleData* cam = ds.sampleDataOf(*s, channel);
        if (!cam) throw std::runtime_error("sample " + f.sample_token + " (" + scene.name + "): no " + channel + " image");
        f.images.push_back(ds.pathOf(*cam));
        f.img_from_frame.push_back(ds.imgFromFrame(*cam, global_from_frame));
        const PinholeCamera pc = ds.camera(*cam);
        f.image_hw.push_back({pc.height, pc.width});
      }
      f.previous = previous;
      previous = static_cast<int>(set.frames_.size());
      set.boxes_.push_back(ds.boxes(*s, set.index_.frame == VolumeFrame::Lidar ? nuscenes::BoxFrame::Sensor
                                                                                 : nuscenes::BoxFrame::Ego, lidar));
      set.maps_.push_back(map_it == set.map_by_location_.end() ? nullptr : &map_it->second);
      set.frames_.push_back(std::move(f));
    }
  }
  if (set.frames_.empty()) {
    throw std::runtime_error((index_json.empty() ? ds.dataroot().string() : index_json.string()) + ": no frame of the " +
                             std::to_string(scenes.size()) + " scenes asked for" +
                             (index_json.empty() ? "" : " has occupancy in this index"));
  }
  return set;
}

std::vector<std::size_t> OccFrameSet::queueOf(std::size_t frame, int64_t queue) const {
  std::vector<std::size_t> out = {frame};
  while (static_cast<int64_t>(out.size()) < queue && frames_[out.back()].previous >= 0) {
    out.push_back(static_cast<std::size_t>(frames_[out.back()].previous));
  }
  std::reverse(out.begin(), out.end());
  return out;
}

OccNetInput OccFrameSet::input(const std::vector<std::size_t>& frames, const std::array<int64_t, 2>& size) const {
  std::vector<torch::Tensor> images, projections, poses;
  for (const std::size_t i : frames) {
    const OccFrame& f = frames_[i];
    std::vector<torch::Tensor> cams, projs;
    for (std::size_t c = 0; c < f.images.size(); ++c) {
      const ImageRGB image = readImage(f.images[c]);
      CameraTensors t = cameraTensors(image, f.img_from_frame[c], size);
      cams.push_back(std::move(t.image));
      projs.push_back(std::move(t.img_from_frame));
    }
    images.push_back(torch::stack(cams));
    projections.push_back(torch::stack(projs));
    poses.push_back(matrixTensor(f.world_from_frame));
  }
  return {torch::stack(images), torch::stack(projections), torch::stack(poses)};
}

OccupancyVolume OccFrameSet::volume(std::size_t frame) const {
  if (!hasLabels()) throw std::logic_error("OccFrameSet: frames without an occupancy index have no labels");
  return readOpenOccV1Entry(index_json_, index_, index_.entries[frames_[frame].entry]);
}

torch::Tensor OccFrameSet::segmentationTarget(std::size_t i, const OccNetConfig& model) const {
  const BevGridSpec seg_grid = modelSegmentationGrid(model);
  const auto labels = bevSegmentationLabels(maps_[i], SE3(Eigen::Isometry3d(frames_[i].world_from_frame)), boxes_[i], seg_grid);
  std::vector<torch::Tensor> layers;
  for (const auto& layer : labels) layers.push_back(torch::tensor(layer).view({seg_grid.ny, seg_grid.nx}));
  return torch::stack(layers).narrow(0, 0, std::min<int64_t>(4, model.heads.segmentation_classes));
}

OccTargets OccFrameSet::targets(const std::vector<std::size_t>& frames, const OccNetConfig& model,
                                const ResampleRule& rule) const {
  std::vector<torch::Tensor> labels, flows, segs;
  const VoxelGridSpec grid = modelVoxelGrid(model);
  for (const std::size_t i : frames) {
    OccupancyVolume v = volume(i);
    if (!v.spec().sameGrid(grid, 1e-6)) v = v.resampled(grid, v.frame(), SE3(), rule);
    const auto& d = v.spec().dims;
    labels.push_back(labelsToTensor(v));
    auto flow = torch::zeros({2, d.z(), d.y(), d.x()});
    if (v.hasFlow()) {
      flow = torch::from_blob(const_cast<Eigen::Vector2f*>(v.flow().data()), {d.z(), d.y(), d.x(), 2}, torch::kFloat32)
                 .permute({3, 0, 1, 2})
                 .clone();
    }
    flows.push_back(flow);
    segs.push_back(segmentationTarget(i, model));
  }
  OccTargets t{torch::stack(labels), torch::stack(flows), torch::stack(segs), {}};
  if (model.heads.detection.queries > 0) {
    for (const std::size_t i : frames) t.detection.push_back(detectionTargets(boxes_[i], model.grid.range));
  }
  return t;
}

}  // namespace occloop
