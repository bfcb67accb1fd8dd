#include "perception/occnet/occ_trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "perception/occnet/data_parallel.hpp"
#include "perception/occnet/heads.hpp"
#include "perception/metrics/detection_io.hpp"

namespace occloop {
namespace F = torch::nn::functional;

namespace {

constexpr double kFocalGamma = 2.0, kFocalAlpha = 0.25;  // reference.md section 3
constexpr std::size_t kMaxKeptStates = 256;                // data.temporal streams: states kept at most (a few MB each)

// The parameter groups of AdamW: the backbone (at backbone_lr_multiplier) and the rest.
std::vector<torch::optim::OptimizerParamGroup> parameterGroups(OccNet& model, const OccTrainConfig& t) {
  std::vector<torch::Tensor> backbone, rest;
  for (const auto& p : model->named_parameters()) {
    (p.key().rfind("backbone.", 0) == 0 ? backbone : rest).push_back(p.value());
  }
  auto options = [&](double multiplier) {
    auto o = std::make_unique<torch::optim::AdamWOptions>(t.learning_rate * multiplier);
    o->weight_decay(t.weight_decay);
    return o;
  };
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(backbone, options(t.backbone_lr_multiplier));
  groups.emplace_back(rest, options(1.0));
  return groups;
}

// Dotted key -> value of every scalar (and list) in a YAML tree.
void flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, yaml_detail::joinKey(prefix, kv.first.as<std::string>()), out);
  } else if (node.IsSequence()) {
    out[prefix] = emitYaml(node);
  } else {
    out[prefix] = node.IsNull() ? "" : node.as<std::string>();
  }
}

// "model.a: x here, y in the checkpoint; ..." for the keys whose values differ.
std::string configDifference(const OccNetConfig& here, const OccNetConfig& saved) {
  std::map<std::string, std::string> a, b;
  flatten(toYaml(here), "model", a);
  flatten(toYaml(saved), "model", b);
  std::string out;
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    const std::string other = it == b.end() ? "(absent)" : it->second;
    if (other != value) out += (out.empty() ? "" : "; ") + key + ": " + value + " here, " + other + " in the checkpoint";
  }
  return out;
}

}  // namespace

OccLossSums occLossSums(const OccNetOutput& out, const OccTargets& t, int64_t row, const OccNetConfig& c,
                        const OccLossBalance& balance) {
  OccLossSums s;
  const auto labels = t.labels.narrow(0, row, 1);
  s.occupancy = sigmoidFocalLoss(out.occupancy, labels, {kFocalGamma, kFocalAlpha, balance.label_weights}, 1.0);
  if (out.flow.defined()) {
    s.flow = foregroundFlowL1(out.flow, t.flow.narrow(0, row, 1), labels < openocc::kFirstBackground, 1.0);
  }
  if (out.segmentation.defined() && c.heads.segmentation_classes > 0) {
    auto options = F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kSum);
    if (balance.segmentation_pos_weight.defined()) {
      options.pos_weight(balance.segmentation_pos_weight.to(out.segmentation.options()).view({-1, 1, 1}));
    }
    s.segmentation = F::binary_cross_entropy_with_logits(out.segmentation, t.segmentation.narrow(0, row, 1), options);
  }
  if (out.detection.defined() && row < static_cast<int64_t>(t.detection.size())) {
    const DetectionLossSums d = detectionLossSums(out.detection, 0, t.detection[static_cast<std::size_t>(row)]);
    s.detection_classes = d.classification;
    s.detection_boxes = d.regression;
  }
  return s;
}

torch::Tensor occupancyLabelWeights(const std::vector<int64_t>& counts, double max_weight) {
  if (counts.size() < 2) throw std::invalid_argument("occupancyLabelWeights: counts of the classes and free needed");
  const double most = static_cast<double>(*std::max_element(counts.begin(), counts.end() - 1));
  std::vector<float> w;
  for (std::size_t l = 0; l + 1 < counts.size(); ++l) {
    const double ratio = counts[l] > 0 ? std::sqrt(most / static_cast<double>(counts[l])) : max_weight;
    w.push_back(static_cast<float>(std::clamp(ratio, 1.0, max_weight)));
  }
  w.push_back(1.0f);  // free
  return torch::tensor(w);
}

