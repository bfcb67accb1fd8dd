#include "perception/occnet/occnet_source.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "perception/occnet/occ_trainer.hpp"
#include "perception/occnet/occ_training_data.hpp"
#include "perception/sources/perception_source.hpp"
#include "perception/sources/prediction_sources.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

// What the model says about one observation, in the model's frame.
struct OccNetPrediction {
  OccupancyVolume occupancy;        // on the openocc_v1 grid
  std::vector<float> segmentation;  // layers x cells on the model's segmentation grid (probabilities)
  int layers = 0;
  std::vector<Detection> detections;  // best first
};

// One checkpoint's model and temporal state, shared by the sources of one process that name it.
class OccNetRunner {
 public:
  explicit OccNetRunner(const fs::path& checkpoint)
      : device_(torch::cuda::is_available() ? torch::kCUDA : torch::kCPU), model_(loadOccNetCheckpoint(checkpoint)) {
    model_->to(device_);
    model_->eval();
  }
  const OccNetConfig& config() const { return model_->config(); }
  SE3 egoFromFrame(const Observation& o) const { return config().grid.frame == "lidar" ? o.ego_from_lidar : SE3(); }

  // The prediction for `o`: computed once per observation (scene, sample, time), the last kept.
  std::shared_ptr<const OccNetPrediction> predict(const Observation& o) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (last_ && o.scene == last_scene_ && o.sample_token == last_sample_ && o.timestamp_us == last_t_us_) return last_;
    const bool continues = !state_.empty() && o.scene == state_scene_ && o.timestamp_us >= state_t_us_ &&
                           o.timestamp_us - state_t_us_ <= kOccNetMaxHistoryGap;
    if (!continues) state_ = {};
    torch::NoGradGuard no_grad;
    OccNetOutput out = model_->forward(input(o), state_);
    if (state_.empty() || o.timestamp_us - state_t_us_ >= kOccNetHistoryStep) {
      state_ = out.state;
      state_scene_ = o.scene;
      state_t_us_ = o.timestamp_us;
    }
    last_ = std::make_shared<const OccNetPrediction>(prediction(out));
    last_scene_ = o.scene, last_sample_ = o.sample_token, last_t_us_ = o.timestamp_us;
    return last_;
  }

 private:
  OccNetInput input(const Observation& o) const {
    const OccNetConfig& c = config();
    const SE3 ego_from_frame = egoFromFrame(o);
    std::vector<torch::Tensor> images, projections;
    for (const auto& channel : c.input.channels) {
      const auto cam = std::find_if(o.cameras.begin(), o.cameras.end(), [&](const CameraFrame& f) { return f.channel == channel; });
      if (cam == o.cameras.end()) {
        throw std::invalid_argument("occnet: the observation of sample " + o.sample_token + " (" + o.scene + ") has no " +
                                    channel + " image");
      }
      CameraTensors t = cameraTensors(cam->image, cam->img_from_ego * ego_from_frame.matrix(), c.input.image_size);
      images.push_back(std::move(t.image));
      projections.push_back(std::move(t.img_from_frame));
    }
    const Eigen::Matrix4d world_from_frame = (o.global_from_ego * ego_from_frame).matrix();
    return {torch::stack(images).unsqueeze(0).to(device_), torch::stack(projections).unsqueeze(0).to(device_),
            matrixTensor(world_from_frame).unsqueeze(0).to(device_)};
  }

  OccNetPrediction prediction(const OccNetOutput& out) const {
    const OccNetConfig& c = config();
    OccNetPrediction p;
    const OccupancyVolume like(VoxelGridSpec::preset("openocc_v1"), volumeFrameFromString(c.grid.frame), ClassScheme::OpenOcc);
    p.occupancy = predictedVolume(out, 0, c, like);
    if (out.segmentation.defined()) {
      const auto probs = torch::sigmoid(out.segmentation[0]).to(torch::kCPU, torch::kFloat32).contiguous();
      p.layers = static_cast<int>(probs.size(0));
      p.segmentation.assign(probs.data_ptr<float>(), probs.data_ptr<float>() + probs.numel());
    }
    if (out.detection.defined()) p.detections = decodeDetections(out.detection, 0, c.heads.detection.max_boxes);
    return p;
  }

  std::mutex mutex_;
  torch::Device device_;
  OccNet model_;
  OccNetState state_;
  std::string state_scene_;
  std::int64_t state_t_us_ = 0;
  std::shared_ptr<const OccNetPrediction> last_;
  std::string last_scene_, last_sample_;
  std::int64_t last_t_us_ = 0;
};

