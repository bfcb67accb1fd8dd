#include "sim/pipeline/row_pairs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "core/config/yaml_config.hpp"

namespace occloop {

void checkPairs(const std::vector<RowPair>& configured, const std::vector<std::string>& labels, const std::string& source) {
  const auto check = [&](const std::string& label) {
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) {
      throw ConfigError(fmt::format("{}: key 'paired': '{}' is no row's label (rows: {})", source, label,
                                    fmt::join(labels, ", ")));
    }
  };
  for (const RowPair& p : configured) {
    check(p.row);
    check(p.versus);
    if (p.row == p.versus) throw ConfigError(fmt::format("{}: key 'paired': '{}' against itself", source, p.row));
  }
}

std::vector<RowPair> pairsAmong(const std::vector<RowPair>& configured, const std::vector<std::string>& labels) {
  const auto ran = [&](const std::string& label) { return std::find(labels.begin(), labels.end(), label) != labels.end(); };
  std::vector<RowPair> pairs;
  for (const RowPair& p : configured) {
    if (ran(p.row) && ran(p.versus)) pairs.push_back(p);
  }
  return pairs;
}

std::vector<RowPair> reportedPairs(const std::vector<RowPair>& configured, const std::vector<std::string>& labels) {
  if (!configured.empty()) return pairsAmong(configured, labels);
  std::vector<RowPair> pairs;
  for (std::size_t r = 1; r < labels.size(); ++r) pairs.push_back({labels[r], labels.front()});
  return pairs;
}

}  // namespace occloop
