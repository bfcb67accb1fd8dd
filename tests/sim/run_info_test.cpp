// run_info.yaml: what made a results folder.

#include "sim/pipeline/run_info.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(RunInfo, RecordsCommitBuildAndVersions) {
  const RunInfo info = buildRunInfo();
  EXPECT_TRUE(info.git_commit == "unknown" || info.git_commit.size() == 40u) << info.git_commit;
  EXPECT_FALSE(info.build_type.empty());
  EXPECT_NE(info.compiler.find("GNU"), std::string::npos) << info.compiler;
  EXPECT_FALSE(info.libtorch_version.empty());
  EXPECT_FALSE(info.sumo_version.empty());
  testing::TempDir dir;
  writeRunInfo(dir / "out", "openloop");
  const YAML::Node node = parseYamlFile(dir / "out" / "run_info.yaml");
  EXPECT_EQ(node["git_commit"].as<std::string>(), info.git_commit);
  EXPECT_EQ(node["command"].as<std::string>(), "openloop");
  for (const char* key : {"occloop_version", "git_dirty", "build_type", "compiler", "sumo_version", "libtorch_version"}) {
    EXPECT_TRUE(node[key].IsDefined()) << key;
  }
}

}  // namespace
}  // namespace occloop
