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
#include <string>
#include <vector>

#include "core/config/domain.hpp"

namespace occloop {

struct OccNetBackboneConfig {
  int depth = 50;
  int64_t base_width = 64;
  std::string norm = "group";
  std::vector<int> out_stages = {3};
  template <class A>
  void visit(A& a) {
    a("depth", depth, Domain::closed(18, 101));  // 18, 34, 50 or 101: the backbone says which
    a("base_width", base_width, Domain::closed(1, 512));
    a.oneOf("norm", norm, {"group", "batch"});
    a("out_stages", out_stages, Domain::closed(0, 3));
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
  template <class A>
  void visit(A& a) {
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

struct OccNetHeadsConfig {
  int64_t classes = 16;  // occupied classes (free has no channel)
  int64_t hidden = 128;
  bool flow = false;
  double free_score = 0.25;   // the constant logit-free score appended before the argmax
  double class_prior = 0.01;  // the occupancy bias starts at log(p / (1 - p)), as the reference
  int64_t segmentation_classes = 4;  // drivable area, lane divider, vehicle, pedestrian
  template <class A>
  void visit(A& a) {
    a("classes", classes, Domain::closed(1, 255));
    a("hidden", hidden, Domain::closed(1, 4096));
    a("flow", flow);
    a("free_score", free_score, Domain::closed(0, 1));
    a("class_prior", class_prior, Domain::openClosed(0, 0.5));
    a("segmentation_classes", segmentation_classes, Domain::closed(0, 64));
  }
};

struct OccNetConfig {
  std::string kind = "occnet";
  int64_t cameras = 6;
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
    a("cameras", cameras, Domain::closed(1, 32));
    a("backbone", backbone);
    a("fpn", fpn);
    a("grid", grid);
    a("encoder", encoder);
    a("decoder", decoder);
    a("lift", lift);
    a("voxelnet_z", voxelnet_z, Domain::closed(1, 256));
    a("heads", heads);
  }
};

// What a config must hold beyond its fields' domains (grid range ordered, decoder lists of equal
// length, widths that split into the heads); the message names `source` and the key.
void checkOccNetConfig(const OccNetConfig& config, const std::string& source);

}  // namespace occloop
