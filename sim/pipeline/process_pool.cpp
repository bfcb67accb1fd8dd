#include "sim/pipeline/process_pool.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

namespace occloop {
namespace {

pid_t spawn(const ChildJob& job) {
  if (job.argv.empty()) throw std::invalid_argument("child process: empty argv");
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log = job.log.string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("child process: fork failed");
  if (pid == 0) {
    if (job.timeout_s > 0) {
      setpgid(0, 0);                    // so that a time-out kills what it started too
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // and an interrupted parent leaves no orphan running
    }
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    if (job.timeout_s > 0 && getppid() != parent) _exit(126);  // the parent died before the prctl
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (job.timeout_s > 0) setpgid(pid, pid);  // also here: the child may not have run yet at a kill
  return pid;
}

}  // namespace

std::string ChildOutcome::describe() const {
  if (timed_out) return "timed out after " + std::to_string(static_cast<long>(wall_s)) + " s";
  if (signal != 0) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit code " + std::to_string(exit_code);
}

namespace {
using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t index;
  Clock::time_point start;
  bool timed_out = false;
};

ChildOutcome outcomeOf(int status, const Running& r) {
  ChildOutcome o;
  o.timed_out = r.timed_out;
  o.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.ok = !o.timed_out && WIFEXITED(status) && o.exit_code == 0;
  return o;
}

// Kills (by process group) the jobs that ran past their time-out.
void killOverdue(std::map<pid_t, Running>& running, const std::vector<ChildJob>& jobs) {
  for (auto& [pid, r] : running) {
    const double limit = jobs[r.index].timeout_s;
    if (r.timed_out || limit <= 0) continue;
    if (std::chrono::duration<double>(Clock::now() - r.start).count() > limit) {
      r.timed_out = true;
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);  // in case it had not made its group yet
    }
  }
}

// Kills and reaps what is still running when runChildProcesses leaves by an exception (a job that
// cannot start, a callback that throws), so that no child outlives it unsupervised.
struct KillOnUnwind {
  std::map<pid_t, Running>& running;
  const std::vector<ChildJob>& jobs;
  ~KillOnUnwind() {
    for (const auto& [pid, r] : running) {
      if (jobs[r.index].timeout_s > 0) kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

}  // namespace

std::size_t runChildProcesses(const std::vector<ChildJob>& jobs, int parallel,
                              const std::function<void(std::size_t, const ChildOutcome&)>& on_finish) {
  std::map<pid_t, Running> running;
  KillOnUnwind guard{running, jobs};
  std::size_t next = 0, finished = 0, failed = 0;
  const bool timed = std::any_of(jobs.begin(), jobs.end(), [](const ChildJob& j) { return j.timeout_s > 0; });
  while (finished < jobs.size()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < std::max(1, parallel)) {
      running[spawn(jobs[next])] = Running{next, Clock::now()};
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, timed ? WNOHANG : 0);
    if (pid < 0) throw std::runtime_error("child process: waitpid failed");
    if (pid == 0) {  // none ended yet (time-outs only)
      killOverdue(running, jobs);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const ChildOutcome outcome = outcomeOf(status, it->second);
    const std::size_t index = it->second.index;
    running.erase(it);
    ++finished;
    failed += outcome.ok ? 0 : 1;
    if (on_finish) on_finish(index, outcome);
  }
  return failed;
}

std::size_t runChildProcesses(const std::vector<ChildJob>& jobs, int parallel,
                              const std::function<void(std::size_t, bool)>& on_finish) {
  return runChildProcesses(jobs, parallel, [&](std::size_t i, const ChildOutcome& o) {
    if (on_finish) on_finish(i, o.ok);
  });
}

std::filesystem::path currentExecutable() { return std::filesystem::read_symlink("/proc/self/exe"); }

}  // namespace occloop
