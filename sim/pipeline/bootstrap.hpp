#pragma once
// Means with 95% bootstrap intervals over groups (scenes, scenarios): the groups are resampled
// with replacement, so samples of one scene, which are not independent, move together.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace occloop {

struct IntervalEstimate {
  double mean = 0.0;
  std::array<double, 2> ci{};  // 2.5 % and 97.5 % quantiles of the resampled means
};

// The mean of every value, and its interval from `resamples` draws of the groups seeded by `seed`.
// No values: NaN (e.g. results written before a metric existed); fewer than two groups or no
// resamples: the interval is the mean itself.
IntervalEstimate bootstrapMean(const std::map<std::string, std::vector<double>>& by_group, int resamples,
                               std::uint64_t seed);

}  // namespace occloop
