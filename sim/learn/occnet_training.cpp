#include "sim/learn/occnet_training.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "core/config/yaml_config.hpp"
#include "core/formats/bev_segmentation_io.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/log/log.hpp"
#include "core/viz/charts.hpp"
#include "sim/openloop/log_samples.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

struct EpochRecord {
  int64_t epoch = 0;
  OccLosses train;
  double learning_rate = 0.0, seconds = 0.0;
  bool validated = false;
  double miou = 0.0, iou_geo = 0.0, foreground_miou = 0.0, miou_all = 0.0, iou_geo_all = 0.0;
  std::vector<double> segmentation_iou;  // per layer of bevSegmentationLayers()
  // With a detection head: validation mAP and the TP errors but attributes (OccValidation).
  std::optional<double> detection_map;
  std::array<double, 4> detection_errors{};
  // train.calibrate_free_score: the chosen free score and each candidate's all-voxel figures.
  std::optional<double> free_score;
  std::vector<FreeScoreRow> free_score_sweep;
};

nlohmann::json toJson(const std::vector<FreeScoreRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    j.push_back({{"free_score", r.free_score}, {"miou", r.miou}, {"iou_geo", r.iou_geo},
                 {"foreground_miou", r.foreground_miou}, {"relative_density", r.relative_density}});
  }
  return j;
}

std::vector<FreeScoreRow> freeScoreRowsFromJson(const nlohmann::json& j) {
  std::vector<FreeScoreRow> rows;
  for (const auto& r : j) {
    rows.push_back({r.at("free_score"), r.at("miou"), r.at("iou_geo"), r.at("foreground_miou"), r.at("relative_density")});
  }
  return rows;
}

// The losses' keys of epochs.jsonl and steps.jsonl (loss_detection 0 where a file lacks it).
void addLosses(nlohmann::json& j, const OccLosses& l) {
  j["loss"] = l.total, j["loss_occupancy"] = l.occupancy, j["loss_flow"] = l.flow;
  j["loss_segmentation"] = l.segmentation, j["loss_detection"] = l.detection;
}

OccLosses lossesFromJson(const nlohmann::json& j) {
  return {j.at("loss_occupancy"), j.at("loss_flow"), j.at("loss_segmentation"), j.value("loss_detection", 0.0), j.at("loss")};
}

nlohmann::json toJson(const EpochRecord& r) {
  nlohmann::json j = {{"epoch", r.epoch}, {"learning_rate", r.learning_rate}, {"seconds", r.seconds}};
  addLosses(j, r.train);
  if (r.validated) {
    j["val"] = {{"miou", r.miou}, {"iou_geo", r.iou_geo}, {"foreground_miou", r.foreground_miou},
                {"miou_all_voxels", r.miou_all}, {"iou_geo_all_voxels", r.iou_geo_all}};
    nlohmann::json seg = nlohmann::json::object();
    for (std::size_t l = 0; l < r.segmentation_iou.size(); ++l) {
      const double v = r.segmentation_iou[l];
      seg[bevSegmentationLayers()[l]] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
    }
    j["val"]["segmentation_iou"] = seg;
    if (r.detection_map) {
      j["val"]["detection_map"] = *r.detection_map;
      for (int e = 0; e < 4; ++e) j["val"][kTpMetricNames[static_cast<std::size_t>(e)]] = r.detection_errors[static_cast<std::size_t>(e)];
    }
    if (r.free_score) {
      j["val"]["free_score"] = *r.free_score;
      j["val"]["free_score_sweep"] = toJson(r.free_score_sweep);
    }
  }
  return j;
}

EpochRecord fromJson(const nlohmann::json& j) {
  EpochRecord r;
  r.epoch = j.at("epoch");
  r.train = lossesFromJson(j);
  r.learning_rate = j.at("learning_rate");
  r.seconds = j.at("seconds");
  if (j.contains("val")) {
    const auto& v = j["val"];
    r.validated = true;
    r.miou = v.at("miou");
    r.iou_geo = v.at("iou_geo");
    r.foreground_miou = v.at("foreground_miou");
    r.miou_all = v.at("miou_all_voxels");
    r.iou_geo_all = v.at("iou_geo_all_voxels");
    if (v.contains("segmentation_iou")) {
      for (const auto& layer : bevSegmentationLayers()) {
        if (!v["segmentation_iou"].contains(layer)) break;
        const auto& x = v["segmentation_iou"][layer];
        r.segmentation_iou.push_back(x.is_null() ? std::numeric_limits<double>::quiet_NaN() : x.get<double>());
      }
    }
    if (v.contains("detection_map")) {
      r.detection_map = v["detection_map"].get<double>();
      for (int e = 0; e < 4; ++e) r.detection_errors[static_cast<std::size_t>(e)] = v.at(kTpMetricNames[static_cast<std::size_t>(e)]).get<double>();
    }
    if (v.contains("free_score")) {
      r.free_score = v["free_score"].get<double>();
      r.free_score_sweep = freeScoreRowsFromJson(v.at("free_score_sweep"));
    }
  }
  return r;
}

