#pragma once
// Child processes, a bounded number at a time (sweeps, and later scenario shards): each job is an
// argv whose stdout and stderr go to its own log file.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace occloop {

struct ChildJob {
  std::vector<std::string> argv;  // argv[0] is the program's path
  std::filesystem::path log;      // stdout + stderr
  // > 0: killed (its whole process group) after this many seconds. Such a job runs in a process
  // group of its own and dies with its parent.
  double timeout_s = 0;
};

struct ChildOutcome {
  bool ok = false;        // exit code 0
  int exit_code = -1;     // when it exited
  int signal = 0;         // when a signal ended it
  bool timed_out = false;
  double wall_s = 0;
  std::string describe() const;  // "exit code 3", "killed by signal 11 (Segmentation fault)", "timed out after 30 s"
};

// Runs `jobs`, at most `parallel` (>= 1) at once, and calls on_finish(index, succeeded) as each
// ends (exit code 0 is success). Returns how many failed. Throws std::runtime_error when a process
// cannot be started at all.
std::size_t runChildProcesses(const std::vector<ChildJob>& jobs, int parallel,
                              const std::function<void(std::size_t, bool)>& on_finish);
// The same, with how each ended.
std::size_t runChildProcesses(const std::vector<ChildJob>& jobs, int parallel,
                              const std::function<void(std::size_t, const ChildOutcome&)>& on_finish);

// The path of the running program (for jobs that run the program itself).
std::filesystem::path currentExecutable();

}  // namespace occloop
