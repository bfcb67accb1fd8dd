#include "sim/pipeline/pipeline_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "core/config/yaml_config.hpp"

namespace occloop {

std::string rowLabel(const RowConfig& row) {
  std::string label = row.name;
  const NoiseModel& noise = row.pipeline.noise;
  if (noise.active() && label.find("noisy GT") == std::string::npos) label += " - noisy GT (" + noise.label() + ")";
  if (row.pipeline.targetsExpertEndpoint() && label.find("GT end point") == std::string::npos) {
    label += " - target: GT end point";
  }
  return label;
}

std::vector<std::string> rowLabels(const std::vector<RowConfig>& rows, const std::string& source) {
  std::vector<std::string> labels;
  for (const auto& row : rows) {
    labels.push_back(rowLabel(row));
    if (std::count(labels.begin(), labels.end(), labels.back()) > 1) {
      throw ConfigError(source + ": two rows are labelled '" + labels.back() + "'");
    }
  }
  return labels;
}

std::string sourceFileStamp(const PipelineConfig& pipeline) {
  const std::string& path = pipeline.source_options.path;
  if (path.empty() || !std::filesystem::is_regular_file(path)) return "";
  return fmt::format("\n{} {}", std::filesystem::file_size(path),
                     std::filesystem::last_write_time(path).time_since_epoch().count());
}

}  // namespace occloop
