#include "sim/pipeline/bootstrap.hpp"

#include <algorithm>
#include <limits>

#include "core/math/random.hpp"

namespace occloop {

IntervalEstimate bootstrapMean(const std::map<std::string, std::vector<double>>& by_group, int resamples,
                               std::uint64_t seed) {
  std::vector<const std::vector<double>*> groups;
  double sum = 0;
  std::size_t count = 0;
  for (const auto& [name, values] : by_group) {
    groups.push_back(&values);
    for (double x : values) sum += x;  // in group order, value order: the same sum in every run
    count += values.size();
  }
  if (count == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, {nan, nan}};
  }
  const double mean = sum / count;
  if (groups.size() < 2 || resamples <= 0) return {mean, {mean, mean}};
  Random rng(seed);
  std::vector<double> means;
  means.reserve(resamples);
  for (int b = 0; b < resamples; ++b) {
    double s = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const auto* g = groups[rng.next() % groups.size()];
      for (double x : *g) s += x;
      n += g->size();
    }
    means.push_back(n ? s / n : 0.0);
  }
  std::sort(means.begin(), means.end());
  const auto at = [&](double q) { return means[static_cast<std::size_t>(q * (resamples - 1))]; };
  return {mean, {at(0.025), at(0.975)}};
}

}  // namespace occloop
