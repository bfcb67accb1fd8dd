#include "perception/metrics/irregular_objects.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace occloop {

OccupancyVolume voxelizeBoxes(const std::vector<DetectionBox>& boxes, const SE3& volume_from_global,
                              const VoxelGridSpec& spec, VolumeFrame frame, double min_score) {
  OccupancyVolume volume(spec, frame, ClassScheme::OpenOcc);
  for (const DetectionBox& d : boxes) {
    if (d.score >= 0.0 && d.score < min_score) continue;
    Box3D box;
    box.center = d.translation;
    box.size = {d.size_wlh.y(), d.size_wlh.x(), d.size_wlh.z()};
    box.rotation = d.rotation;
    const Box3D local = box.transformed(volume_from_global);
    const auto corners = local.corners();
    const Eigen::Vector3i lo = spec.floorIndex(corners.rowwise().minCoeff()).cwiseMax(0);
    const Eigen::Vector3i hi = spec.floorIndex(corners.rowwise().maxCoeff()).cwiseMin(spec.dims - Eigen::Vector3i::Ones());
    const std::uint8_t label = openOccLabelOf(d.name);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          if (local.contains(spec.centerOf({x, y, z}))) volume.setLabel(x, y, z, label);
        }
      }
    }
  }
  return volume;
}

IrregularObjectScores irregularObjectScores(const OccupancyConfusion& confusion, const std::string& convention) {
  IrregularObjectScores s;
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < kIrregularClasses.size(); ++k) {
    const std::uint8_t label =
        confusion.scheme() == ClassScheme::OpenOcc ? kIrregularClasses[k] : openOccToOcc3d(kIrregularClasses[k]);
    s.iou[k] = confusion.iou(label, convention);
    if (!std::isnan(s.iou[k])) {
      sum += s.iou[k];
      ++n;
    }
  }
  s.miou = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  s.car = confusion.iou(confusion.scheme() == ClassScheme::OpenOcc ? openocc::kCar : openOccToOcc3d(openocc::kCar), convention);
  return s;
}

}  // namespace occloop
