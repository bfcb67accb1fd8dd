#include "core/classes/class_tables.hpp"

#include <stdexcept>
#include <string>

namespace occloop {

std::string_view toString(ClassScheme scheme) { return scheme == ClassScheme::OpenOcc ? "openocc" : "occ3d"; }

ClassScheme classSchemeFromString(std::string_view name) {
  if (name == "openocc") return ClassScheme::OpenOcc;
  if (name == "occ3d") return ClassScheme::Occ3D;
  throw std::invalid_argument("unknown class scheme '" + std::string(name) + "' (known: openocc, occ3d)");
}

namespace openocc {
const std::array<std::string_view, kNumLabels> kNames = {
    "car",       "truck",    "trailer",      "bus",           "construction_vehicle", "bicycle",
    "motorcycle", "pedestrian", "traffic_cone", "barrier",     "driveable_surface",    "other_flat",
    "sidewalk",  "terrain",  "manmade",      "vegetation",    "free"};
const std::array<std::array<std::uint8_t, 3>, kNumLabels> kColors = {{{255, 158, 0},
                                                                      {255, 99, 71},
                                                                      {255, 140, 0},
                                                                      {255, 69, 0},
                                                                      {233, 150, 70},
                                                                      {220, 20, 60},
                                                                      {255, 61, 99},
                                                                      {0, 0, 230},
                                                                      {47, 79, 79},
                                                                      {112, 128, 144},
                                                                      {0, 207, 191},
                                                                      {175, 0, 75},
                                                                      {75, 0, 75},
                                                                      {112, 180, 60},
                                                                      {222, 184, 135},
                                                                      {0, 175, 0},
                                                                      {255, 255, 255}}};
}  // namespace openocc

namespace occ3d {
const std::array<std::string_view, kNumLabels> kNames = {
    "others",     "barrier",    "bicycle",    "bus",          "car",        "construction_vehicle",
    "motorcycle", "pedestrian", "traffic_cone", "trailer",    "truck",      "driveable_surface",
    "other_flat", "sidewalk",   "terrain",    "manmade",      "vegetation", "free"};
}  // namespace occ3d

namespace lidarseg {
const std::array<std::string_view, kNumCategories> kCategoryNames = {
    "noise",
    "animal",
    "human.pedestrian.adult",
    "human.pedestrian.child",
    "human.pedestrian.construction_worker",
    "human.pedestrian.personal_mobility",
    "human.pedestrian.police_officer",
    "human.pedestrian.stroller",
    "human.pedestrian.wheelchair",
    "movable_object.barrier",
    "movable_object.debris",
    "movable_object.pushable_pullable",
    "movable_object.trafficcone",
    "static_object.bicycle_rack",
    "vehicle.bicycle",
    "vehicle.bus.bendy",
    "vehicle.bus.rigid",
    "vehicle.car",
    "vehicle.construction",
    "vehicle.emergency.ambulance",
    "vehicle.emergency.police",
    "vehicle.motorcycle",
    "vehicle.trailer",
    "vehicle.truck",
    "flat.driveable_surface",
    "flat.other",
    "flat.sidewalk",
    "flat.terrain",
    "static.manmade",
    "static.other",
    "static.vegetation",
    "vehicle.ego"};
const std::array<std::string_view, kNumEvalLabels> kEvalNames = {
    "ignore",     "barrier",    "bicycle",      "bus",     "car",     "construction_vehicle",
    "motorcycle", "pedestrian", "traffic_cone", "trailer", "truck",   "driveable_surface",
    "other_flat", "sidewalk",   "terrain",      "manmade", "vegetation"};

std::uint8_t toEvalLabel(std::uint8_t category_index) {
  // Index by category.index; 0 = ignored (noise, animal, personal_mobility, stroller, wheelchair,
  // debris, pushable_pullable, bicycle_rack, ambulance, police, static.other, ego).
  static const std::array<std::uint8_t, kNumCategories> kMap = {
      0, 0, 7, 7, 7, 0, 7, 0, 0, 1, 0, 0, 8, 0, 2, 3, 3, 4, 5, 0, 0, 6, 9, 10, 11, 12, 13, 14, 15, 0, 16, 0};
  if (category_index >= kNumCategories) {
    throw std::out_of_range("lidarseg category index " + std::to_string(category_index) + " is not in 0..31");
  }
  return kMap[category_index];
}
}  // namespace lidarseg

namespace {
constexpr std::array<std::string_view, kNumDetectionClasses> kDetectionNames = {
    "car", "truck", "trailer", "bus", "construction_vehicle", "bicycle", "motorcycle", "pedestrian",
    "traffic_cone", "barrier"};

template <std::size_t N>
std::optional<std::uint8_t> indexOfName(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<std::uint8_t>(i);
  }
  return std::nullopt;
}
}  // namespace