// The epochs a previous run recorded (resume); throws naming the file for a line it cannot read.
std::vector<EpochRecord> readEpochs(const fs::path& file) {
  std::vector<EpochRecord> out;
  requireRegularFileIfPresent(file);
  std::ifstream in(file);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    try {
      out.push_back(fromJson(nlohmann::json::parse(line)));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": " + e.what());
    }
  }
  return out;
}

// The training loss over windows of train.loss_log_steps iterations (steps.jsonl, a line per
// window, its mean), so that the curves show a run of one or two long epochs descending. A window
// that spans a resume point averages the steps after it; a resumed run drops the lines past its
// resume point.

struct StepRecord {
  int64_t iteration = 0;
  double epoch = 0.0;  // iteration / steps per epoch
  OccLosses loss;
  double learning_rate = 0.0;
};

class LossLog {
 public:
  LossLog(fs::path file, int64_t window, bool writer) : file_(std::move(file)), window_(window), writer_(writer) {}

  // Reads the lines up to `iteration` (where the run resumes; 0: a fresh run, none) and keeps only them.
  void keepUpTo(int64_t iteration) {
    if (!writer_) return;
    requireRegularFileIfPresent(file_);
    std::ifstream in(file_);
    std::string kept;
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.empty()) continue;
      try {
        const auto j = nlohmann::json::parse(line);
        if (j.at("iteration").get<int64_t>() > iteration) break;
        records_.push_back({j.at("iteration"), j.at("epoch"), lossesFromJson(j), j.at("learning_rate")});
        kept += line + "\n";
      } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(file_.string() + ":" + std::to_string(line_no) + ": " + e.what());
      }
    }
    writeFileAtomically(file_, kept);
  }

  // After each step: its losses; at a window's last iteration, the window's mean written.
  void add(int64_t iteration, double epoch, const OccLosses& l, double learning_rate) {
    sum_ += l;
    ++n_;
    if (iteration % window_ != 0) return;
    records_.push_back({iteration, epoch, sum_.dividedBy(static_cast<double>(n_)), learning_rate});
    sum_ = {};
    n_ = 0;
    if (!writer_) return;
    const auto& r = records_.back();
    nlohmann::json j = {{"iteration", r.iteration}, {"epoch", r.epoch}, {"learning_rate", r.learning_rate}};
    addLosses(j, r.loss);
    std::ofstream(file_, std::ios::app) << j.dump() << "\n";
  }

  const std::vector<StepRecord>& records() const { return records_; }

 private:
  fs::path file_;
  int64_t window_;
  bool writer_;
  std::vector<StepRecord> records_;
  OccLosses sum_;
  int64_t n_ = 0;
};

