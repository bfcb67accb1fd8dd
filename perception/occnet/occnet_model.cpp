#include "perception/occnet/occnet_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>


namespace occloop {
namespace nn = torch::nn;
namespace F = torch::nn::functional;

namespace {

AttentionLayerOptions layerOptions(const OccNetEncoderConfig& e, int64_t levels, int64_t spatial_dims) {
  AttentionLayerOptions o;
  o.embed_dims = e.embed_dims;
  o.heads = e.heads;
  o.temporal_points = e.temporal_points;
  o.spatial_points = e.spatial_points;
  o.levels = levels;
  o.anchors = e.anchors;
  o.ffn_dims = e.ffn_dims;
  o.spatial_dims = spatial_dims;
  return o;
}

VoxelDecoderOptions decoderOptions(const OccNetConfig& c) {
  VoxelDecoderOptions o;
  o.bev_dims = c.encoder.embed_dims;
  o.image_dims = c.fpn.channels;
  o.z = c.decoder.z;
  o.channels = c.decoder.channels;
  o.layers_per_stage = c.decoder.layers_per_stage;
  o.heads = c.encoder.heads;
  o.temporal_points = c.encoder.temporal_points;
  o.spatial_points = c.encoder.spatial_points;
  o.anchors = c.encoder.anchors;
  o.levels = c.fpn.levels;
  o.ffn_ratio = c.decoder.ffn_ratio;
  o.bev_h = c.grid.bev_h;
  o.bev_w = c.grid.bev_w;
  o.range = c.grid.range;
  return o;
}

// Channels of the occupancy descriptor the heads read.
int64_t descriptorChannels(const OccNetConfig& c) {
  return c.kind == "occnet" ? c.decoder.channels.back() : c.lift.channels;
}

// The stride of the coarsest FPN level: the backbone's last stage returned (stage s: 2^(s + 2)),
// doubled by each extra level beyond the backbone's.
int64_t coarsestStride(const OccNetConfig& c) {
  const int last = *std::max_element(c.backbone.out_stages.begin(), c.backbone.out_stages.end());
  const int extra = c.fpn.levels - static_cast<int>(c.backbone.out_stages.size());
  return int64_t{1} << (last + 2 + extra);
}

// Each sample's previous features resampled into its current frame.
torch::Tensor alignEach(const torch::Tensor& features, const torch::Tensor& previous_from_current,
                        const std::vector<double>& cell, const std::vector<double>& origin) {
  std::vector<torch::Tensor> out;
  for (int64_t b = 0; b < features.size(0); ++b) {
    out.push_back(alignToCurrentFrame(features.narrow(0, b, 1), previous_from_current[b], cell, origin));
  }
  return torch::cat(out);
}

}  // namespace

OccNetState OccNetState::detached() const {
  OccNetState s;
  if (bev.defined()) s.bev = bev.detach();
  for (const auto& v : voxels) s.voxels.push_back(v.detach());
  if (world_from_frame.defined()) s.world_from_frame = world_from_frame.detach();
  return s;
}

OccNetImpl::OccNetImpl(const OccNetConfig& c) : config_(c) {
  checkOccNetConfig(c, "OccNet");
  BackboneOptions b;
  b.depth = c.backbone.depth;
  b.base_width = c.backbone.base_width;
  b.norm = c.backbone.norm;
  b.out_stages = c.backbone.out_stages;
  backbone = register_module("backbone", ResNet(b));
  FpnOptions f;
  f.in_channels = backbone->outChannels();
  f.out_channels = c.fpn.channels;
  f.num_outs = c.fpn.levels;
  neck = register_module("neck", Fpn(f));
  camera_embeds_ = register_parameter("camera_embeds", torch::randn({c.cameras(), c.fpn.channels}) * 0.02);
  level_embeds_ = register_parameter("level_embeds", torch::randn({c.fpn.levels, c.fpn.channels}) * 0.02);
  const int64_t embed = c.encoder.embed_dims;
  if (c.kind == "voxelnet") {
    voxel_queries_ = register_module("voxel_queries", nn::Embedding(c.voxelnet_z * c.grid.bev_h * c.grid.bev_w, embed));
    voxel_positions_ = register_module("voxel_positions",
                                       VoxelPositionalEmbedding(c.voxelnet_z, c.grid.bev_h, c.grid.bev_w, embed));
    for (int64_t i = 0; i < c.encoder.layers; ++i) {
      voxel_layers_.push_back(register_module("voxel_layer" + std::to_string(i),
                                              QueryLayer(layerOptions(c.encoder, c.fpn.levels, 3))));
    }
    compact_ = register_module("compact", nn::Conv2d(nn::Conv2dOptions(c.voxelnet_z * embed, embed, 1)));
  } else {
    BevEncoderOptions e;
    e.layer = layerOptions(c.encoder, c.fpn.levels, 2);
    e.layers = c.encoder.layers;
    e.bev_h = c.grid.bev_h;
    e.bev_w = c.grid.bev_w;
    e.range = c.grid.range;
    encoder_ = register_module("encoder", BevEncoder(e));
  }
  if (c.kind == "occnet") {
    decoder_ = register_module("decoder", VoxelDecoder(decoderOptions(c)));
  } else {
    const int64_t in_width = c.kind == "voxelnet" ? c.voxelnet_z * embed : embed;
    lift_ = register_module("lift", ColumnLift(in_width, c.lift.z, c.lift.channels));
  }
  const auto& up = c.heads.upsample;
  if (up[0] * up[1] * up[2] > 1) {
    upsample_ = register_module("occupancy_upsample", VoxelUpsample(c.heads.hidden, up));
  }
  VoxelMlpOptions head{descriptorChannels(c), c.heads.hidden, c.heads.classes};
  occupancy_head_ = register_module("occupancy_head", VoxelMlp(head));
  occupancy_head_->setOutputBias(std::log(c.heads.class_prior / (1.0 - c.heads.class_prior)));
  if (c.heads.flow) {
    flow_head_ = register_module("flow_head", VoxelMlp(VoxelMlpOptions{descriptorChannels(c), c.heads.hidden, 2}));
  }
  if (c.heads.segmentation_classes > 0) {
    segmentation_head_ = register_module(
        "segmentation_head",
        nn::Sequential(nn::Conv2d(nn::Conv2dOptions(embed, c.heads.hidden, 3).padding(1)), nn::ReLU(true),
                       nn::Conv2d(nn::Conv2dOptions(c.heads.hidden, c.heads.segmentation_classes, 1))));
  }
  if (c.heads.detection.queries > 0) {
    DetectionHeadOptions d;
    d.embed_dims = embed;
    d.queries = c.heads.detection.queries;
    d.layers = c.heads.detection.layers;
    d.heads = c.encoder.heads;
    d.points = c.heads.detection.points;
    d.ffn_dims = c.encoder.ffn_dims;
    d.range = c.grid.range;
    detection_head_ = register_module("detection_head", DetectionHead(d));
  }
}

CameraFeatures OccNetImpl::encodeImages(const OccNetInput& input) {
  const auto& im = input.images;
  if (im.dim() != 5 || im.size(1) != config_.cameras() || im.size(2) != 3) {
    throw std::invalid_argument("OccNet: images must be (N, " + std::to_string(config_.cameras()) +
                                ", 3, H, W), got " + std::to_string(im.dim()) + " dimensions");
  }
  const int64_t n = im.size(0), cams = im.size(1);
  // Padded to a multiple of the coarsest level's stride, so that every level spans the same image.
  const int64_t stride = coarsestStride(config_);
  const int64_t ph = (im.size(3) + stride - 1) / stride * stride, pw = (im.size(4) + stride - 1) / stride * stride;
  auto flat = im.flatten(0, 1);
  if (ph != im.size(3) || pw != im.size(4)) flat = F::pad(flat, F::PadFuncOptions({0, pw - im.size(4), 0, ph - im.size(3)}));
  const auto levels = neck->forward(backbone->forward(flat));
  CameraFeatures cameras;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const auto& f = levels[l];
    const auto embed = camera_embeds_.view({1, cams, -1, 1, 1}) + level_embeds_[static_cast<int64_t>(l)].view({1, 1, -1, 1, 1});
    cameras.levels.push_back(f.view({n, cams, f.size(1), f.size(2), f.size(3)}) + embed);
  }
  cameras.img_from_frame = input.img_from_frame;
  cameras.image_hw = {im.size(3), im.size(4)};
  cameras.padded_hw = {ph, pw};
  return cameras;
}