double occLearningRateFactor(const OccTrainConfig& t, int64_t iteration, int64_t total_iterations) {
  const double progress = total_iterations > 0 ? std::min(1.0, static_cast<double>(iteration) / total_iterations) : 0.0;
  const double cosine = t.min_lr_ratio + (1.0 - t.min_lr_ratio) * 0.5 * (1.0 + std::cos(M_PI * progress));
  if (iteration >= t.warmup_iterations) return cosine;
  const double k = (1.0 - static_cast<double>(iteration) / t.warmup_iterations) * (1.0 - t.warmup_ratio);
  return cosine * (1.0 - k);
}

OccTrainer::OccTrainer(const OccExperimentConfig& config, const torch::Device& device, DataParallelGroup* group)
    : config_(config), device_(device), group_(group) {
  torch::manual_seed(config.train.seed);
  model_ = OccNet(config.model);
  if (!config.model.backbone.weights.empty()) loadTorchvisionResNet(*model_->backbone, config.model.backbone.weights);
  model_->to(device_);
  if (group_) group_->broadcast(model_->parameters());  // one start for every process
  optimizer_ = std::make_unique<torch::optim::AdamW>(parameterGroups(model_, config.train));
  learning_rate_ = config.train.learning_rate;
  const auto& pos = config.train.losses.segmentation_pos_weight;
  if (!pos.empty()) balance_.segmentation_pos_weight = torch::tensor(pos, torch::kFloat32);
}

OccBatch OccTrainer::prepare(const OccFrameSet& set, const std::vector<std::size_t>& batch, PartTimes* times) const {
  std::vector<std::size_t> frames;  // this process's share of the batch
  const int rank = group_ ? group_->rank() : 0, world = group_ ? group_->world() : 1;
  for (std::size_t i = static_cast<std::size_t>(rank); i < batch.size(); i += static_cast<std::size_t>(world)) {
    frames.push_back(batch[i]);
  }
  OccBatch out;
  if (frames.empty()) return out;
  {
    const TimedPart timed(times, "data: images");
    const auto& size = config_.model.input.image_size;
    const bool streams = config_.data.temporal == "streams";  // the state is kept, not rebuilt
    for (const std::size_t f : frames) {
      const auto queue = set.queueOf(f, streams ? 1 : config_.data.queue);
      std::vector<OccNetInput> history;
      for (std::size_t q = 0; q + 1 < queue.size(); ++q) history.push_back(set.input({queue[q]}, size));
      out.history.push_back(std::move(history));
      out.inputs.push_back(set.input({queue.back()}, size));
      out.frames.push_back(f);
      out.previous.push_back(set.frames()[f].previous);
      out.has_next.push_back(f + 1 < set.size() && set.frames()[f + 1].previous == static_cast<int>(f));
    }
  }
  const TimedPart timed(times, "data: targets");
  out.targets = set.targets(frames, config_.model, resampleRuleOf(config_.data));
  return out;
}

void OccTrainer::setPartTimes(PartTimes* times) {
  times_ = times;
  model_->setPartTimes(times);
}

namespace {
OccNetInput onDevice(const OccNetInput& in, const torch::Device& device) {
  return {in.images.to(device), in.img_from_frame.to(device), in.world_from_frame.to(device)};
}
}  // namespace

OccNetState OccTrainer::historyState(const OccBatch& batch, std::size_t sample) {
  OccNetState state;
  if (config_.data.temporal == "streams") {
    if (batch.previous.size() != batch.size() || batch.frames.size() != batch.size() || batch.has_next.size() != batch.size()) {
      throw std::invalid_argument("data.temporal streams: a batch needs its frames and their previous frames");
    }
    const int previous = batch.previous[sample];
    const auto it = previous < 0 ? stream_states_.end() : stream_states_.find(static_cast<std::size_t>(previous));
    if (it == stream_states_.end()) {
      stream_misses_ += previous >= 0;
      return state;
    }
    state = std::move(it->second);
    stream_states_.erase(it);
    return state;
  }
  const auto& history = batch.history[sample];
  if (history.empty()) return state;
  const TimedPart timed(times_, "history frames (no gradient)");
  torch::NoGradGuard no_grad;
  const bool training = model_->is_training();
  model_->eval();
  model_->setPartTimes(nullptr);  // counted as a whole
  for (const auto& in : history) state = model_->forward(onDevice(in, device_), state).state.detached();
  model_->setPartTimes(times_);
  model_->train(training);
  return state;
}

