#include "core/classes/class_tables.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

TEST(ClassTables, Occ3dAndOpenOccConvertByName) {
  for (int l = 1; l < occ3d::kNumLabels; ++l) {
    const auto o = occ3dToOpenOcc(static_cast<std::uint8_t>(l));
    ASSERT_TRUE(o) << l;
    EXPECT_EQ(openocc::kNames[*o], occ3d::kNames[l]);
    EXPECT_EQ(openOccToOcc3d(*o), l);
  }
  EXPECT_FALSE(occ3dToOpenOcc(occ3d::kOthers));
  EXPECT_EQ(*occ3dToOpenOcc(4), openocc::kCar);        // Occ3D car
  EXPECT_EQ(*occ3dToOpenOcc(17), openocc::kFree);      // free
  EXPECT_EQ(openOccToOcc3d(openocc::kTruck), 10);
  EXPECT_THROW(occ3dToOpenOcc(18), std::out_of_range);
}

TEST(ClassTables, ForegroundLabelsAreTheTenObjectClassesInEitherScheme) {
  EXPECT_TRUE(isForegroundLabel(ClassScheme::OpenOcc, openocc::kCar));
  EXPECT_TRUE(isForegroundLabel(ClassScheme::OpenOcc, openocc::kBarrier));
  EXPECT_FALSE(isForegroundLabel(ClassScheme::OpenOcc, openocc::kDriveableSurface));
  EXPECT_FALSE(isForegroundLabel(ClassScheme::OpenOcc, openocc::kFree));
  EXPECT_FALSE(isForegroundLabel(ClassScheme::Occ3D, occ3d::kOthers));
  for (int l = 0; l < openocc::kFirstBackground; ++l) {
    EXPECT_TRUE(isForegroundLabel(ClassScheme::Occ3D, openOccToOcc3d(std::uint8_t(l)))) << l;
  }
  EXPECT_FALSE(isForegroundLabel(ClassScheme::Occ3D, openOccToOcc3d(openocc::kDriveableSurface)));
  EXPECT_FALSE(isForegroundLabel(ClassScheme::Occ3D, occ3d::kFree));
}

TEST(ClassTables, LidarsegMapsTo16EvaluationClasses) {
  EXPECT_EQ(lidarseg::kCategoryNames[17], "vehicle.car");
  EXPECT_EQ(lidarseg::kEvalNames[lidarseg::toEvalLabel(17)], "car");
  EXPECT_EQ(lidarseg::kEvalNames[lidarseg::toEvalLabel(15)], "bus");  // bendy
  EXPECT_EQ(lidarseg::kEvalNames[lidarseg::toEvalLabel(16)], "bus");  // rigid
  EXPECT_EQ(lidarseg::kEvalNames[lidarseg::toEvalLabel(6)], "pedestrian");  // police officer
  EXPECT_EQ(lidarseg::toEvalLabel(5), 0);   // personal mobility ignored
  EXPECT_EQ(lidarseg::toEvalLabel(29), 0);  // static.other ignored
  EXPECT_EQ(lidarseg::toEvalLabel(31), 0);  // ego ignored
  EXPECT_EQ(lidarseg::kEvalNames[lidarseg::toEvalLabel(30)], "vegetation");
  int used = 0;
  for (int i = 0; i < 32; ++i) used += lidarseg::toEvalLabel(static_cast<std::uint8_t>(i)) != 0;
  EXPECT_EQ(used, 20);  // 32 categories minus the 12 ignored
  EXPECT_EQ(*lidarsegEvalToOpenOcc(lidarseg::toEvalLabel(24)), openocc::kDriveableSurface);
}

TEST(ClassTables, DetectionClassesOfCategories) {
  EXPECT_EQ(*detectionClassOfCategory("vehicle.bus.bendy"), DetectionClass::Bus);
  EXPECT_EQ(*detectionClassOfCategory("human.pedestrian.construction_worker"), DetectionClass::Pedestrian);
  EXPECT_FALSE(detectionClassOfCategory("human.pedestrian.stroller"));
  EXPECT_FALSE(detectionClassOfCategory("vehicle.emergency.police"));
  EXPECT_EQ(toString(DetectionClass::TrafficCone), "traffic_cone");
  EXPECT_EQ(*openOccLabelOfCategory("flat.sidewalk"), openocc::kSidewalk);
  EXPECT_EQ(openocc::kNames[openOccLabelOf(DetectionClass::Barrier)], "barrier");
}

}  // namespace
}  // namespace occloop