std::string_view toString(DetectionClass c) { return kDetectionNames[static_cast<int>(c)]; }

std::optional<DetectionClass> detectionClassNamed(std::string_view name) {
  const auto i = indexOfName(kDetectionNames, name);
  if (!i) return std::nullopt;
  return static_cast<DetectionClass>(*i);
}

std::string_view categoryOfDetectionClass(DetectionClass c) {
  static constexpr std::array<std::string_view, kNumDetectionClasses> kCategories = {
      "vehicle.car",     "vehicle.truck",      "vehicle.trailer",        "vehicle.bus.rigid",          "vehicle.construction",
      "vehicle.bicycle", "vehicle.motorcycle", "human.pedestrian.adult", "movable_object.trafficcone", "movable_object.barrier"};
  return kCategories[static_cast<int>(c)];
}

std::optional<DetectionClass> detectionClassOfCategory(std::string_view cat) {
  using D = DetectionClass;
  if (cat == "movable_object.barrier") return D::Barrier;
  if (cat == "vehicle.bicycle") return D::Bicycle;
  if (cat == "vehicle.bus.bendy" || cat == "vehicle.bus.rigid") return D::Bus;
  if (cat == "vehicle.car") return D::Car;
  if (cat == "vehicle.construction") return D::ConstructionVehicle;
  if (cat == "vehicle.motorcycle") return D::Motorcycle;
  if (cat == "human.pedestrian.adult" || cat == "human.pedestrian.child" ||
      cat == "human.pedestrian.construction_worker" || cat == "human.pedestrian.police_officer") {
    return D::Pedestrian;
  }
  if (cat == "movable_object.trafficcone") return D::TrafficCone;
  if (cat == "vehicle.trailer") return D::Trailer;
  if (cat == "vehicle.truck") return D::Truck;
  return std::nullopt;
}

std::uint8_t openOccLabelOf(DetectionClass c) { return static_cast<std::uint8_t>(c); }

std::optional<std::uint8_t> openOccLabelOfCategory(std::string_view category) {
  if (auto d = detectionClassOfCategory(category)) return openOccLabelOf(*d);
  if (auto index = indexOfName(lidarseg::kCategoryNames, category)) {
    return lidarsegEvalToOpenOcc(lidarseg::toEvalLabel(*index));
  }
  return std::nullopt;
}

std::optional<std::uint8_t> occ3dToOpenOcc(std::uint8_t label) {
  if (label >= occ3d::kNumLabels) {
    throw std::out_of_range("Occ3D label " + std::to_string(label) + " is not in 0..17");
  }
  if (label == occ3d::kOthers) return std::nullopt;
  return indexOfName(openocc::kNames, occ3d::kNames[label]);
}

std::uint8_t openOccToOcc3d(std::uint8_t label) {
  if (label >= openocc::kNumLabels) {
    throw std::out_of_range("OpenOcc label " + std::to_string(label) + " is not in 0..16");
  }
  return *indexOfName(occ3d::kNames, openocc::kNames[label]);
}

std::optional<std::uint8_t> lidarsegEvalToOpenOcc(std::uint8_t eval_label) {
  if (eval_label == 0 || eval_label >= lidarseg::kNumEvalLabels) return std::nullopt;
  return indexOfName(openocc::kNames, lidarseg::kEvalNames[eval_label]);
}

bool isForegroundLabel(ClassScheme scheme, std::uint8_t label) {
  const int first = scheme == ClassScheme::OpenOcc ? 0 : 1;  // Occ3D's 0 is "others"
  return label >= first && label < first + openocc::kFirstBackground;
}

int numLabels(ClassScheme scheme) {
  return scheme == ClassScheme::OpenOcc ? openocc::kNumLabels : occ3d::kNumLabels;
}

std::uint8_t freeLabel(ClassScheme scheme) {
  return scheme == ClassScheme::OpenOcc ? openocc::kFree : occ3d::kFree;
}

std::string_view labelName(ClassScheme scheme, std::uint8_t label) {
  if (label >= numLabels(scheme)) return "invalid";
  return scheme == ClassScheme::OpenOcc ? openocc::kNames[label] : occ3d::kNames[label];
}

bool isVehicleCategory(std::string_view category) { return category.rfind("vehicle.", 0) == 0; }
bool isPedestrianCategory(std::string_view category) { return category.rfind("human.pedestrian.", 0) == 0; }

}  // namespace occloop
