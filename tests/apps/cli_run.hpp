#pragma once
// Runs the occloop binary of the build (OCCLOOP_BINARY) as a user would, for the CLI tests.

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace occloop::testing {

struct CliRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

// `args` after the binary's path; in `cwd` when given (experiments name files relative to the
// project root), with SUMO_HOME set as the project's scripts set it.
inline CliRun occloop(const std::string& args, const std::filesystem::path& cwd = {}) {
  const std::string cd = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  const std::string cmd = cd + "SUMO_HOME=/usr/share/sumo " + std::string(OCCLOOP_BINARY) + " " + args + " 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

}  // namespace occloop::testing