void OccNetImpl::setPartTimes(PartTimes* times) {
  times_ = times;
  if (decoder_) decoder_->setPartTimes(times);
}

OccNetState OccNetImpl::alignPrevious(const OccNetState& previous, const torch::Tensor& world_from_frame) const {
  if (previous.empty()) return {};
  const auto& r = config_.grid.range;
  const auto motion = torch::linalg_inv(previous.world_from_frame.to(torch::kFloat64))
                          .matmul(world_from_frame.to(torch::kFloat64))
                          .to(torch::kFloat32);
  const double cx = (r[3] - r[0]) / static_cast<double>(config_.grid.bev_w);
  const double cy = (r[4] - r[1]) / static_cast<double>(config_.grid.bev_h);
  OccNetState aligned;
  if (previous.bev.defined()) aligned.bev = alignEach(previous.bev, motion, {cx, cy}, {r[0], r[1]});
  for (const auto& v : previous.voxels) {
    const double cz = (r[5] - r[2]) / static_cast<double>(v.size(2));
    aligned.voxels.push_back(alignEach(v, motion, {cx, cy, cz}, {r[0], r[1], r[2]}));
  }
  aligned.world_from_frame = previous.world_from_frame;
  return aligned;
}

torch::Tensor OccNetImpl::occupancyDescriptor(const CameraFeatures& cameras, const OccNetState& aligned,
                                              OccNetState& state, torch::Tensor& bev_features) {
  const auto& c = config_;
  if (c.kind == "voxelnet") {
    const TimedPart timed(times_, "voxel queries (voxelnet)");
    const int64_t n = cameras.img_from_frame.size(0);
    const auto queries = (voxel_queries_->weight + voxel_positions_->forward()).unsqueeze(0).expand({n, -1, -1});
    const auto volume = runVoxelLayers(voxel_layers_, queries, {c.voxelnet_z, c.grid.bev_h, c.grid.bev_w},
                                       c.grid.range, c.encoder.anchors, cameras, cameras.levels,
                                       aligned.voxels.empty() ? torch::Tensor() : aligned.voxels[0]);
    state.voxels = {volume};
    bev_features = compact_->forward(volume.flatten(1, 2));
    return lift_->forward(volume);
  }
  torch::Tensor bev;
  {
    const TimedPart timed(times_, "BEV encoder");
    bev = encoder_->forward(cameras, aligned.bev);
  }
  state.bev = bev;
  bev_features = bev;
  if (c.kind == "bevnet") {
    const TimedPart timed(times_, "column lift (bevnet)");
    return lift_->forward(bev);
  }
  state.voxels = decoder_->forward(bev, cameras, aligned.voxels);
  return state.voxels.back();
}