// The training loss (per steps.jsonl window where the run logged any, else per epoch) and the
// validation metrics (x 100) per validated epoch.
void writeCurves(const std::vector<EpochRecord>& epochs, const std::vector<StepRecord>& steps, const fs::path& file) {
  LineSeries loss{"training loss", {40, 90, 200}, {}, {}, {}}, occ{"occupancy (focal)", {220, 120, 50}, {}, {}, {}},
      det{"detection", {120, 120, 120}, {}, {}, {}};
  LineSeries miou{"mIoU", {40, 150, 80}, {}, {}, {}}, geo{"IoU_geo", {150, 60, 160}, {}, {}, {}},
      fg{"foreground mIoU", {200, 60, 60}, {}, {}, {}};
  const auto addLoss = [&](double x, const OccLosses& l) {
    loss.x.push_back(x), loss.y.push_back(l.total);
    occ.x.push_back(x), occ.y.push_back(l.occupancy);
    if (l.detection > 0) det.x.push_back(x), det.y.push_back(l.detection);
  };
  for (const auto& s : steps) addLoss(s.epoch, s.loss);
  for (const auto& e : epochs) {
    if (steps.empty()) addLoss(static_cast<double>(e.epoch), e.train);
    if (!e.validated) continue;
    miou.x.push_back(e.epoch), miou.y.push_back(100 * e.miou);
    geo.x.push_back(e.epoch), geo.y.push_back(100 * e.iou_geo);
    fg.x.push_back(e.epoch), fg.y.push_back(100 * e.foreground_miou);
  }
  std::vector<LineSeries> losses = {loss, occ};
  if (!det.x.empty()) losses.push_back(det);
  const ImageRGB top = lineChart(steps.empty() ? "train-occ: training loss per epoch"
                                               : "train-occ: training loss (steps.jsonl: a window's mean)",
                                 "epoch", "loss", losses);
  const ImageRGB bottom = lineChart("validation (camera mask)", "epoch", "%", {miou, geo, fg});
  ImageRGB both(top.width, top.height + bottom.height);
  std::copy(top.pixels.begin(), top.pixels.end(), both.pixels.begin());
  std::copy(bottom.pixels.begin(), bottom.pixels.end(), both.pixels.begin() + static_cast<std::ptrdiff_t>(top.pixels.size()));
  writePng(file, both);
}

OccFrameSet frameSet(const nuscenes::Dataset& ds, const fs::path& dataroot, const OccExperimentConfig& cfg,
                     const std::string& config_file, bool train) {
  const std::string& split = train ? cfg.data.train_split : cfg.data.val_split;
  const std::string key = train ? "data.train_split" : "data.val_split";
  std::vector<std::string> scenes;
  try {
    scenes = splitSceneNames(ds, dataroot, split);
  } catch (const ConfigError& e) {
    throw ConfigError(config_file + ": key '" + key + "': " + e.what());
  }
  const fs::path index = dataroot / (train ? cfg.data.train_occupancy_index : cfg.data.val_occupancy_index);
  if (!fs::exists(index)) {
    throw ConfigError(fmt::format("{}: key 'data.{}_occupancy_index': {} does not exist (train-occ reads OpenOcc v1 "
                                  "occupancy: the synthetic set writes it, annotate-occ makes it from LiDAR sweeps and boxes, "
                                  "convert-occ converts other layouts)",
                                  config_file, train ? "train" : "val", index.string()));
  }
  try {
    return OccFrameSet::build(ds, index, scenes, cfg.model.input.channels,
                              train ? cfg.data.max_train_frames : cfg.data.max_val_frames,
                              volumeFrameFromString(cfg.model.grid.frame));
  } catch (const std::invalid_argument& e) {  // the index in another frame than the model's
    throw ConfigError(config_file + ": " + e.what());
  }
}

// The candidates as text: one line each, the chosen one marked.
std::string freeScoreTable(const std::vector<FreeScoreRow>& rows, double chosen, const std::string& objective) {
  std::string text = fmt::format("  free score calibration (all voxels; best {}): free score | mIoU | IoU_geo | foreground mIoU | "
                                 "relative density\n", objective);
  for (const auto& r : rows) {
    text += fmt::format("    {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.2f}{}\n", r.free_score, 100 * r.miou, 100 * r.iou_geo,
                        100 * r.foreground_miou, r.relative_density, r.free_score == chosen ? "  <- chosen" : "");
  }
  return text;
}

