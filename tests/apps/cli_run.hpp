#pragma once
// Runs the occloop binary of the build (OCCLOOP_BINARY) as a user would, for the CLI tests.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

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

// Starts `args` as occloop() does, in the background with its output into `log`; returns its pid
// (the program's own: the shell execs it), for a test to signal and reap with finishOccloop.
inline pid_t startOccloop(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = "exec env SUMO_HOME=/usr/share/sumo " + std::string(OCCLOOP_BINARY) + " " + args + " > '" +
                          log.string() + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits for a process startOccloop started; its raw wait status.
inline int finishOccloop(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace occloop::testing
