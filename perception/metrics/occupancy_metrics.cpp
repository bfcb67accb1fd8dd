#include "perception/metrics/occupancy_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace occloop {

OccupancyConfusion::OccupancyConfusion(ClassScheme scheme)
    : scheme_(scheme), n_(numLabels(scheme)), matrix_(static_cast<std::size_t>(n_ * n_), 0) {}

void OccupancyConfusion::add(const OccupancyVolume& pred, const OccupancyVolume& gt, bool use_camera_mask) {
  if (pred.scheme() != scheme_ || gt.scheme() != scheme_) {
    throw std::invalid_argument("OccupancyConfusion: volumes must use the " + std::string(toString(scheme_)) +
                                " class scheme");
  }
  if (!pred.spec().sameGrid(gt.spec())) {
    throw std::invalid_argument("OccupancyConfusion: prediction grid " + pred.spec().describe() +
                                " differs from ground-truth grid " + gt.spec().describe());
  }
  const bool masked = use_camera_mask && gt.hasCameraMask();
  const auto& p = pred.labels();
  const auto& g = gt.labels();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (masked && !gt.cameraMask()[i]) continue;
    if (g[i] >= n_ || p[i] >= n_) throw std::out_of_range("OccupancyConfusion: label outside the class table");
    ++matrix_[static_cast<std::size_t>(g[i]) * n_ + p[i]];
    ++counted_;
  }
}

double OccupancyConfusion::iou(int label) const {
  std::int64_t tp = count(label, label), fp = 0, fn = 0;
  for (int k = 0; k < n_; ++k) {
    if (k == label) continue;
    fp += count(k, label);
    fn += count(label, k);
  }
  const std::int64_t denom = tp + fp + fn;
  return denom == 0 ? std::numeric_limits<double>::quiet_NaN() : double(tp) / double(denom);
}

double OccupancyConfusion::meanIoU(const std::string& convention) const {
  int first = 0, last = 0;  // inclusive range of labels averaged
  if (convention == "openocc") {
    if (scheme_ != ClassScheme::OpenOcc) throw std::invalid_argument("the openocc mIoU needs OpenOcc labels");
    first = 0;
    last = 15;
  } else if (convention == "occ3d") {
    if (scheme_ != ClassScheme::Occ3D) throw std::invalid_argument("the occ3d mIoU needs Occ3D labels");
    first = 0;
    last = 16;
  } else {
    throw std::invalid_argument("unknown mIoU convention '" + convention + "' (known: openocc, occ3d)");
  }
  double sum = 0;
  int n = 0;
  for (int l = first; l <= last; ++l) {
    const double v = iou(l);
    if (!std::isnan(v)) {
      sum += v;
      ++n;
    }
  }
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / n;
}

double OccupancyConfusion::geometricIoU() const {
  const int free = freeLabel(scheme_);
  std::int64_t tp = 0, fp = 0, fn = 0;
  for (int g = 0; g < n_; ++g) {
    for (int p = 0; p < n_; ++p) {
      const std::int64_t c = count(g, p);
      const bool go = g != free, po = p != free;
      if (go && po) tp += c;
      if (!go && po) fp += c;
      if (go && !po) fn += c;
    }
  }
  const std::int64_t denom = tp + fp + fn;
  return denom == 0 ? std::numeric_limits<double>::quiet_NaN() : double(tp) / double(denom);
}

}  // namespace occloop
