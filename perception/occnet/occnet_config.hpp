#pragma once
// The configuration of an OccNet-family model (configs/perception/*.yaml, key `model`), torch-free
// so that configs can be read and checked without the model. Defaults are OccNet's R50 config of
// the public code (reference.md section 3): ResNet-50 stage 4 into a one-level FPN, a 200 x 200
// BEV of 256 with one encoder layer, the cascade of four voxel stages (Z 2/4/8/16, C 128/128/64/64)
// over [-50, 50] x [-50, 50] x [-5, 3] m.
//
// kind:
//   occnet:   BEV encoder -> cascade voxel decoder -> heads on the last stage.
//   bevnet:   BEV encoder (encoder.layers) -> Linear(C -> lift.z * lift.channels) per BEV cell.
//   voxelnet: voxel queries of voxelnet_z x H x W at encoder.embed_dims through encoder.layers 3-D
//             query layers -> Linear(voxelnet_z * C -> lift.z * lift.channels) per BEV cell.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/config/training_limits.hpp"

namespace occloop {

// OpenOcc's classes, free not counted (reference.md section 1): what train-occ learns and the
// `occnet` source predicts.
inline constexpr int64_t kOpenOccClasses = 16;

struct OccNetBackboneConfig {
  int depth = 50;
  int64_t base_width = 64;
  std::string norm = "group";
  std::vector<int> out_stages = {3};
  // A torchvision ResNet state dict to start training from (backbone.hpp, loadTorchvisionResNet);
  // empty: from scratch. Read by train-occ only, not when a checkpoint is loaded.
  std::string weights;
  template <class A>
  void visit(A& a) {
    a("depth", depth, Domain::closed(18, 101));  // 18, 34, 50 or 101: the backbone says which
    a("base_width", base_width, Domain::closed(1, 512));
    a.oneOf("norm", norm, {"group", "batch"});
    a("out_stages", out_stages, Domain::closed(0, 3));
    a("weights", weights);
  }
};

struct OccNetFpnConfig {
  int64_t channels = 256;
  int levels = 1;  // outputs; beyond the backbone's stages, stride-2 convolutions on the last
  template <class A>
  void visit(A& a) {
    a("channels", channels, Domain::closed(1, 4096));
    a("levels", levels, Domain::closed(1, 8));
  }
};

struct OccNetGridConfig {
  int64_t bev_h = 200;
  int64_t bev_w = 200;
  std::array<double, 6> range{-50.0, -50.0, -5.0, 50.0, 50.0, 3.0};  // x, y, z min; x, y, z max (m)
  std::array<int64_t, 3> occupancy{16, 200, 200};                      // Z, H, W of the labels
  std::array<int64_t, 2> segmentation{200, 200};                       // H, W of the BEV labels
  std::string frame = "lidar";  // the grids' frame: OpenOcc v1's LiDAR frame, or the ego frame
  template <class A>
  void visit(A& a) {
    a.oneOf("frame", frame, {"lidar", "ego"});
    a("bev_h", bev_h, Domain::closed(1, 1024));
    a("bev_w", bev_w, Domain::closed(1, 1024));
    a("range", range);
    a("occupancy", occupancy, Domain::closed(1, 1024));
    a("segmentation", segmentation, Domain::closed(1, 2048));
  }
};

struct OccNetEncoderConfig {
  int64_t embed_dims = 256;
  int64_t heads = 8;
  int64_t temporal_points = 4;
  int64_t spatial_points = 8;
  int64_t anchors = 4;  // pillar heights (voxel points for voxelnet)
  int64_t ffn_dims = 512;
  int64_t layers = 1;
  template <class A>
  void visit(A& a) {
    a("embed_dims", embed_dims, Domain::closed(2, 4096));
    a("heads", heads, Domain::closed(1, 64));
    a("temporal_points", temporal_points, Domain::closed(1, 64));
    a("spatial_points", spatial_points, Domain::closed(1, 64));
    a("anchors", anchors, Domain::closed(1, 64));
    a("ffn_dims", ffn_dims, Domain::closed(1, 16384));
    a("layers", layers, Domain::closed(1, 32));
  }
};

struct OccNetDecoderConfig {
  std::vector<int64_t> z = {2, 4, 8, 16};
  std::vector<int64_t> channels = {128, 128, 64, 64};
  int64_t layers_per_stage = 1;
  int64_t ffn_ratio = 2;
  template <class A>
  void visit(A& a) {
    a("z", z, Domain::closed(1, 256));
    a("channels", channels, Domain::closed(1, 4096));
    a("layers_per_stage", layers_per_stage, Domain::closed(1, 16));
    a("ffn_ratio", ffn_ratio, Domain::closed(1, 16));
  }
};

// bevnet's and voxelnet's lift to the occupancy descriptor.
struct OccNetLiftConfig {
  int64_t z = 16;
  int64_t channels = 128;
  template <class A>
  void visit(A& a) {
    a("z", z, Domain::closed(1, 256));
    a("channels", channels, Domain::closed(1, 4096));
  }
};

// The DETR-style 3-D detection head on the BEV (detection_head.hpp); 0 queries: none.
struct OccNetDetectionConfig {
  int64_t queries = 0;
  int64_t layers = 6;
  int64_t points = 4;      // deformable sampling points per head into the BEV
  int64_t max_boxes = 300;  // detections kept per frame (BEVFormer's max_num)
  template <class A>
  void visit(A& a) {
    a("queries", queries, Domain::closed(0, 100000));
    a("layers", layers, Domain::closed(1, 32));
    a("points", points, Domain::closed(1, 64));
    a("max_boxes", max_boxes, Domain::closed(1, 500));  // the devkit's max_boxes_per_sample
  }
};

struct OccNetHeadsConfig {
  int64_t classes = 16;  // occupied classes (free has no channel)
  int64_t hidden = 128;
  bool flow = false;
  double free_score = 0.25;   // the constant logit-free score appended before the argmax
  double class_prior = 0.01;  // the occupancy bias starts at log(p / (1 - p)), as the reference
  // A learned upsampling inside the occupancy head, by these factors (Z, H, W; 1 1 1: none, the
  // reference): each voxel's hidden features (the head's last hidden layer, `hidden` channels) go
  // through Linear(hidden -> fz fy fx hidden) and are dealt to its fz x fy x fx sub-voxels (a
  // voxel shuffle; heads.hpp, VoxelUpsample, which starts as a copy of the voxel), and the head's
  // output layer classifies each sub-voxel. A sub-pixel head: the voxel stages and the head's
  // hidden layers stay on the coarse grid. The flow head, whose field is smooth, is not upsampled.
  // What still differs from grid.occupancy is interpolated trilinearly, as without it.
  std::array<int64_t, 3> upsample{1, 1, 1};
  int64_t segmentation_classes = 4;  // drivable area, lane divider, vehicle, pedestrian
  OccNetDetectionConfig detection;
  template <class A>
  void visit(A& a) {
    a("classes", classes, Domain::closed(1, 255));
    a("hidden", hidden, Domain::closed(1, 4096));
    a("flow", flow);
    a("free_score", free_score, Domain::closed(0, 1));
    a("class_prior", class_prior, Domain::openClosed(0, 0.5));
    a("upsample", upsample, Domain::closed(1, 8));
    a("segmentation_classes", segmentation_classes, Domain::closed(0, 4));
    a("detection", detection);
  }
};

// What the model sees: the cameras by channel, in this order, and the size its images are resized
// to (H, W; the paper: half of 1600 x 900).
struct OccNetInputConfig {
  std::vector<std::string> channels = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_FRONT_LEFT",
                                       "CAM_BACK",  "CAM_BACK_LEFT",   "CAM_BACK_RIGHT"};
  std::array<int64_t, 2> image_size{450, 800};
  template <class A>
  void visit(A& a) {
    a("channels", channels);
    a("image_size", image_size, Domain::closed(8, 4096));
  }
};