EpochRecord validate(OccTrainer& trainer, const OccFrameSet& val, const OccExperimentConfig& cfg,
                     const torch::Device& device, EpochRecord r) {
  Progress progress("validation", static_cast<int64_t>(val.size()));
  const OccValidation v = validateOccNet(trainer.model(), val, cfg, device,
                                         [&](std::size_t done, std::size_t) { progress.set(static_cast<int64_t>(done)); });
  progress.finish();
  r.validated = true;
  r.miou = v.masked.meanIoU("openocc");
  r.iou_geo = v.masked.geometricIoU();
  r.foreground_miou = v.masked.foregroundMeanIoU("openocc");
  r.miou_all = v.all.meanIoU("openocc");
  r.iou_geo_all = v.all.geometricIoU();
  r.segmentation_iou = v.segmentation.iou();
  std::string seg;
  for (std::size_t l = 0; l < r.segmentation_iou.size(); ++l) {
    seg += fmt::format("{}{} {:.2f}", l ? ", " : "; BEV segmentation IoU: ", bevSegmentationLayers()[l], 100 * r.segmentation_iou[l]);
  }
  if (v.detection) {
    r.detection_map = v.detection->mean_ap;
    for (std::size_t e = 0; e < 4; ++e) r.detection_errors[e] = v.detection->tp_errors[e];
    seg += fmt::format("; detection mAP {:.2f} (mATE {:.3f}, mASE {:.3f}, mAOE {:.3f}, mAVE {:.3f})", 100 * *r.detection_map,
                       r.detection_errors[0], r.detection_errors[1], r.detection_errors[2], r.detection_errors[3]);
  }
  std::cout << fmt::format("  val ({} frames, {:.1f} frames/s): mIoU {:.2f}, IoU_geo {:.2f}, foreground mIoU {:.2f} "
                           "(camera mask); all voxels: mIoU {:.2f}, IoU_geo {:.2f}{}\n",
                           v.frames, v.frames / std::max(1e-9, v.seconds), 100 * r.miou, 100 * r.iou_geo,
                           100 * r.foreground_miou, 100 * r.miou_all, 100 * r.iou_geo_all, seg);
  if (!v.free_scores.empty()) {
    r.free_score = calibratedFreeScore(v, cfg.train.calibrate_free_score.objective);
    r.free_score_sweep = freeScoreSweep(v);
    std::cout << freeScoreTable(r.free_score_sweep, *r.free_score, cfg.train.calibrate_free_score.objective);
  }
  return r;
}

}  // namespace

std::vector<std::size_t> occEpochOrder(const std::vector<OccFrame>& frames, const OccExperimentConfig& cfg, int64_t epoch) {
  std::mt19937_64 rng(cfg.train.seed * 1000003ULL + static_cast<std::uint64_t>(epoch));
  std::vector<std::size_t> order;
  if (cfg.data.temporal != "streams") {
    for (std::size_t i = 0; i < frames.size(); ++i) order.push_back(i);
    std::shuffle(order.begin(), order.end(), rng);
    return order;
  }
  std::vector<std::vector<std::size_t>> scenes;  // frames in time order
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].previous < 0 || scenes.empty()) scenes.emplace_back();
    scenes.back().push_back(i);
  }
  std::shuffle(scenes.begin(), scenes.end(), rng);
  std::size_t next_scene = 0;
  struct Stream {
    std::size_t scene, frame;
  };
  std::vector<Stream> streams;
  while (static_cast<int64_t>(streams.size()) < cfg.data.streams && next_scene < scenes.size()) streams.push_back({next_scene++, 0});
  while (!streams.empty()) {
    for (std::size_t s = 0; s < streams.size();) {
      Stream& st = streams[s];
      order.push_back(scenes[st.scene][st.frame++]);
      if (st.frame < scenes[st.scene].size()) {
        ++s;
      } else if (next_scene < scenes.size()) {
        st = {next_scene++, 0};
        ++s;
      } else {
        streams.erase(streams.begin() + static_cast<std::ptrdiff_t>(s));
      }
    }
  }
  return order;
}

