// The cost of starting an `occloop` process, which the command-line tests, regress's and sweep's
// child processes and every script pay per call: the dynamic loader's work before main() and the
// command line's parse.
//
//   BM_Startup/0   `occloop info --help`: a command of the binary (libtorch not loaded)
//   BM_Startup/1   `occloop infer --help`: a command of the torch module (libtorch loaded)
//
// Each iteration spawns the binary of this build (OCCLOOP_BINARY) and waits for it.

#include <benchmark/benchmark.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

// Runs the binary with `args`, its output to /dev/null; throws unless it exits 0.
void runQuietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string binary = OCCLOOP_BINARY;
  argv.push_back(binary.data());
  std::vector<std::string> copies = args;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + binary);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(binary + " failed");
}

void BM_Startup(benchmark::State& state) {
  const std::vector<std::string> args =
      state.range(0) == 0 ? std::vector<std::string>{"info", "--help"} : std::vector<std::string>{"infer", "--help"};
  for (auto _ : state) runQuietly(args);
}
BENCHMARK(BM_Startup)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
