// The ego vehicle file, compiled in: one home for the ego's numbers.

#include "core/vehicle/vehicle_params.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(VehicleParams, TheBuiltInEgoIsTheNuScenesCar) {
  const VehicleParams& v = egoVehicle();
  EXPECT_DOUBLE_EQ(v.length, 4.084);  // ST-P3's ego box (reference.md section 5)
  EXPECT_DOUBLE_EQ(v.width, 1.85);
  EXPECT_DOUBLE_EQ(v.wheelbase, 2.588);
  EXPECT_DOUBLE_EQ(v.center_ahead_of_rear_axle, 1.44);
  EXPECT_GT(v.max_steering_angle, 0.3);
  EXPECT_GT(v.max_steering_rate, 0.0);
  // The compiled-in text is the file in configs/ (a rebuild picks up an edit).
  EXPECT_EQ(std::string(egoVehicleYaml()), testing::readText(testing::projectRoot() / "configs/vehicle/nuscenes_ego.yaml"));
}

TEST(VehicleParams, AVehicleFileIsCheckedWhole) {
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<VehicleParams>("length: 4.0\nwidth: 1.8\n", "car.yaml"), ConfigError,
                            "car.yaml", "missing required key 'height'");
  auto v = egoVehicle();
  v.wheelbase = -1;
  OCCLOOP_EXPECT_THROW_WITH(v.validate("car.yaml"), ConfigError, "car.yaml", "wheelbase");
}

struct NamedChoice {
  std::string part = "a";
  template <class A>
  void visit(A& a) {
    a.named("part", part, "widget", {"a", "b"});
  }
};

TEST(YamlConfig, NamedChoicesListTheRegistry) {
  EXPECT_EQ(loadYamlString<NamedChoice>("part: b\n").part, "b");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<NamedChoice>("\npart: c\n", "w.yaml"), ConfigError, "w.yaml:2",
                            "unknown widget 'c' (known: a, b)");
}

}  // namespace
}  // namespace occloop