struct OccNetConfig {
  std::string kind = "occnet";
  OccNetInputConfig input;
  OccNetBackboneConfig backbone;
  OccNetFpnConfig fpn;
  OccNetGridConfig grid;
  OccNetEncoderConfig encoder;
  OccNetDecoderConfig decoder;
  OccNetLiftConfig lift;
  int64_t voxelnet_z = 4;
  OccNetHeadsConfig heads;
  template <class A>
  void visit(A& a) {
    a.oneOf("kind", kind, {"occnet", "bevnet", "voxelnet"});
    a("input", input);
    a("backbone", backbone);
    a("fpn", fpn);
    a("grid", grid);
    a("encoder", encoder);
    a("decoder", decoder);
    a("lift", lift);
    a("voxelnet_z", voxelnet_z, Domain::closed(1, 256));
    a("heads", heads);
  }
  int64_t cameras() const { return static_cast<int64_t>(input.channels.size()); }
};

// Where train-occ reads its frames: a nuScenes-layout dataroot with OpenOcc v1 occupancy (the
// synthetic set's exact occupancy, or converted labels) and the cameras of model.input.
struct OccDataConfig {
  std::string version = "v1.0-synth";
  std::string train_split = "synth_train";
  std::string val_split = "synth_val";
  std::string train_occupancy_index = "occupancy/openocc_v1/occ_gt_train.json";
  std::string val_occupancy_index = "occupancy/openocc_v1/occ_gt_val.json";
  int64_t queue = 3;             // frames per training sample: the earlier ones only build the temporal state
  int64_t max_train_frames = 0;  // 0: all
  int64_t max_val_frames = 0;
  // How labels finer than model.grid are resampled onto it for training (ResampleRule,
  // core/grid/occupancy_volume.hpp): "majority" (free votes too) or "foreground_priority" (the
  // most frequent object class wherever at least min_foreground_fraction of the samples are
  // objects, so that pedestrians and cones survive a 2 m grid). Validation is on the labels' grid.
  std::string resample = "majority";
  double min_foreground_fraction = 0.125;
  // Where a sample's temporal state comes from: "queue" (the reference: its queue - 1 earlier
  // frames run first without gradients) or "streams" (`streams` scenes at a time, each in time
  // order, their frames interleaved: a sample starts from the state its scene's previous frame
  // left at that stream's last turn, so no frame runs twice and the state is a whole scene's, as at
  // inference; a stream's first frame, or one after a resume, starts without a state).
  std::string temporal = "queue";
  int64_t streams = 16;
  // The synthetic set train-occ generates (or reuses from the cache) when no --dataroot is given.
  std::string synth_config = "configs/synth/perception.yaml";
  template <class A>
  void visit(A& a) {
    a.fileName("version", version);
    a("train_split", train_split);
    a("val_split", val_split);
    a("train_occupancy_index", train_occupancy_index);
    a("val_occupancy_index", val_occupancy_index);
    a("queue", queue, Domain::closed(1, 16));
    a("max_train_frames", max_train_frames, Domain::closed(0, 10000000));
    a("max_val_frames", max_val_frames, Domain::closed(0, 10000000));
    a.oneOf("resample", resample, {"majority", "foreground_priority"});
    a("min_foreground_fraction", min_foreground_fraction, Domain::openClosed(0, 1));
    a.oneOf("temporal", temporal, {"queue", "streams"});
    a("streams", streams, Domain::closed(1, 4096));
    a("synth_config", synth_config);
  }
};