int64_t OccTrainer::takeStreamMisses() {
  const int64_t n = stream_misses_;
  stream_misses_ = 0;
  return n;
}

OccLosses OccTrainer::run(const OccBatch& batch, bool backward) {
  const auto& c = config_.model;
  std::vector<double> counts = {0.0, 0.0, 0.0, 0.0};
  const OccTargets& targets = batch.targets;
  if (batch.size() > 0) {
    double boxes = 0.0;
    for (const auto& d : targets.detection) boxes += static_cast<double>(d.size());
    counts = {(targets.labels < c.heads.classes).sum().item<double>(),
              (targets.labels < openocc::kFirstBackground).sum().item<double>(),
              static_cast<double>(targets.segmentation.numel()), boxes};
  }
  // The batch's divisors (see the header): counts over every sample of the batch.
  if (group_) counts = group_->sum(counts);
  const double occupied = std::max(1.0, counts[0]), foreground = std::max(1.0, counts[1]), cells = std::max(1.0, counts[2]),
               boxes = std::max(1.0, counts[3]);
  if (batch.size() == 0) return reduced({});
  const OccTargets on_device{targets.labels.to(device_), targets.flow.to(device_),
                             targets.segmentation.to(device_), targets.detection};
  const auto& w = config_.train.losses;
  OccLosses sum;
  for (std::size_t b = 0; b < batch.size(); ++b) {
    const OccNetState state = historyState(batch, b);
    const auto out = model_->forward(onDevice(batch.inputs[b], device_), state);
    if (config_.data.temporal == "streams" && batch.has_next[b]) {
      if (stream_states_.size() > kMaxKeptStates) stream_states_.clear();  // streams that never came back
      stream_states_[batch.frames[b]] = out.state.detached();
    }
    torch::Tensor loss;
    {
      const TimedPart timed(times_, "losses (+ detection matching)");
      const OccLossSums s = occLossSums(out, on_device, static_cast<int64_t>(b), c, balance_);
      loss = s.occupancy * (w.occupancy / occupied);
      sum.occupancy += s.occupancy.item<double>() / occupied;
      if (s.flow.defined()) {
        loss = loss + s.flow * (w.flow / foreground);
        sum.flow += s.flow.item<double>() / foreground;
      }
      if (s.segmentation.defined()) {
        loss = loss + s.segmentation * (w.segmentation / cells);
        sum.segmentation += s.segmentation.item<double>() / cells;
      }
      if (s.detection_classes.defined()) {
        const auto detection = (s.detection_classes * w.detection_classes + s.detection_boxes * w.detection_boxes) / boxes;
        loss = loss + detection;
        sum.detection += detection.item<double>();
      }
      sum.total += loss.item<double>();
    }
    if (backward) {
      const TimedPart timed(times_, "backward");
      loss.backward();
    }
  }
  return reduced(sum);
}

OccLosses OccTrainer::reduced(const OccLosses& local) {
  if (!group_) return local;
  const auto s = group_->sum({local.occupancy, local.flow, local.segmentation, local.detection, local.total});
  return {s[0], s[1], s[2], s[3], s[4]};
}

OccLosses OccTrainer::step(const OccBatch& batch, int64_t total_iterations) {
  model_->train();
  const double factor = occLearningRateFactor(config_.train, iteration_, total_iterations);
  learning_rate_ = config_.train.learning_rate * factor;
  auto& groups = optimizer_->param_groups();
  const double multipliers[2] = {config_.train.backbone_lr_multiplier, 1.0};
  for (std::size_t g = 0; g < groups.size(); ++g) {
    static_cast<torch::optim::AdamWOptions&>(groups[g].options()).lr(learning_rate_ * multipliers[g]);
  }
  optimizer_->zero_grad();
  const OccLosses losses = run(batch, true);
  const TimedPart timed(times_, "gradients: all-reduce, clip, AdamW");
  if (group_) group_->sumGradients(model_->parameters());
  torch::nn::utils::clip_grad_norm_(model_->parameters(), config_.train.grad_clip);
  optimizer_->step();
  ++iteration_;
  return losses;
}