namespace {

struct EpochContext {
  int64_t epoch = 0, total_iterations = 0;
  bool writer = false;
  std::function<void(const OccResumePoint&)> save_point;  // a mid-epoch resume point
  int64_t* steps_left = nullptr;                          // --stop-after-steps: this run's steps left (-1: no limit)
  LossLog* log = nullptr;
};

struct EpochResult {
  OccLosses mean;
  bool stopped = false;  // --stop-after-steps ran out within the epoch (a resume point is written)
};

// One epoch over the training frames in occEpochOrder, from `start` (steps already done, with
// their loss sums); the next batch is read from disk while a step runs.
EpochResult trainEpoch(OccTrainer& trainer, const OccFrameSet& train, const OccExperimentConfig& cfg,
                       const EpochContext& ctx, const OccResumePoint& start) {
  const std::vector<std::size_t> order = occEpochOrder(train.frames(), cfg, ctx.epoch);
  const auto batch = static_cast<std::size_t>(cfg.train.batch_size);
  const std::size_t steps = (order.size() + batch - 1) / batch;
  auto framesOf = [&](std::size_t step) {
    return std::vector<std::size_t>(order.begin() + static_cast<std::ptrdiff_t>(step * batch),
                                    order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), (step + 1) * batch)));
  };
  auto read = [&](std::size_t step) {
    return std::async(std::launch::async, [&trainer, &train, frames = framesOf(step)] { return trainer.prepare(train, frames); });
  };
  Progress progress(fmt::format("epoch {}/{}", ctx.epoch + 1, cfg.train.epochs), ctx.writer ? static_cast<int64_t>(order.size()) : 0);
  OccResumePoint point = start;
  point.epochs_done = ctx.epoch;
  progress.resumeAt(std::min<int64_t>(static_cast<int64_t>(order.size()), point.steps_into_epoch * cfg.train.batch_size));
  auto next = static_cast<std::size_t>(point.steps_into_epoch) < steps ? read(static_cast<std::size_t>(point.steps_into_epoch))
                                                                         : std::future<OccBatch>();
  for (auto step = static_cast<std::size_t>(point.steps_into_epoch); step < steps; ++step) {
    if (*ctx.steps_left == 0) {
      next.wait();  // the read in flight
      ctx.save_point(point);
      return {{}, true};
    }
    if (*ctx.steps_left > 0) --*ctx.steps_left;
    const OccBatch b = next.get();
    if (step + 1 < steps) next = read(step + 1);
    const OccLosses l = trainer.step(b, ctx.total_iterations);
    point.sums += l;
    ++point.steps_into_epoch;
    ctx.log->add(trainer.iteration(), static_cast<double>(trainer.iteration()) / static_cast<double>(steps), l,
                 trainer.learningRate());
    progress.advance(static_cast<int64_t>(b.size()));
    if (cfg.train.resume_every > 0 && point.steps_into_epoch % cfg.train.resume_every == 0 && step + 1 < steps) ctx.save_point(point);
  }
  progress.finish();
  const int64_t misses = trainer.takeStreamMisses();
  if (ctx.writer && misses > 0) {
    std::cout << fmt::format("  data.temporal streams: {} samples started without their scene's state (a resume, or "
                             "another process trained the previous frame)\n", misses);
  }
  return {point.sums.dividedBy(static_cast<double>(std::max<int64_t>(1, point.steps_into_epoch))), false};
}

// Where the run stands (resume.pt unless --restart) and the epochs it recorded.
OccResumePoint resumeOrStart(OccTrainer& trainer, const fs::path& out, bool restart, bool writer,
                             std::vector<EpochRecord>& epochs) {
  const fs::path resume = out / "resume.pt", epochs_file = out / "epochs.jsonl";
  if (restart || !fs::exists(resume)) {
    if (writer) fs::remove(epochs_file);
    return {};
  }
  const OccResumePoint point = trainer.loadResume(resume);
  epochs = readEpochs(epochs_file);
  epochs.resize(std::min<std::size_t>(epochs.size(), static_cast<std::size_t>(point.epochs_done)));
  if (writer) {
    std::cout << fmt::format("train-occ: resuming after epoch {}{} (iteration {})\n", point.epochs_done,
                             point.steps_into_epoch > 0 ? fmt::format(" and {} steps of the next", point.steps_into_epoch) : "",
                             trainer.iteration());
  }
  return point;
}

void writeEpochOutputs(OccTrainer& trainer, const std::vector<EpochRecord>& epochs, const LossLog& log, const fs::path& out) {
  std::string lines;
  for (const auto& e : epochs) lines += toJson(e).dump() + "\n";
  writeFileAtomically(out / "epochs.jsonl", lines);
  OccNetConfig saved = trainer.model()->config();
  if (epochs.back().free_score) saved.heads.free_score = *epochs.back().free_score;
  saveOccNetCheckpoint(trainer.model(), out / "model.pt", &saved);
  trainer.saveResume(out / "resume.pt", {epochs.back().epoch, 0, {}});
  writeCurves(epochs, log.records(), out / "curves.png");
}