OccNetOutput OccNetImpl::forward(const OccNetInput& input, const OccNetState& previous) {
  const auto& c = config_;
  CameraFeatures cameras;
  {
    const TimedPart timed(times_, "backbone + FPN");
    cameras = encodeImages(input);
  }
  OccNetOutput out;
  torch::Tensor bev_features;
  OccNetState aligned;
  {
    const TimedPart timed(times_, "temporal alignment");
    aligned = alignPrevious(previous, input.world_from_frame);
  }
  const auto descriptor = occupancyDescriptor(cameras, aligned, out.state, bev_features);
  out.state.world_from_frame = input.world_from_frame;
  const std::vector<int64_t> grid(c.grid.occupancy.begin(), c.grid.occupancy.end());
  auto toGrid = [&](torch::Tensor x) {  // the reference's use_fine_occ: trilinear to the label grid
    if (x.sizes().slice(2) == grid) return x;
    return F::interpolate(x, F::InterpolateFuncOptions().size(grid).mode(torch::kTrilinear).align_corners(false));
  };
  {
    const TimedPart timed(times_, "occupancy + flow heads");
    out.occupancy = toGrid(upsample_ ? occupancy_head_->output(upsample_->forward(occupancy_head_->hidden(descriptor)))
                                     : occupancy_head_->forward(descriptor));
    if (flow_head_) out.flow = toGrid(flow_head_->forward(descriptor));
  }
  if (segmentation_head_) {
    const TimedPart timed(times_, "segmentation head");
    auto seg = segmentation_head_->forward(bev_features);
    const std::vector<int64_t> seg_grid(c.grid.segmentation.begin(), c.grid.segmentation.end());
    if (seg.sizes().slice(2) != seg_grid) {
      seg = F::interpolate(seg, F::InterpolateFuncOptions().size(seg_grid).mode(torch::kBilinear).align_corners(false));
    }
    out.segmentation = seg;
  }
  if (detection_head_) {
    const TimedPart timed(times_, "detection head");
    out.detection = detection_head_->forward(bev_features);
  }
  return out;
}

torch::Tensor occupancyLabels(const torch::Tensor& logits, double free_score) {
  auto scores = torch::sigmoid(logits);
  auto shape = scores.sizes().vec();
  shape[1] = 1;
  return torch::cat({scores, torch::full(shape, free_score, scores.options())}, 1).argmax(1);
}

OccNetParameterCounts countParameters(OccNet& model) {
  OccNetParameterCounts counts;
  for (const auto& item : model->named_parameters()) {
    const std::string& name = item.key();
    const int64_t n = item.value().numel();
    counts.total += n;
    auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
    if (starts("backbone.")) counts.backbone += n;
    else if (starts("neck.") || starts("camera_embeds") || starts("level_embeds")) counts.neck += n;
    else if (starts("encoder.queries") || starts("encoder.row_embed") || starts("encoder.col_embed") ||
             starts("voxel_queries") || starts("voxel_positions")) counts.queries += n;
    else if (starts("encoder.") || starts("voxel_layer")) counts.encoder += n;
    else if (starts("decoder.") || starts("lift.") || starts("compact.")) counts.decoder += n;
    else counts.heads += n;
  }
  return counts;
}

}  // namespace occloop