OccLosses OccTrainer::evaluateLosses(const OccBatch& batch) {
  model_->eval();
  torch::NoGradGuard no_grad;
  return run(batch, false);
}

void OccTrainer::saveResume(const std::filesystem::path& file, const OccResumePoint& point) const {
  torch::serialize::OutputArchive archive, weights, optimizer;
  model_->save(weights);
  optimizer_->save(optimizer);
  archive.write("model", weights);
  archive.write("optimizer", optimizer);
  archive.write("epoch", torch::tensor(point.epochs_done));
  archive.write("iteration", torch::tensor(iteration_));
  archive.write("steps_into_epoch", torch::tensor(point.steps_into_epoch));
  const auto& l = point.sums;
  archive.write("epoch_loss_sums",
                torch::tensor(std::vector<double>{l.occupancy, l.flow, l.segmentation, l.detection, l.total}, torch::kFloat64));
  archive.write("model_config", c10::IValue(emitYaml(toYaml(config_.model))));
  const auto partial = file.string() + ".partial";
  archive.save_to(partial);
  std::filesystem::rename(partial, file);  // a run stopped while saving keeps the previous one
}

OccResumePoint OccTrainer::loadResume(const std::filesystem::path& file) {
  try {
    torch::serialize::InputArchive archive, weights, optimizer;
    archive.load_from(file.string(), device_);  // onto this process's device, wherever it was saved
    c10::IValue saved;
    archive.read("model_config", saved);
    const auto saved_config = loadYamlString<OccNetConfig>(saved.toStringRef(), file.string() + ":model_config");
    const std::string diff = configDifference(config_.model, saved_config);
    if (!diff.empty()) throw std::runtime_error("written for another model config: " + diff);
    archive.read("model", weights);
    model_->load(weights);
    archive.read("optimizer", optimizer);
    optimizer_->load(optimizer);
    torch::Tensor epoch, iteration, steps, sums;
    archive.read("epoch", epoch);
    archive.read("iteration", iteration);
    iteration_ = iteration.item<int64_t>();
    OccResumePoint point;
    point.epochs_done = epoch.item<int64_t>();
    if (archive.try_read("steps_into_epoch", steps) && archive.try_read("epoch_loss_sums", sums)) {
      point.steps_into_epoch = steps.item<int64_t>();
      const auto l = sums.to(torch::kCPU, torch::kFloat64).contiguous();
      const double* v = l.data_ptr<double>();
      point.sums = {v[0], v[1], v[2], v[3], v[4]};
    }
    return point;
  } catch (const c10::Error& e) {
    throw std::runtime_error("resume " + file.string() + ": " + e.what_without_backtrace());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("resume " + file.string() + ": " + e.what());
  }
}

OccupancyVolume predictedVolume(const OccNetOutput& out, int64_t row, const OccNetConfig& model,
                                const OccupancyVolume& like) {
  return predictedVolume(out, row, model, like, model.heads.free_score);
}

OccupancyVolume predictedVolume(const OccNetOutput& out, int64_t row, const OccNetConfig& model,
                                const OccupancyVolume& like, double free_score) {
  const auto labels =
      occupancyLabels(out.occupancy.narrow(0, row, 1), free_score).to(torch::kCPU, torch::kUInt8).contiguous();
  OccupancyVolume v(modelVoxelGrid(model), like.frame(), like.scheme());
  if (static_cast<std::size_t>(labels.numel()) != v.labels().size()) {
    throw std::invalid_argument("predictedVolume: the prediction is not on model.grid");
  }
  std::memcpy(v.labels().data(), labels.data_ptr<std::uint8_t>(), v.labels().size());
  if (out.flow.defined()) {  // (1, 2, Z, H, W) -> per voxel (vx, vy)
    const auto flow = out.flow.narrow(0, row, 1)[0].permute({1, 2, 3, 0}).to(torch::kCPU, torch::kFloat32).contiguous();
    std::memcpy(static_cast<void*>(v.enableFlow().data()), flow.data_ptr<float>(), v.labels().size() * 2 * sizeof(float));
  }
  return v.spec().sameGrid(like.spec(), 1e-6) ? v : v.resampled(like.spec(), like.frame(), SE3());
}

