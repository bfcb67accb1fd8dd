#include "sim/world/actor_shapes.hpp"

#include <cmath>
#include <stdexcept>

#include "core/classes/class_tables.hpp"
#include "sim/world/actor_types.hpp"

namespace occloop {

AnnotationPolicy annotationPolicyFromString(std::string_view name) {
  if (name == "body") return AnnotationPolicy::Body;
  if (name == "full_extent") return AnnotationPolicy::FullExtent;
  throw std::invalid_argument("unknown annotation policy '" + std::string(name) + "' (known: body, full_extent)");
}

const std::vector<std::string>& shapedVehicleTypes() {
  static const std::vector<std::string> kTypes = [] {
    std::vector<std::string> names;
    for (const auto& t : actorTypes()) names.push_back(t.name);
    return names;
  }();
  return kTypes;
}

namespace {

struct Kind {
  std::string category;
  std::uint8_t label, lidarseg;
};

// A part in the actor frame: x forward from the full extent's centre, z up from the ground.
struct LocalPart {
  double x0, x1, y_half, z0, z1;
  bool body = true;  // part of the body box
  float intensity = 50.f;
};

std::string shapeName(const ActorState& a) {
  for (const auto& t : shapedVehicleTypes()) {
    if (a.type_id == t) return t;
  }
  const std::string& c = a.vehicle_class;
  if (a.kind == ActorKind::Person || c == "pedestrian") return "pedestrian";
  if (c == "truck" || c == "delivery") return "truck";
  if (c == "bus" || c == "coach") return "bus";
  if (c == "trailer") return "trailer";
  if (c == "motorcycle" || c == "moped") return "motorcycle";
  if (c == "bicycle") return "bicycle";
  return "car";
}

}  // namespace

ActorShape actorShape(const ActorState& a) {
  using namespace openocc;
  const std::string name = shapeName(a);
  const double L = std::max(a.length, 0.3), W = std::max(a.width, 0.3);
  const double hl = 0.5 * L, hw = 0.5 * W;
  Kind kind{"vehicle.car", kCar, 17};
  std::vector<LocalPart> parts;
  if (name == "car") {
    parts = {{-hl, hl, hw, 0.15, 0.95, true, 60.f}, {-hl + 0.2 * L, hl - 0.3 * L, hw - 0.1, 0.95, 1.5, true, 40.f}};
  } else if (name == "truck") {
    kind = {"vehicle.truck", kTruck, 23};
    parts = {{hl - 2.2, hl, hw, 0.3, 3.0, true, 60.f}, {-hl, hl - 2.4, hw, 0.5, 3.4, true, 70.f}};
  } else if (name == "truck_pipes") {
    // A flatbed with pipes 3 m past its rear at 1.0-1.5 m: the body box is the cab and the bed.
    kind = {"vehicle.truck", kTruck, 23};
    const double p = 3.0, rear = -hl + p;
    parts = {{hl - 2.2, hl, hw, 0.3, 3.0, true, 60.f},
             {rear, hl - 2.4, hw, 0.6, 1.0, true, 70.f},
             {-hl, rear + 4.0, 0.35, 1.0, 1.5, false, 110.f}};
  } else if (name == "construction_crane") {
    // A crane lorry with its boom lowered to 1.3-1.7 m, 3.5 m ahead of the cab.
    kind = {"vehicle.construction", kConstructionVehicle, 18};
    const double b = 3.5, front = hl - b;
    parts = {{-hl, front, hw, 0.4, 3.2, true, 60.f}, {front - 1.0, hl, 0.3, 1.3, 1.7, false, 90.f}};
  } else if (name == "bus") {
    kind = {"vehicle.bus.rigid", kBus, 16};
    parts = {{-hl, hl, hw, 0.3, 3.2, true, 60.f}};
  } else if (name == "trailer") {
    kind = {"vehicle.trailer", kTrailer, 22};
    parts = {{-hl, hl - 1.0, hw, 0.5, 3.6, true, 70.f}, {hl - 1.0, hl, 0.15, 0.5, 0.8, true, 70.f}};
  } else if (name == "trailer_overhang") {
    // A trailer whose load hangs 1.5 m past its rear at 1.0-2.2 m.
    kind = {"vehicle.trailer", kTrailer, 22};
    const double o = 1.5, rear = -hl + o;
    parts = {{rear, hl - 1.0, hw, 0.5, 1.0, true, 70.f},
             {hl - 1.0, hl, 0.15, 0.5, 0.8, true, 70.f},
             {-hl, rear + 3.0, hw - 0.2, 1.0, 2.2, false, 100.f}};
  } else if (name == "motorcycle") {
    kind = {"vehicle.motorcycle", kMotorcycle, 21};
    parts = {{-hl, hl, hw, 0.2, 1.4, true, 50.f}};
  } else if (name == "bicycle") {
    kind = {"vehicle.bicycle", kBicycle, 14};
    parts = {{-hl, hl, std::min(hw, 0.35), 0.0, 1.7, true, 40.f}};
  } else {  // pedestrian
    kind = {"human.pedestrian.adult", kPedestrian, 2};
    const double r = std::max(0.3, 0.5 * std::max(L, W));
    parts = {{-r, r, r, 0.0, std::max(a.height, 1.7), true, 35.f}};
  }

  ActorShape s;
  s.id = a.id;
  s.category = kind.category;
  s.velocity = Eigen::Vector3d(std::cos(a.yaw), std::sin(a.yaw), 0.0) * a.speed;
  const Eigen::Quaterniond q = quaternionFromYaw(a.yaw);
  const Eigen::Vector3d base(a.center.x(), a.center.y(), 0.0);  // actors stand on the flat ground
  double bx0 = 1e30, bx1 = -1e30, by = 0, bz0 = 1e30, bz1 = -1e30;
  double fx0 = 1e30, fx1 = -1e30, fy = 0, fz0 = 1e30, fz1 = -1e30;
  for (const LocalPart& lp : parts) {
    Box3D b;
    b.center = base + q * Eigen::Vector3d(0.5 * (lp.x0 + lp.x1), 0.0, 0.5 * (lp.z0 + lp.z1));
    b.size = Eigen::Vector3d(lp.x1 - lp.x0, 2 * lp.y_half, lp.z1 - lp.z0);
    b.rotation = q;
    b.category = kind.category;
    s.parts.push_back({b, kind.label, kind.lidarseg, lp.intensity});
    fx0 = std::min(fx0, lp.x0), fx1 = std::max(fx1, lp.x1), fy = std::max(fy, lp.y_half);
    fz0 = std::min(fz0, lp.z0), fz1 = std::max(fz1, lp.z1);
    if (lp.body) {
      bx0 = std::min(bx0, lp.x0), bx1 = std::max(bx1, lp.x1), by = std::max(by, lp.y_half);
      bz0 = std::min(bz0, 0.0), bz1 = std::max(bz1, lp.z1);
    } else {
      s.irregular = true;
    }
  }
  fz0 = 0.0;  // annotation boxes reach the ground
  auto box = [&](double x0, double x1, double yh, double z0, double z1) {
    Box3D b;
    b.center = base + q * Eigen::Vector3d(0.5 * (x0 + x1), 0.0, 0.5 * (z0 + z1));
    b.size = Eigen::Vector3d(x1 - x0, 2 * yh, z1 - z0);
    b.rotation = q;
    b.category = kind.category;
    b.velocity = s.velocity;
    b.instance = a.id;
    return b;
  };
  s.body = box(bx0, bx1, by, bz0, bz1);
  s.full_extent = box(fx0, fx1, fy, fz0, fz1);
  return s;
}

}  // namespace occloop
