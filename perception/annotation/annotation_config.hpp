#pragma once
// The settings of the OpenOcc-style annotation pipeline (`occloop annotate-occ`, configs/annotation/):
// which steps run (each switchable by name, for the ablation of what each step buys) and their
// distances and neighbourhoods. The pipeline is perception/annotation/annotate_occ.hpp.

#include <array>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/grid/voxel_grid.hpp"

namespace occloop {

// The pipeline's steps. Off, each falls back to the simplest thing in its place (named per field).
struct AnnotationSteps {
  bool accumulate = true;           // points of the scene's other frames (off: the key frame's own sweep only, the paper's "sparse" labels)
  bool intermediate_sweeps = true;  // the sweeps between key frames (off: key-frame sweeps only)
  bool split = true;                // foreground/background split by the boxes (off: every point accumulated in the global frame)
  bool object_accumulation = true;  // an object's points of every sweep, in its box frame (off: its points of the key frame's sweep)
  bool label_propagation = true;    // voxels with only unlabelled points take their neighbours' labels (off: they are dropped)
  bool hole_filling = true;         // free voxels mostly surrounded by ground become ground
  bool flow = true;                 // per-voxel flow from the box velocities (off: no flow files)
  bool camera_mask = true;          // camera-visibility mask by ray tracing from every camera
  bool lidar_mask = true;           // LiDAR-visibility mask from the sweeps' rays
  template <class A>
  void visit(A& a) {
    a("accumulate", accumulate);
    a("intermediate_sweeps", intermediate_sweeps);
    a("split", split);
    a("object_accumulation", object_accumulation);
    a("label_propagation", label_propagation);
    a("hole_filling", hole_filling);
    a("flow", flow);
    a("camera_mask", camera_mask);
    a("lidar_mask", lidar_mask);
  }
};

// A grid of one's own (grid: custom), in the key frame's LiDAR frame.
struct CustomGrid {
  std::array<double, 3> min{-50, -50, -5}, max{50, 50, 3}, voxel_size{0.5, 0.5, 0.5};
  template <class A>
  void visit(A& a) {
    a("min", min);
    a("max", max);
    a("voxel_size", voxel_size, Domain::positive());
  }
};

struct AnnotationConfig {
  // The OpenOcc v1 output's grid in the key frame's LiDAR frame: a VoxelGridSpec preset, or
  // "custom" for custom_grid. It must hold the ego's box.
  std::string grid = "openocc_v1";
  CustomGrid custom_grid;
  // Which layouts to write: openocc_v1 (on `grid`, with its index JSON) and occ3d (labels.npz on
  // Occ3D's own grid, ego frame, with mask_lidar and mask_camera).
  std::vector<std::string> outputs = {"openocc_v1", "occ3d"};
  double box_margin_m = 0.2;    // boxes are enlarged by this on every side but the bottom for the split
  // ... and by this under the bottom face (the ground beside the wheels would otherwise join the object).
  double box_margin_below_m = 0.0;
  // A sweep up to this long before an instance's first or after its last annotation takes that box.
  double box_hold_s = 0.25;
  double ego_margin_m = 0.3;    // points within the ego's box enlarged by this are the ego's own
  double min_range_m = 1.0;     // points nearer the LiDAR than this are dropped
  int propagation_radius = 2;   // voxels (Chebyshev) an unlabelled voxel looks for labelled ones
  int hole_min_neighbours = 6;  // of the 8 in its layer, for a free voxel to become ground
  int hole_passes = 2;
  int camera_pixel_stride = 8;
  double camera_range_m = 80.0;
  double lidar_mask_window_s = 0.5;  // the sweeps within this of the key frame give the LiDAR mask
  int threads = 0;                   // scenes in parallel; 0 = hardware
  AnnotationSteps steps;
  template <class A>
  void visit(A& a) {
    a("grid", grid);
    a("custom_grid", custom_grid);
    a("outputs", outputs);
    a("box_margin_m", box_margin_m, Domain::closed(0, 5));
    a("box_margin_below_m", box_margin_below_m, Domain::closed(0, 5));
    a("box_hold_s", box_hold_s, Domain::closed(0, 10));
    a("ego_margin_m", ego_margin_m, Domain::closed(0, 5));
    a("min_range_m", min_range_m, Domain::closed(0, 100));
    a("propagation_radius", propagation_radius, Domain::closed(0, 10));
    a("hole_min_neighbours", hole_min_neighbours, Domain::closed(1, 8));
    a("hole_passes", hole_passes, Domain::closed(0, 20));
    a("camera_pixel_stride", camera_pixel_stride, Domain::closed(1, 1000));
    a("camera_range_m", camera_range_m, Domain::positive());
    a("lidar_mask_window_s", lidar_mask_window_s, Domain::closed(0, 3600));
    a("threads", threads, Domain::closed(0, 1024));
    a("steps", steps);
  }
};

// What is wrong with the config's grid or outputs ("" when nothing is): an unknown preset or
// output layout, named with the known ones, or a custom grid whose max is not above its min.
std::string annotationConfigProblem(const AnnotationConfig& config);
// The OpenOcc v1 output's grid (valid config).
VoxelGridSpec annotationGrid(const AnnotationConfig& config);

}  // namespace occloop