struct OccLossWeights {
  double occupancy = 1.0;
  double flow = 0.25;
  double segmentation = 1.0;
  double detection_classes = 2.0;  // BEVFormer's focal classification loss weight
  double detection_boxes = 0.25;   // and its L1 box loss weight
  // Class balance of the occupancy focal loss: "none" (the reference), or
  // "inverse_sqrt_frequency": each occupied voxel's loss weighted by sqrt(f_most / f_label), f_most
  // the most frequent occupied label's frequency, at least 1 and at most
  // occupancy_class_weight_max, counted on the training labels (on the model's grid) when training
  // starts; free voxels weigh 1 (occupancyLabelWeights, occ_trainer.hpp).
  std::string occupancy_class_balance = "none";
  double occupancy_class_weight_max = 10.0;
  // The BEV segmentation BCE's positive weight per layer (drivable area, lane divider, vehicle,
  // pedestrian); empty: 1 for every layer (the reference).
  std::vector<double> segmentation_pos_weight;
  template <class A>
  void visit(A& a) {
    a("occupancy", occupancy, Domain::closed(0, 1e3));
    a("flow", flow, Domain::closed(0, 1e3));
    a("segmentation", segmentation, Domain::closed(0, 1e3));
    a("detection_classes", detection_classes, Domain::closed(0, 1e3));
    a("detection_boxes", detection_boxes, Domain::closed(0, 1e3));
    a.oneOf("occupancy_class_balance", occupancy_class_balance, {"none", "inverse_sqrt_frequency"});
    a("occupancy_class_weight_max", occupancy_class_weight_max, Domain::closed(1, 1e4));
    a("segmentation_pos_weight", segmentation_pos_weight, Domain::closed(0, 1e4));
  }
};

