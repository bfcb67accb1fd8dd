#include "planning/costs/cost_volume.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace occloop {

int CostVolume::cellOf(double x, double y) const {
  const double size = grid.resolution * downsample;
  // Truncation towards zero, then clipping: equal to floor-and-clip, since both clip what lies
  // below the origin to cell 0.
  const auto index = [size](double p, double origin, int n) {
    const double f = std::clamp((p - origin) / size, 0.0, static_cast<double>(n - 1));
    return static_cast<int>(f);
  };
  return index(y, grid.min_y, rows()) * cols() + index(x, grid.min_x, cols());
}

void CostVolume::validate() const {
  if (downsample < 1 || grid.nx % downsample != 0 || grid.ny % downsample != 0) {
    throw std::invalid_argument("cost volume: the grid (" + std::to_string(grid.nx) + " x " + std::to_string(grid.ny) +
                                ") is not divisible by the downsample factor " + std::to_string(downsample));
  }
  const std::size_t expected = static_cast<std::size_t>(steps) * rows() * cols();
  if (steps < 1 || values.size() != expected) {
    throw std::invalid_argument("cost volume: " + std::to_string(values.size()) + " values for " + std::to_string(steps) +
                                " maps of " + std::to_string(rows()) + " x " + std::to_string(cols()));
  }
}

Registry<CostVolumeModelFactory>& costVolumeModelRegistry() {
  static Registry<CostVolumeModelFactory> registry("cost volume model");
  return registry;
}

std::vector<std::string> costVolumeModelNames() {
  std::vector<std::string> names = costVolumeModelRegistry().names();
  names.insert(names.begin(), "none");
  return names;
}

std::unique_ptr<CostVolumeModel> makeCostVolumeModel(const CostVolumeSpec& spec) {
  if (spec.name == "none") return nullptr;
  return costVolumeModelRegistry().get(spec.name)(spec);
}

}  // namespace occloop