// train.init_from on a fresh run: the checkpoint's tensors that fit, and what they do not cover.
void initialize(OccTrainer& trainer, const OccTrainConfig& train, bool writer) {
  const fs::path checkpoint = train.init_from;
  const OccInitReport r = initializeFromCheckpoint(trainer.model(), checkpoint, train.init_from_prefixes);
  if (!writer) return;
  auto names = [](const std::vector<std::string>& list) {
    std::string text;
    for (const auto& n : list) text += (text.empty() ? "" : ", ") + n;
    return text;
  };
  std::cout << fmt::format("train-occ: started from {}: {} of {} tensors{}{}{}\n", checkpoint.string(), r.copied, r.tensors,
                           train.init_from_prefixes.empty() ? "" : " (those under init_from_prefixes)",
                           r.fresh.empty() ? "" : "; new: " + names(r.fresh),
                           r.reshaped.empty() ? "" : "; of another shape, new: " + names(r.reshaped));
}

// train.losses.occupancy_class_balance: the label counts of up to kBalanceFrames training frames,
// evenly spaced, on the model's grid, and the weights they give (printed).
void setClassBalance(OccTrainer& trainer, const OccFrameSet& train, const OccExperimentConfig& cfg, bool writer) {
  constexpr std::size_t kBalanceFrames = 300;
  const auto& l = cfg.train.losses;
  if (l.occupancy_class_balance == "none") return;
  std::vector<int64_t> counts(static_cast<std::size_t>(cfg.model.heads.classes) + 1, 0);
  const std::size_t stride = std::max<std::size_t>(1, train.size() / kBalanceFrames);
  for (std::size_t i = 0; i < train.size(); i += stride) {
    const auto labels = train.targets({i}, cfg.model, resampleRuleOf(cfg.data)).labels.flatten();
    const auto bins = torch::bincount(labels, {}, static_cast<int64_t>(counts.size()));
    for (std::size_t c = 0; c < counts.size(); ++c) counts[c] += bins[static_cast<int64_t>(c)].item<int64_t>();
  }
  const auto weights = occupancyLabelWeights(counts, l.occupancy_class_weight_max);
  trainer.setOccupancyLabelWeights(weights);
  if (!writer) return;
  std::string text;
  for (int64_t c = 0; c + 1 < weights.numel(); ++c) {
    text += fmt::format("{}{} {:.2f}", c ? ", " : "", openocc::kNames[static_cast<std::size_t>(c)], weights[c].item<double>());
  }
  std::cout << fmt::format("train-occ: occupancy class weights ({} frames): {}\n", (train.size() + stride - 1) / stride, text);
}

}  // namespace

void trainOccNet(const OccTrainingRun& run, const OccExperimentConfig& cfg, const nuscenes::Dataset& ds,
                 const fs::path& dataroot, const torch::Device& device, DataParallelGroup* group) {
  const bool writer = !group || group->rank() == 0;
  const fs::path out = run.out;
  const OccFrameSet train = frameSet(ds, dataroot, cfg, run.config_file, true);
  const OccFrameSet val = frameSet(ds, dataroot, cfg, run.config_file, false);
  const int64_t steps_per_epoch = (static_cast<int64_t>(train.size()) + cfg.train.batch_size - 1) / cfg.train.batch_size;
  OccTrainer trainer(cfg, device, group);
  if (writer) {
    std::cout << fmt::format("train-occ: {} ({}), {:.2f}M parameters; {} training frames ({}), {} validation frames; {} "
                             "epochs of {} steps{}\n",
                             run.config_file, cfg.model.kind, countParameters(trainer.model()).total / 1e6, train.size(),
                             cfg.data.train_split, val.size(), cfg.train.epochs, steps_per_epoch,
                             group ? fmt::format(", over {} processes", group->world()) : "");
  }
  setClassBalance(trainer, train, cfg, writer);
  std::vector<EpochRecord> epochs;
  OccResumePoint point = resumeOrStart(trainer, out, run.restart, writer, epochs);
  if (trainer.iteration() == 0 && !cfg.train.init_from.empty()) initialize(trainer, cfg.train, writer);
  LossLog log(out / "steps.jsonl", cfg.train.loss_log_steps, writer);
  log.keepUpTo(trainer.iteration());
  int64_t steps_left = run.stop_after_steps > 0 ? run.stop_after_steps : -1;
  for (int64_t epoch = point.epochs_done; epoch < cfg.train.epochs; ++epoch) {
    const Stopwatch watch;
    EpochRecord r;
    r.epoch = epoch + 1;
    const auto savePoint = [&](const OccResumePoint& p) {
      if (!writer) return;
      trainer.saveResume(out / "resume.pt", p);
      writeCurves(epochs, log.records(), out / "curves.png");
    };
    EpochContext ctx{epoch, steps_per_epoch * cfg.train.epochs, writer, savePoint, &steps_left, &log};
    const EpochResult result = trainEpoch(trainer, train, cfg, ctx, point);
    if (result.stopped) {
      if (writer) {
        std::cout << fmt::format("train-occ: stopped after {} steps (--stop-after-steps) in epoch {}; run again to resume\n",
                                 run.stop_after_steps, r.epoch);
      }
      return;
    }
    r.train = result.mean;
    point = {};
    r.learning_rate = trainer.learningRate();
    r.seconds = watch.seconds();
    if (writer) {
      std::cout << fmt::format("epoch {}/{}: loss {:.4f} (occupancy {:.4f}, flow {:.4f}, segmentation {:.4f}, detection "
                               "{:.4f}), lr {:.2e}, {:.0f} s\n",
                               r.epoch, cfg.train.epochs, r.train.total, r.train.occupancy, r.train.flow,
                               r.train.segmentation, r.train.detection, r.learning_rate, r.seconds);
      if (r.epoch % cfg.train.validate_every == 0 || r.epoch == cfg.train.epochs) r = validate(trainer, val, cfg, device, r);
      epochs.push_back(r);
      writeEpochOutputs(trainer, epochs, log, out);
    }
    if (group) group->barrier();
  }
  if (writer) std::cout << fmt::format("train-occ: written {}/ (model.pt + model.pt.yaml, epochs.jsonl, steps.jsonl, curves.png, resume.pt)\n", out.string());
}