// The free score (heads.free_score) chosen on the validation split: every candidate scored at
// once from the same forward passes (on all voxels, openocc convention), the best by `objective`
// ("miou", "iou_geo" or "sum", their sum) written into the checkpoint's model config (model.pt.yaml;
// the run's own config keeps its value). No candidates: the config's free score, as the reference.
// The model's occupied-vs-free decision is max_k sigmoid(logit_k) >= free score, so the free score
// sets its density; class-balanced losses, which weigh occupied labels up, make it too dense at
// the reference's 0.25.
struct FreeScoreCalibration {
  std::vector<double> candidates;
  std::string objective = "miou";
  template <class A>
  void visit(A& a) {
    a("candidates", candidates, Domain::closed(0, 1));
    a.oneOf("objective", objective, {"miou", "iou_geo", "sum"});
  }
};

// The public code's schedule: AdamW, backbone lr x 0.1, cosine to min_lr_ratio after a linear
// warm-up from warmup_ratio, gradient clipping.
struct OccTrainConfig {
  int64_t epochs = 24;
  int64_t batch_size = 1;
  double learning_rate = 2e-4;
  double backbone_lr_multiplier = 0.1;
  double weight_decay = 0.01;
  double grad_clip = 35.0;
  int64_t warmup_iterations = 500;
  double warmup_ratio = 1.0 / 3.0;
  double min_lr_ratio = 1e-3;
  std::uint64_t seed = 0;
  OccLossWeights losses;
  int64_t validate_every = 1;  // epochs
  int64_t resume_every = 0;    // steps between mid-epoch resume points (0: at the epochs' ends only)
  int64_t loss_log_steps = 50;  // steps.jsonl: the training loss's mean over each window of this many iterations
  // A checkpoint (model.pt, its model config beside it) whose tensors start a fresh run wherever
  // this model has a tensor of the same name and shape (fine-tuning; the others keep their
  // initialization, and train-occ lists them); empty: from scratch. Not read on a resume.
  // init_from_prefixes limits it to the tensors whose names start with one of them (e.g.
  // [backbone., neck., camera_embeds, level_embeds]: only the image features, for another kind);
  // empty: all.
  std::string init_from;
  std::vector<std::string> init_from_prefixes;
  FreeScoreCalibration calibrate_free_score;
  template <class A>
  void visit(A& a) {
    a("epochs", epochs, Domain::closed(1, 100000));
    a("batch_size", batch_size, Domain::closed(1, 1024));
    a("learning_rate", learning_rate, Domain::openClosed(0, kMaxOptimizerSetting));
    a("backbone_lr_multiplier", backbone_lr_multiplier, Domain::closed(0, 1e3));
    a("weight_decay", weight_decay, Domain::closed(0, kMaxOptimizerSetting));
    a("grad_clip", grad_clip, Domain::openClosed(0, kMaxOptimizerSetting));
    a("warmup_iterations", warmup_iterations, Domain::closed(0, 100000000));
    a("warmup_ratio", warmup_ratio, Domain::fraction());
    a("min_lr_ratio", min_lr_ratio, Domain::fraction());
    a("seed", seed);
    a("losses", losses);
    a("validate_every", validate_every, Domain::closed(1, 100000));
    a("resume_every", resume_every, Domain::closed(0, 100000000));
    a("loss_log_steps", loss_log_steps, Domain::closed(1, 100000000));
    a("init_from", init_from);
    a("init_from_prefixes", init_from_prefixes);
    a("calibrate_free_score", calibrate_free_score);
  }
};

// The published figures of the model a config reproduces (the paper's tables), printed beside
// ours by the benchmark and the training summary; none where the config is our own.
struct OccPublishedFigures {
  std::optional<double> parameters_m;  // millions
  std::optional<double> iou_geo;       // OpenOcc, percent
  std::optional<double> miou;
  template <class A>
  void visit(A& a) {
    a("parameters_m", parameters_m, Domain::positive());
    a("iou_geo", iou_geo, Domain::closed(0, 100));
    a("miou", miou, Domain::closed(0, 100));
  }
};

// A configs/perception/*.yaml file: the model, its data and its training.
struct OccExperimentConfig {
  OccNetConfig model;
  OccDataConfig data;
  OccTrainConfig train;
  OccPublishedFigures published;
  template <class A>
  void visit(A& a) {
    a("model", model);
    a("data", data);
    a("train", train);
    a("published", published);
  }
};

// What a config must hold beyond its fields' domains (grid range ordered, decoder lists of equal
// length, widths that split into the heads); the message names `source` and the key.
void checkOccNetConfig(const OccNetConfig& config, const std::string& source);
// Reads and checks a configs/perception/*.yaml file (ConfigError naming file, line and key; the
// model's consistency errors name the file and key).
OccExperimentConfig loadOccExperimentConfig(const std::string& path);

}  // namespace occloop