void BevSegmentationCounts::add(const torch::Tensor& predicted, const torch::Tensor& target) {
  const auto p = predicted.to(torch::kCPU, torch::kFloat32).contiguous(), t = target.to(torch::kCPU, torch::kFloat32).contiguous();
  for (int64_t l = 0; l < p.size(0); ++l) {
    const float *pp = p[l].data_ptr<float>(), *tp = t[l].data_ptr<float>();
    const auto n = static_cast<std::size_t>(p[l].numel());
    BevSegmentationConfusion::add(static_cast<int>(l), std::vector<float>(pp, pp + n), std::vector<float>(tp, tp + n));
  }
}

std::vector<DetectionBox> predictedDetections(const OccNetOutput& out, int64_t row, const OccNetConfig& model,
                                              const std::string& sample_token, const SE3& target_from_frame) {
  std::vector<DetectionBox> boxes;
  if (!out.detection.defined()) return boxes;
  for (const Detection& d : decodeDetections(out.detection, row, model.heads.detection.max_boxes)) {
    const Box3D box = d.box.transformed(target_from_frame);
    DetectionBox b = detectionBoxOf(box, d.name, d.score, sample_token);
    b.attribute = std::string(detectionAttribute(d.name, box.velocity.head<2>().norm()));
    boxes.push_back(std::move(b));
  }
  return boxes;
}

namespace {

// One validation frame's GT and predicted boxes, in the model's frame (see OccValidation).
void addDetectionFrame(OccValidation& v, const OccNetOutput& out, const OccFrameSet& set, std::size_t i,
                       const OccNetConfig& model) {
  const std::string& token = set.frames()[i].sample_token;
  auto& gt = v.detection_gt[token];
  for (const Box3D& box : set.boxes(i)) {
    const auto c = detectionClassOfCategory(box.category);
    if (c && (box.size.array() > 0.0).all()) gt.push_back(detectionBoxOf(box, *c, -1.0, token));  // as detectionTargets
  }
  auto& pred = v.detection_pred[token];
  pred = predictedDetections(out, 0, model, token);
  for (auto* list : {&gt, &pred}) {
    for (auto& b : *list) b.ego_dist = b.translation.head<2>().norm(), b.attribute.clear();
  }
}

}  // namespace

OccValidation validateOccNet(OccNet& model, const OccFrameSet& set, const OccExperimentConfig& config,
                             const torch::Device& device, const OccProgress& progress) {
  model->eval();
  torch::NoGradGuard no_grad;
  OccValidation v(ClassScheme::OpenOcc);
  v.free_scores = config.train.calibrate_free_score.candidates;
  v.by_free_score.assign(v.free_scores.size(), OccupancyConfusion(ClassScheme::OpenOcc));
  const auto start = std::chrono::steady_clock::now();
  OccNetState state;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const OccFrame& f = set.frames()[i];
    if (f.previous < 0) state = {};  // a new scene
    auto in = set.input({i}, config.model.input.image_size);
    auto out = model->forward({in.images.to(device), in.img_from_frame.to(device), in.world_from_frame.to(device)}, state);
    state = out.state;
    const OccupancyVolume gt = set.volume(i);
    const OccupancyVolume pred = predictedVolume(out, 0, config.model, gt);
    v.masked.add(pred, gt, true);
    v.all.add(pred, gt, false);
    for (std::size_t c = 0; c < v.free_scores.size(); ++c) {
      v.by_free_score[c].add(predictedVolume(out, 0, config.model, gt, v.free_scores[c]), gt, false);
    }
    v.per_scene.try_emplace(f.scene, ClassScheme::OpenOcc).first->second.add(pred, gt, true);
    if (out.segmentation.defined()) v.segmentation.add(torch::sigmoid(out.segmentation[0]), set.segmentationTarget(i, config.model));
    if (out.detection.defined()) addDetectionFrame(v, out, set, i, config.model);
    ++v.frames;
    if (progress) progress(i + 1, set.size());
  }
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!v.detection_gt.sampleTokens().empty()) {  // a detection head
    const DetectionEvalConfig eval;
    filterEvalBoxes(v.detection_gt, eval, {});
    filterEvalBoxes(v.detection_pred, eval, {});
    v.detection = evaluateDetections(v.detection_gt, v.detection_pred, eval);
  }
  return v;
}

