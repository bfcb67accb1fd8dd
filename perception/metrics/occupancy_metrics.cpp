#include "perception/metrics/occupancy_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace occloop {

ClassScheme sscConventionScheme(const std::string& convention) {
  if (convention == "openocc") return ClassScheme::OpenOcc;
  if (convention == "occ3d") return ClassScheme::Occ3D;
  throw std::invalid_argument("unknown occupancy metric convention '" + convention +
                              "' (known: openocc, occ3d)");
}

OccupancyConfusion::OccupancyConfusion(ClassScheme scheme)
    : scheme_(scheme), n_(numLabels(scheme)), matrix_(static_cast<std::size_t>(n_ * n_), 0) {}

OccupancyConfusion& OccupancyConfusion::operator+=(const OccupancyConfusion& other) {
  if (other.scheme_ != scheme_) throw std::invalid_argument("OccupancyConfusion: cannot add matrices of two class schemes");
  for (std::size_t i = 0; i < matrix_.size(); ++i) matrix_[i] += other.matrix_[i];
  counted_ += other.counted_;
  return *this;
}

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
    if (g[i] >= n_ || p[i] >= n_)
      throw std::out_of_range("OccupancyConfusion: label outside the class table");
    ++matrix_[static_cast<std::size_t>(g[i]) * n_ + p[i]];
    ++counted_;
  }
}

void OccupancyConfusion::requireConvention(const std::string& convention) const {
  if (sscConventionScheme(convention) != scheme_) {
    throw std::invalid_argument("the " + convention + " convention needs " + convention + " labels, not " +
                                std::string(toString(scheme_)));
  }
}

double OccupancyConfusion::iou(int label, const std::string& convention) const {
  requireConvention(convention);
  std::int64_t tp = count(label, label), fp = 0, fn = 0;
  for (int k = 0; k < n_; ++k) {
    if (k == label) continue;
    fp += count(k, label);
    fn += count(label, k);
  }
  const double denom = static_cast<double>(tp + fp + fn);
  if (scheme_ == ClassScheme::OpenOcc) return static_cast<double>(tp) / (denom + kOpenOccEpsilon);
  return denom == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(tp) / denom;
}

std::vector<int> OccupancyConfusion::averagedLabels(const std::string& convention) const {
  requireConvention(convention);
  std::vector<int> labels;
  for (int l = 0; l < n_ - 1; ++l) labels.push_back(l);  // every label but free, the last
  return labels;
}

double OccupancyConfusion::meanOf(const std::vector<int>& labels, const std::string& convention) const {
  double sum = 0.0;
  int n = 0;
  for (int l : labels) {
    const double v = iou(l, convention);
    if (std::isnan(v)) continue;  // occ3d's nanmean; openocc's IoUs are never NaN
    sum += v;
    ++n;
  }
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / n;
}

double OccupancyConfusion::meanIoU(const std::string& convention) const {
  return meanOf(averagedLabels(convention), convention);
}

double OccupancyConfusion::foregroundMeanIoU(const std::string& convention) const {
  requireConvention(convention);
  const int first = scheme_ == ClassScheme::OpenOcc ? 0 : 1;  // Occ3D's 0 is "others"
  std::vector<int> labels;
  for (int l = first; l < first + openocc::kFirstBackground; ++l) labels.push_back(l);
  return meanOf(labels, convention);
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
  return tp == 0 ? 0.0 : static_cast<double>(tp) / static_cast<double>(tp + fp + fn);
}

double OccupancyConfusion::relativeDensity() const {
  const int free = freeLabel(scheme_);
  std::int64_t pred = 0, gt = 0;
  for (int g = 0; g < n_; ++g) {
    for (int p = 0; p < n_; ++p) {
      pred += p != free ? count(g, p) : 0;
      gt += g != free ? count(g, p) : 0;
    }
  }
  return gt == 0 ? std::numeric_limits<double>::quiet_NaN() : double(pred) / double(gt);
}

}  // namespace occloop