// The runner of a checkpoint, shared while some source holds it.
std::shared_ptr<OccNetRunner> sharedRunner(const fs::path& checkpoint) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<OccNetRunner>> runners;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string key = fs::weakly_canonical(checkpoint).string();
  if (auto runner = runners[key].lock()) return runner;
  auto runner = std::make_shared<OccNetRunner>(checkpoint);
  runners[key] = runner;
  return runner;
}

class OccNetSource : public PerceptionSource {
 public:
  explicit OccNetSource(const SourceOptions& o) : threshold_(o.score_threshold) {
    if (o.path.empty()) throw std::invalid_argument("occnet: source_options.path (a train-occ model.pt) is not set");
    if (!fs::exists(o.path)) throw std::invalid_argument("occnet: no such checkpoint: " + o.path + " (occloop train-occ writes one)");
    runner_ = sharedRunner(o.path);
    const OccNetConfig& c = runner_->config();
    if (c.heads.classes != kOpenOccClasses) {
      throw std::runtime_error("occnet: " + o.path + " predicts " + std::to_string(c.heads.classes) +
                               " classes (model.heads.classes); the source needs OpenOcc's " + std::to_string(kOpenOccClasses));
    }
    request_.channels = c.input.channels;
    request_.height = static_cast<int>(c.input.image_size[0]);
    request_.width = static_cast<int>(c.input.image_size[1]);
  }
  std::string name() const override { return "occnet"; }
  // Boxes only from a checkpoint with a detection head, the BEV segmentation only from one with
  // its four layers (as estimate() fills them).
  EstimatedParts estimates() const override {
    const OccNetConfig& c = runner_->config();
    return {.boxes = c.heads.detection.queries > 0, .occupancy = true, .segmentation = c.heads.segmentation_classes >= 4};
  }
  std::optional<CameraRequest> readsCameras() const override { return request_; }

  SceneEstimate estimate(const Observation& o) const override {
    const auto p = runner_->predict(o);
    SceneEstimate s;
    s.map = o.map;
    s.occupancy = p->occupancy;
    s.ego_from_occupancy = runner_->egoFromFrame(o);
    if (p->layers >= 4) {
      const auto cells = p->segmentation.size() / static_cast<std::size_t>(p->layers);
      const float* base = p->segmentation.data();
      s.segmentation = segmentationFromLayers({base, base + cells, base + 2 * cells, base + 3 * cells},
                                              modelSegmentationGrid(runner_->config()), s.ego_from_occupancy, threshold_);
    }
    for (const Detection& d : p->detections) {
      if (d.score < threshold_) break;  // best first
      Box3D box = d.box.transformed(s.ego_from_occupancy);
      box.category = std::string(categoryOfDetectionClass(d.name));
      s.boxes.push_back(std::move(box));
    }
    return s;
  }

 private:
  double threshold_;
  std::shared_ptr<OccNetRunner> runner_;
  CameraRequest request_;
};

}  // namespace

std::unique_ptr<PerceptionSource> makeOccNetSource(const SourceOptions& options) {
  return std::make_unique<OccNetSource>(options);
}

void registerOccNetSource() {
  registerBuiltinPerceptionSources();
  perceptionSourceRegistry().add(kOccNetSourceName, makeOccNetSource);
}

}  // namespace occloop