std::vector<FreeScoreRow> freeScoreSweep(const OccValidation& v) {
  std::vector<FreeScoreRow> rows;
  for (std::size_t c = 0; c < v.free_scores.size(); ++c) {
    const auto& m = v.by_free_score[c];
    rows.push_back({v.free_scores[c], m.meanIoU("openocc"), m.geometricIoU(), m.foregroundMeanIoU("openocc"),
                    m.relativeDensity()});
  }
  return rows;
}

double calibrateOccNetCheckpoint(const fs::path& checkpoint, const std::string& config_file,
                                 const OccExperimentConfig& cfg, const nuscenes::Dataset& ds, const fs::path& dataroot,
                                 const torch::Device& device, const fs::path& out) {
  const auto& calibration = cfg.train.calibrate_free_score;
  if (calibration.candidates.empty()) {
    throw ConfigError(config_file + ": key 'train.calibrate_free_score.candidates': none to choose from");
  }
  OccNet model = loadOccNetCheckpoint(checkpoint);
  model->to(device);
  OccExperimentConfig run = cfg;
  run.model = model->config();
  const OccFrameSet val = frameSet(ds, dataroot, run, config_file, false);
  Progress progress("calibrate-occ", static_cast<int64_t>(val.size()));
  const OccValidation v = validateOccNet(model, val, run, device,
                                         [&](std::size_t done, std::size_t) { progress.set(static_cast<int64_t>(done)); });
  progress.finish();
  const double chosen = calibratedFreeScore(v, calibration.objective);
  const auto rows = freeScoreSweep(v);
  const std::string table = freeScoreTable(rows, chosen, calibration.objective);
  std::cout << fmt::format("calibrate-occ: {} on {} ({} frames of {})\n", checkpoint.string(), cfg.data.val_split, v.frames,
                           dataroot.string())
            << table;
  OccNetConfig saved = model->config();
  saved.heads.free_score = chosen;
  model->to(torch::kCPU);
  saveOccNetCheckpoint(model, out / "model.pt", &saved);
  const nlohmann::json j = {{"checkpoint", checkpoint.string()}, {"dataroot", dataroot.string()},
                            {"split", cfg.data.val_split}, {"frames", v.frames},
                            {"objective", calibration.objective}, {"free_score", chosen},
                            {"was", model->config().heads.free_score}, {"candidates", toJson(rows)}};
  writeFileAtomically(out / "calibration.json", j.dump(2) + "\n");
  writeFileAtomically(out / "calibration.md", "# calibrate-occ\n\n" + checkpoint.string() + " on " + cfg.data.val_split +
                                                  "\n\n```\n" + table + "```\n");
  return chosen;
}

}  // namespace occloop
