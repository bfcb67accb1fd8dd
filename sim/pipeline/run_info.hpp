#pragma once
// What made a results folder: the git commit (and whether the tree had changes), the build type,
// the compiler and the versions of SUMO and libtorch the program was built with. Written as
// <out>/run_info.yaml beside config.resolved.yaml by every command that writes results.

#include <filesystem>
#include <string>

namespace occloop {

struct RunInfo {
  std::string occloop_version, git_commit, build_type, compiler, sumo_version, libtorch_version;
  bool git_dirty = false;
};

// The facts of this build (fixed at build time).
RunInfo buildRunInfo();
// Writes <out>/run_info.yaml (with the command line's subcommand when given).
void writeRunInfo(const std::filesystem::path& out, const std::string& command = "");

}  // namespace occloop