double calibratedFreeScore(const OccValidation& v, const std::string& objective) {
  if (v.free_scores.empty()) throw std::invalid_argument("calibratedFreeScore: no candidate free scores");
  auto score = [&](const OccupancyConfusion& c) {
    if (objective == "miou") return c.meanIoU("openocc");
    if (objective == "iou_geo") return c.geometricIoU();
    if (objective == "sum") return c.meanIoU("openocc") + c.geometricIoU();
    throw std::invalid_argument("calibratedFreeScore: unknown objective " + objective);
  };
  std::size_t best = 0;
  for (std::size_t c = 1; c < v.free_scores.size(); ++c) {
    if (score(v.by_free_score[c]) > score(v.by_free_score[best])) best = c;
  }
  return v.free_scores[best];
}

void saveOccNetCheckpoint(OccNet& model, const std::filesystem::path& file, const OccNetConfig* config) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  const auto partial = file.string() + ".partial";
  torch::save(model, partial);
  writeFileAtomically(file.string() + ".yaml", emitYaml(toYaml(config ? *config : model->config())) + "\n");
  std::filesystem::rename(partial, file);
}

OccNet loadOccNetCheckpoint(const std::filesystem::path& file, const OccNetConfig* expected) {
  if (!std::filesystem::exists(file)) throw std::runtime_error("OccNet checkpoint not found: " + file.string());
  const auto yaml = file.string() + ".yaml";
  if (!std::filesystem::exists(yaml)) {
    throw std::runtime_error("OccNet checkpoint " + file.string() + ": its model config " + yaml + " is missing");
  }
  const auto config = loadYamlFile<OccNetConfig>(yaml);
  if (expected) {
    const std::string diff = configDifference(*expected, config);
    if (!diff.empty()) throw std::runtime_error("OccNet checkpoint " + file.string() + " has another model config: " + diff);
  }
  OccNet model(config);
  requireRegularFileIfPresent(file);
  try {
    torch::load(model, file.string(), torch::kCPU);  // the caller moves it to its device
  } catch (const c10::Error& e) {
    throw std::runtime_error("OccNet checkpoint " + file.string() + ": cannot load: " + e.what_without_backtrace());
  }
  model->eval();
  return model;
}

OccInitReport initializeFromCheckpoint(OccNet& model, const std::filesystem::path& file,
                                       const std::vector<std::string>& prefixes) {
  OccNet source = loadOccNetCheckpoint(file);
  std::map<std::string, torch::Tensor> from;
  for (const auto& item : source->named_parameters()) from.emplace(item.key(), item.value());
  for (const auto& item : source->named_buffers()) from.emplace(item.key(), item.value());
  OccInitReport report;
  torch::NoGradGuard no_grad;
  auto copy = [&](const std::string& name, torch::Tensor& to) {
    const bool taken = prefixes.empty() || std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) {
                         return name.rfind(p, 0) == 0;
                       });
    if (!taken) return;
    ++report.tensors;
    const auto it = from.find(name);
    if (it == from.end()) {
      report.fresh.push_back(name);
    } else if (it->second.sizes() != to.sizes()) {
      report.reshaped.push_back(name);
    } else {
      to.copy_(it->second);
      ++report.copied;
    }
  };
  for (auto& item : model->named_parameters()) copy(item.key(), item.value());
  for (auto& item : model->named_buffers()) copy(item.key(), item.value());
  if (report.copied == 0) throw std::runtime_error("train.init_from " + file.string() + ": no tensor of it fits this model");
  return report;
}

}  // namespace occloop
