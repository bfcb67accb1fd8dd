#include "core/viz/bev_render.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

TEST(BevRender, OccupancyColumnsShowTheTopClassWithXUp) {
  const auto spec = VoxelGridSpec::fromRange({-10, -10, 0}, {10, 10, 2}, {1, 1, 1});
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  v.setLabel(15, 10, 0, openocc::kDriveableSurface);
  v.setLabel(15, 10, 1, openocc::kCar);  // car on top: the column shows the car
  v.setLabel(5, 2, 0, openocc::kVegetation);
  OccupancyBevOptions opts;
  opts.pixels_per_voxel = 4;
  opts.shade_by_height = false;
  const ImageRGB img = renderOccupancyBev(v, {}, opts);
  ASSERT_EQ(img.width, 80);
  ASSERT_EQ(img.height, 80);
  // Voxel (x=15, y=10): +x up, +y left -> column (19 - 10) = 9, row (19 - 15) = 4.
  const auto car = openocc::kColors[openocc::kCar];
  EXPECT_EQ(img.get(9 * 4 + 2, 4 * 4 + 2), (Rgb{car[0], car[1], car[2]}));
  const auto veg = openocc::kColors[openocc::kVegetation];
  EXPECT_EQ(img.get((19 - 2) * 4 + 1, (19 - 5) * 4 + 1), (Rgb{veg[0], veg[1], veg[2]}));
  EXPECT_EQ(img.get(1 * 4 + 1, 10 * 4 + 1), (Rgb{40, 40, 40}));  // empty column
}

TEST(BevRender, BoxesAreDrawnOverTheVolume) {
  const auto spec = VoxelGridSpec::fromRange({-10, -10, 0}, {10, 10, 2}, {1, 1, 1});
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  Box3D b;
  b.center = {5, -5, 1};
  b.size = {4, 2, 1.5};
  b.category = "vehicle.bus.rigid";
  const ImageRGB plain = renderOccupancyBev(v, {});
  const ImageRGB with_box = renderOccupancyBev(v, {b});
  // The box's front edge (x = 7) at y = -5: column (10 - (-5)) * 4 = 60, row (10 - 7) * 4 = 12.
  EXPECT_NE(plain.get(60, 12), with_box.get(60, 12));
  EXPECT_EQ(plain.get(10, 40), with_box.get(10, 40));  // far from the box: unchanged
}

}  // namespace
}  // namespace occloop
