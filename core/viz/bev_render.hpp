#pragma once
// Pictures people look at: a top-down view of an occupancy volume or a LiDAR sweep with boxes,
// and camera images with projected boxes. Colours are the OccNet paper's class colours.
//
// BEV orientation: the frame's +x points up in the image and +y to the left (a driver's map view).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry/box.hpp"
#include "core/geometry/camera.hpp"
#include "core/grid/occupancy_volume.hpp"
#include "core/image/canvas.hpp"
#include "core/image/image.hpp"

namespace occloop {

// Metric <-> pixel mapping of a square BEV picture centred on the frame origin.
struct BevView {
  double half_range_m = 50.0;
  double pixels_per_m = 8.0;
  int size() const { return static_cast<int>(2 * half_range_m * pixels_per_m); }
  Eigen::Vector2d toPixel(const Eigen::Vector2d& xy) const {
    return {(half_range_m - xy.y()) * pixels_per_m, (half_range_m - xy.x()) * pixels_per_m};
  }
};

Rgb colorOfCategory(const std::string& category);  // class colour, grey when the category has none
Rgb heightColor(double t);                         // t in [0,1] -> a perceptual colour ramp

// Draws box footprints (and a heading tick) in the view.
void drawBevBoxes(Canvas& canvas, const BevView& view, const std::vector<Box3D>& boxes, double width = 2.0);
// A scale bar and the ego marker at the origin, plus an optional title.
void drawBevDecorations(Canvas& canvas, const BevView& view, const std::string& title);

struct OccupancyBevOptions {
  int pixels_per_voxel = 4;
  bool shade_by_height = true;  // darker where the top occupied voxel is lower
};
// Top-down view: each column shows the class of its highest occupied voxel. `boxes` are in the
// volume's frame.
ImageRGB renderOccupancyBev(const OccupancyVolume& volume, const std::vector<Box3D>& boxes,
                            const OccupancyBevOptions& options = {}, const std::string& title = "");

struct LidarBevOptions {
  BevView view;
  double z_min = -3.0, z_max = 3.0;  // colour range of the height (frame z)
};
// LiDAR points (3 x N, in the frame of `boxes`) coloured by height, with boxes.
ImageRGB renderLidarBev(const Eigen::Matrix3Xf& points, const std::vector<Box3D>& boxes,
                        const LidarBevOptions& options = {}, const std::string& title = "");

// Draws boxes (in the camera frame) projected into the image; edges behind the camera are clipped.
// Returns how many boxes had their centre inside the image.
int drawBoxesOnImage(ImageRGB& image, const PinholeCamera& camera, const std::vector<Box3D>& boxes_in_camera,
                     double line_width = 2.0);

}  // namespace occloop
