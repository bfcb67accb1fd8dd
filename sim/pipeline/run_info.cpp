#include "sim/pipeline/run_info.hpp"

#include <yaml-cpp/yaml.h>

#include "core/config/yaml_config.hpp"
#include "sim/pipeline/build_info.hpp"  // generated at build time

namespace occloop {

RunInfo buildRunInfo() {
  RunInfo info;
  info.occloop_version = build_info::kOccloopVersion;
  info.git_commit = build_info::gitCommit();
  info.git_dirty = build_info::gitDirty();
  info.build_type = build_info::kBuildType;
  info.compiler = build_info::kCompiler;
  info.sumo_version = build_info::kSumoVersion;
  info.libtorch_version = build_info::kTorchVersion;
  return info;
}

void writeRunInfo(const std::filesystem::path& out, const std::string& command) {
  const RunInfo info = buildRunInfo();
  YAML::Node node(YAML::NodeType::Map);
  node["occloop_version"] = info.occloop_version;
  node["git_commit"] = info.git_commit;
  node["git_dirty"] = info.git_dirty;
  node["build_type"] = info.build_type;
  node["compiler"] = info.compiler;
  node["sumo_version"] = info.sumo_version;
  node["libtorch_version"] = info.libtorch_version;
  if (!command.empty()) node["command"] = command;
  std::filesystem::create_directories(out);
  saveYamlFile(node, out / "run_info.yaml");
}

}  // namespace occloop
