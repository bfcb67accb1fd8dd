#pragma once
// Class tables of the field (reference.md sections 1-2) and the conversions between them.
//
// OpenOcc (v1 and v2): 16 semantic classes + free (16). Occ3D-nuScenes: 17 + free (17), with
// 0 = "others", which has no OpenOcc class. nuScenes lidarseg: the 32 category indices, mapped
// to the 16 evaluation classes (the Occ3D order without "others"; 0 = ignored).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace occloop {

enum class ClassScheme { OpenOcc, Occ3D };
std::string_view toString(ClassScheme scheme);
ClassScheme classSchemeFromString(std::string_view name);  // "openocc" | "occ3d"; throws otherwise

namespace openocc {
inline constexpr int kNumLabels = 17;  // 16 classes + free
inline constexpr std::uint8_t kFree = 16;
inline constexpr std::uint8_t kFirstBackground = 10;  // 0-9 foreground, 10-15 background
inline constexpr std::uint8_t kDriveableSurface = 10, kOtherFlat = 11, kSidewalk = 12, kTerrain = 13,
                              kManmade = 14, kVegetation = 15;
inline constexpr std::uint8_t kCar = 0, kTruck = 1, kTrailer = 2, kBus = 3, kConstructionVehicle = 4,
                              kBicycle = 5, kMotorcycle = 6, kPedestrian = 7, kTrafficCone = 8, kBarrier = 9;
extern const std::array<std::string_view, kNumLabels> kNames;
inline bool isForeground(std::uint8_t label) { return label < kFirstBackground; }
// RGB colours of the OccNet paper's figures; free is white.
extern const std::array<std::array<std::uint8_t, 3>, kNumLabels> kColors;
}  // namespace openocc

namespace occ3d {
inline constexpr int kNumLabels = 18;  // others + 16 classes + free
inline constexpr std::uint8_t kOthers = 0;
inline constexpr std::uint8_t kFree = 17;
extern const std::array<std::string_view, kNumLabels> kNames;
}  // namespace occ3d

namespace lidarseg {
inline constexpr int kNumCategories = 32;
// nuScenes category names in `category.index` order (alphabetical, as in category.json).
extern const std::array<std::string_view, kNumCategories> kCategoryNames;
// The 16 evaluation classes; index 0 is "ignore".
inline constexpr int kNumEvalLabels = 17;
extern const std::array<std::string_view, kNumEvalLabels> kEvalNames;
// category.index -> evaluation label (0 = ignored).
std::uint8_t toEvalLabel(std::uint8_t category_index);
}  // namespace lidarseg

// The ten nuScenes detection classes, in the order of reference.md.
enum class DetectionClass : std::uint8_t {
  Car,
  Truck,
  Trailer,
  Bus,
  ConstructionVehicle,
  Bicycle,
  Motorcycle,
  Pedestrian,
  TrafficCone,
  Barrier
};
inline constexpr int kNumDetectionClasses = 10;
std::string_view toString(DetectionClass c);
// The class of a detection name ("car", ...); nullopt for another name.
std::optional<DetectionClass> detectionClassNamed(std::string_view name);
// The nuScenes category a detection of the class stands for in a scene estimate (the class's
// first category: vehicle.bus.rigid for bus, human.pedestrian.adult for pedestrian).
std::string_view categoryOfDetectionClass(DetectionClass c);
// The devkit's category_to_detection_name: nullopt for categories that are not evaluated.
std::optional<DetectionClass> detectionClassOfCategory(std::string_view category);
// The OpenOcc label of a detection class (the first ten OpenOcc classes are the detection classes).
std::uint8_t openOccLabelOf(DetectionClass c);
// The OpenOcc label of a nuScenes category name; nullopt where none fits (ego, noise, animal...).
std::optional<std::uint8_t> openOccLabelOfCategory(std::string_view category);

// Label conversions by class name. Occ3D "others" has no OpenOcc class: it maps to free and
// occ3dToOpenOcc reports it through the optional's absence.
std::optional<std::uint8_t> occ3dToOpenOcc(std::uint8_t occ3d_label);
std::uint8_t openOccToOcc3d(std::uint8_t openocc_label);
// lidarseg evaluation label (1-16) -> OpenOcc label; 0 (ignored) -> nullopt.
std::optional<std::uint8_t> lidarsegEvalToOpenOcc(std::uint8_t eval_label);

// ST-P3's BEV segmentation classes of a nuScenes category name: "vehicle.*" and
// "human.pedestrian.*".
bool isVehicleCategory(std::string_view category);
bool isPedestrianCategory(std::string_view category);

// Number of labels (classes + free) and the free label of a scheme.
int numLabels(ClassScheme scheme);
std::uint8_t freeLabel(ClassScheme scheme);
// Whether a label of the scheme is one of the ten object classes (OpenOcc 0-9, Occ3D 1-10).
bool isForegroundLabel(ClassScheme scheme, std::uint8_t label);
std::string_view labelName(ClassScheme scheme, std::uint8_t label);

}  // namespace occloop
