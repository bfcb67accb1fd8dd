#include "sim/pipeline/process_pool.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace occloop {
namespace {

pid_t spawn(const ChildJob& job) {
  if (job.argv.empty()) throw std::invalid_argument("child process: empty argv");
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log = job.log.string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("child process: fork failed");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

std::size_t runChildProcesses(const std::vector<ChildJob>& jobs, int parallel,
                              const std::function<void(std::size_t, bool)>& on_finish) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, finished = 0, failed = 0;
  while (finished < jobs.size()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < std::max(1, parallel)) {
      running[spawn(jobs[next])] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("child process: waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const std::size_t index = it->second;
    running.erase(it);
    ++finished;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    failed += ok ? 0 : 1;
    if (on_finish) on_finish(index, ok);
  }
  return failed;
}

std::filesystem::path currentExecutable() { return std::filesystem::read_symlink("/proc/self/exe"); }

}  // namespace occloop
